// linearize on the Sussman anomaly: which steps clobber which ranges, and
// how promotion, demotion and (with possible codesignation) separation
// resolve them.

#include <gtest/gtest.h>

#include "blackboard/well_formed.h"
#include "tests/plugins/plugin_test_support.h"

namespace ipem::plugins::testing {
namespace {

using linearize::kDemote;
using linearize::kPromote;
using linearize::kSeparate;

// s2 = move(a, t1, b) for goal on(a, b) (r0), s3 = move(b, ?f3, c) for goal
// on(b, c) (r1); from BEGIN: clear(c) for s3's destination (r2), clear(b)
// for s2's destination (r3) and for s3's block (r4), on(a, t1) for s2 (r5).
// s2 deletes clear(b), which s3 still needs: the anomaly's first clobber.
class LinearizeSussman : public ::testing::Test {
 protected:
  void SetUp() override {
    a_onto_b_ = *plan_.add_primitive_step(move_);
    b_onto_c_ = *plan_.add_primitive_step(move_);
    ASSERT_TRUE(plan_.add_range(a_onto_b_, 0, bb::kEndStep, 0));
    ASSERT_TRUE(plan_.add_range(b_onto_c_, 0, bb::kEndStep, 1));
    ASSERT_TRUE(plan_.add_range(bb::kBeginStep, fact(plan_, "clear", {"c"}), b_onto_c_, 2));
    ASSERT_TRUE(plan_.add_range(bb::kBeginStep, fact(plan_, "clear", {"b"}), a_onto_b_, 2));
    ASSERT_TRUE(plan_.add_range(bb::kBeginStep, fact(plan_, "clear", {"b"}), b_onto_c_, 1));
    ASSERT_TRUE(plan_.add_range(bb::kBeginStep, fact(plan_, "on", {"a", "t1"}), a_onto_b_, 0));
    ASSERT_TRUE(bb::check_well_formed(plan_).empty());
  }

  bb::PlanningTask task_ = read_example("blocks/domain.pddl", "blocks/sussman.pddl");
  bb::Plan plan_{task_};
  std::unique_ptr<ks::KnowledgeSource> linearize_ = make_linearize();
  bb::ActionId move_ = action(task_, "move");
  bb::StepId a_onto_b_ = 0;
  bb::StepId b_onto_c_ = 0;
  static constexpr std::uint32_t kNotOnFrom = 2, kNotClearTo = 3;  // move's deletes
};

TEST_F(LinearizeSussman, InfoDeclaresTheFlawClassFixesAndOptions) {
  const ks::KnowledgeSourceInfo& info = linearize_->info();
  EXPECT_EQ(info.name, "linearize");
  EXPECT_EQ(info.flaw_class, "unresolved-conflict");
  EXPECT_EQ(info.fix_kinds, (std::vector<std::string>{"promote", "demote", "separate"}));
  ASSERT_EQ(info.options.size(), 1u);
  EXPECT_EQ(info.options[0].name, "codesignation");
  EXPECT_EQ(info.options[0].default_value, "necessary");
  EXPECT_EQ(info.options[0].choices, (std::vector<std::string>{"necessary", "possible"}));
  EXPECT_TRUE(bb::mask_contains(info.triggers, bb::EventKind::kOrderRemoved));
  EXPECT_TRUE(bb::mask_contains(info.triggers, bb::EventKind::kBindingAdded));
  EXPECT_FALSE(bb::mask_contains(info.triggers, bb::EventKind::kCwdFactAdded));
}

TEST_F(LinearizeSussman, FindsExactlyTheClobberOfClearB) {
  // Not flaws: s2 deleting on(a, t1) and s3 deleting clear(c), which they
  // consume themselves; s3's not on(b, ?f3) against on(a, ...) ranges.
  EXPECT_EQ(detect_all(*linearize_, plan_), std::vector<ks::Flaw>{flaw(a_onto_b_, kNotClearTo, 4)});
  EXPECT_EQ(linearize_->describe(plan_, flaw(a_onto_b_, kNotClearTo, 4)),
            "unresolved conflict: s2 move(a, t1, b) effect 3 not clear(b) threatens range r4 "
            "clear(b) from s0 to s3");
}

TEST_F(LinearizeSussman, PromotionPutsTheClobbererAfterTheConsumer) {
  const ks::Flaw threat = flaw(a_onto_b_, kNotClearTo, 4);
  const std::vector<ks::Fix> fixes = linearize_->fixes(plan_, threat);
  // The producer is BEGIN, so there is no demotion.
  ASSERT_EQ(summarize(fixes), (FixSummary{{kPromote, b_onto_c_, a_onto_b_}}));
  const std::string before = plan_.dump();
  const std::size_t mark = plan_.mark();
  ASSERT_TRUE(linearize_->apply(plan_, threat, fixes[0]));
  EXPECT_EQ(plan_.dump(),
            "steps\n"
            "  s0 BEGIN begin executing produces r2 r3 r4 r5\n"
            "  s1 END end unexecuted consumes r0 r1\n"
            "  s2 move(a, t1, b) primitive unexecuted produces r0 consumes r3 r5\n"
            "  s3 move(b, ?x10, c) primitive unexecuted produces r1 consumes r2 r4\n"
            "orders\n"
            "  s0 < s1\n"
            "  s0 < s2\n"
            "  s0 < s3\n"
            "  s2 < s1\n"
            "  s3 < s1\n"
            "  s3 < s2\n"
            "classes\n"
            "  a: a ?x6 | domain a\n"
            "  b: b ?x8 ?x9 | domain b\n"
            "  c: c ?x11 | domain c\n"
            "  t1: t1 ?x7 | domain t1\n"
            "  ?x10: ?x10 | domain a b t1 t2 t3\n"
            "constraints\n"
            "  ?x6 != ?x8 by step s2\n"
            "  ?x7 != ?x8 by step s2\n"
            "  ?x9 != ?x11 by step s3\n"
            "  ?x10 != ?x11 by step s3\n"
            "  ?x6 = a by range r0\n"
            "  ?x8 = b by range r0\n"
            "  ?x9 = b by range r1\n"
            "  ?x11 = c by range r1\n"
            "  c = ?x11 by range r2\n"
            "  b = ?x8 by range r3\n"
            "  b = ?x9 by range r4\n"
            "  a = ?x6 by range r5\n"
            "  t1 = ?x7 by range r5\n"
            "ranges\n"
            "  r0 s2 eff 0 -> s1 pre 0 on(a, b)\n"
            "  r1 s3 eff 0 -> s1 pre 1 on(b, c)\n"
            "  r2 s0 fact f3 -> s3 pre 2 clear(c)\n"
            "  r3 s0 fact f4 -> s2 pre 2 clear(b)\n"
            "  r4 s0 fact f4 -> s3 pre 1 clear(b)\n"
            "  r5 s0 fact f0 -> s2 pre 0 on(a, t1)\n"
            "cwd\n"
            "  f0 on(a, t1) supports r5\n"
            "  f1 on(c, a)\n"
            "  f2 on(b, t2)\n"
            "  f3 clear(c) supports r2\n"
            "  f4 clear(b) supports r3 r4\n"
            "  f5 clear(t3)\n"
            "network\n"
            "  variables\n"
            "  steps\n");
  EXPECT_TRUE(bb::check_well_formed(plan_).empty());
  EXPECT_TRUE(detect_all(*linearize_, plan_).empty());
  EXPECT_FALSE(linearize_->apply(plan_, threat, fixes[0]));  // resolved already
  plan_.undo_to(mark);
  EXPECT_EQ(plan_.dump(), before);
}

TEST_F(LinearizeSussman, DemotionPutsTheClobbererBeforeTheProducer) {
  // move(a, b, ?to) undoes on(a, b), which s2 produces for END.
  const bb::StepId unstack = *plan_.add_primitive_step(move_);
  ASSERT_TRUE(plan_.codesignate(plan_.args(unstack)[0], object(task_, "a")));
  ASSERT_TRUE(plan_.codesignate(plan_.args(unstack)[1], object(task_, "b")));
  const ks::Flaw threat = flaw(unstack, kNotOnFrom, 0);
  EXPECT_EQ(detect_all(*linearize_, plan_),
            (std::vector<ks::Flaw>{flaw(a_onto_b_, kNotClearTo, 4), threat}));
  const std::vector<ks::Fix> fixes = linearize_->fixes(plan_, threat);
  // The consumer is END, so there is no promotion.
  ASSERT_EQ(summarize(fixes), (FixSummary{{kDemote, unstack, a_onto_b_}}));
  const std::string before = plan_.dump();
  const std::size_t mark = plan_.mark();
  ASSERT_TRUE(linearize_->apply(plan_, threat, fixes[0]));
  EXPECT_TRUE(plan_.necessarily_before(unstack, a_onto_b_));
  EXPECT_NE(plan_.dump().find("  s4 < s2\n"), std::string::npos);
  EXPECT_TRUE(bb::check_well_formed(plan_).empty());
  EXPECT_FALSE(contains(detect_all(*linearize_, plan_), threat));
  plan_.undo_to(mark);
  EXPECT_EQ(plan_.dump(), before);
}

TEST_F(LinearizeSussman, AnOrderThatWouldCloseACycleIsNoFix) {
  ASSERT_TRUE(plan_.add_order(a_onto_b_, b_onto_c_));
  const ks::Flaw threat = flaw(a_onto_b_, kNotClearTo, 4);
  EXPECT_TRUE(contains(detect_all(*linearize_, plan_), threat));
  EXPECT_TRUE(linearize_->fixes(plan_, threat).empty());
  EXPECT_FALSE(linearize_->apply(plan_, threat, ks::Fix{kPromote, {b_onto_c_, a_onto_b_}}));
}

TEST_F(LinearizeSussman, ExecutingStepsThreatenTimedOutOnesDoNot) {
  ASSERT_TRUE(plan_.set_step_state(a_onto_b_, bb::StepState::kExecuting));
  EXPECT_EQ(detect_all(*linearize_, plan_), std::vector<ks::Flaw>{flaw(a_onto_b_, kNotClearTo, 4)});
  ASSERT_TRUE(plan_.set_step_state(a_onto_b_, bb::StepState::kTimedOut));
  EXPECT_TRUE(detect_all(*linearize_, plan_).empty());
}

TEST_F(LinearizeSussman, PossibleCodesignationAlsoOffersSeparation) {
  const auto possible = make_linearize({"codesignation=possible"});
  const bb::StepId loose = *plan_.add_primitive_step(move_);  // move(?x12, ?x13, ?x14)
  // Necessarily, nothing new: the loose step's atoms are all open.
  EXPECT_EQ(detect_all(*linearize_, plan_), std::vector<ks::Flaw>{flaw(a_onto_b_, kNotClearTo, 4)});
  // Possibly, it may delete every on(...) and clear(...) that is protected.
  EXPECT_EQ(detect_all(*possible, plan_),
            (std::vector<ks::Flaw>{flaw(a_onto_b_, kNotClearTo, 4), flaw(loose, kNotOnFrom, 0),
                                   flaw(loose, kNotOnFrom, 1), flaw(loose, kNotOnFrom, 5),
                                   flaw(loose, kNotClearTo, 2), flaw(loose, kNotClearTo, 3),
                                   flaw(loose, kNotClearTo, 4)}));
  const ks::Flaw threat = flaw(loose, kNotClearTo, 4);  // not clear(?x14) vs clear(b) for s3
  const std::vector<ks::Fix> fixes = possible->fixes(plan_, threat);
  const bb::VarId to = plan_.args(loose)[2];
  const bb::VarId protected_b = plan_.consumed_literal(4).args[0];
  ASSERT_EQ(summarize(fixes, 3),
            (FixSummary{{kPromote, b_onto_c_, loose, 0}, {kSeparate, 0, to, protected_b}}));
  const std::string before = plan_.dump();
  const std::size_t mark = plan_.mark();
  ASSERT_TRUE(possible->apply(plan_, threat, fixes[1]));
  EXPECT_NE(plan_.dump().find("  ?x14 != ?x9 by range r4\n"), std::string::npos) << plan_.dump();
  EXPECT_FALSE(contains(detect_all(*possible, plan_), threat));
  EXPECT_TRUE(bb::check_well_formed(plan_).empty());
  // The separation belongs to the range it protects.
  ASSERT_TRUE(plan_.remove_range(4));
  EXPECT_EQ(plan_.dump().find("?x14 != ?x9"), std::string::npos);
  plan_.undo_to(mark);
  EXPECT_EQ(plan_.dump(), before);
  // The necessary reading offers no separation and sees no threat here.
  EXPECT_TRUE(linearize_->fixes(plan_, threat).empty());
}

// Read possibly, a threat comes only through a rebound argument that is
// open: taking back s3's goal range withdraws its bindings, and every node
// bound to b or c is rebound, but s2's arguments are still bound (a, t1, b),
// so s2 needs no looking at for a new threat (s3 does: its ?f3 is open and
// kept apart from b); read necessarily, every rebound argument counts.
TEST_F(LinearizeSussman, AWithdrawalReachesOnlyStepsWithOpenArgumentsForNewThreats) {
  const auto possible = make_linearize({"codesignation=possible"});
  const std::vector<ks::Flaw> before = detect_all(*possible, plan_);
  const std::size_t mark = plan_.mark();
  ASSERT_TRUE(plan_.remove_range(1));  // on(b, c) from s3 to END
  const bb::PlanChanges changes = plan_.changes_since(mark);
  ASSERT_TRUE(changes.rebound_steps().contains(a_onto_b_));
  ASSERT_TRUE(changes.rebound_steps().contains(b_onto_c_));
  const auto anchored = [&](const ks::KnowledgeSource& source, const bb::PlanChanges& c) {
    ks::AnchorSet anchors;
    source.affected_anchors(plan_, c, {}, anchors);  // nothing kept: new threats only
    return std::vector<bb::StepId>(anchors.steps().begin(), anchors.steps().end());
  };
  const std::vector<bb::StepId> possibly = anchored(*possible, changes);
  EXPECT_EQ(std::count(possibly.begin(), possibly.end(), a_onto_b_), 0);
  EXPECT_GT(std::count(possibly.begin(), possibly.end(), b_onto_c_), 0);
  for (const ks::Flaw& now : detect_all(*possible, plan_)) EXPECT_TRUE(contains(before, now));
  const std::vector<bb::StepId> necessarily = anchored(*linearize_, changes);
  EXPECT_GT(std::count(necessarily.begin(), necessarily.end(), a_onto_b_), 0);
  plan_.undo_to(mark);

  // A step whose argument the withdrawal leaves open is looked at: s2's
  // destination is b only through its goal range.
  const std::size_t again = plan_.mark();
  ASSERT_TRUE(plan_.remove_range(3));  // clear(b) from BEGIN to s2
  ASSERT_TRUE(plan_.remove_range(0));  // on(a, b) from s2 to END
  const std::vector<bb::StepId> open = anchored(*possible, plan_.changes_since(again));
  EXPECT_GT(std::count(open.begin(), open.end(), a_onto_b_), 0);
  plan_.undo_to(again);
}

TEST_F(LinearizeSussman, SplitDetectionEqualsOneCall) {
  const auto possible = make_linearize({"codesignation=possible"});
  ASSERT_TRUE(plan_.add_primitive_step(move_));
  ASSERT_TRUE(plan_.add_primitive_step(move_));
  for (const ks::KnowledgeSource* source : {linearize_.get(), possible.get()}) {
    const std::vector<ks::Flaw> all = detect_all(*source, plan_);
    EXPECT_FALSE(all.empty());
    for (bb::StepId block : {1u, 2u, 3u, 4u}) EXPECT_EQ(detect_split(*source, plan_, block), all);
  }
}

constexpr std::string_view kGridDomain = R"(
(define (domain grid)
  (:requirements :strips :typing :negative-preconditions)
  (:types cell)
  (:predicates (free ?c - cell) (visited ?c - cell))
  (:action step :parameters (?to - cell)
    :precondition (and (free ?to) (not (visited ?to)))
    :effect (and (visited ?to) (not (free ?to)))))
)";

constexpr std::string_view kGridProblem = R"(
(define (problem corridor) (:domain grid)
  (:objects c1 c2 - cell)
  (:init (free c2) (visited c1))
  (:goal (visited c2)))
)";

TEST(LinearizeClosedWorld, AStepAddingTheAtomClobbersAClosedWorldRange) {
  const bb::PlanningTask task = read_text(kGridDomain, kGridProblem);
  bb::Plan plan(task);
  const auto linearize = make_linearize();
  const bb::StepId first = *plan.add_primitive_step(action(task, "step"));
  const bb::StepId second = *plan.add_primitive_step(action(task, "step"));
  const bb::RangeId unvisited = *plan.add_closed_world_range(first, 1);  // not visited(?to)
  // While the two steps may visit different cells, nothing is necessary.
  EXPECT_TRUE(detect_all(*linearize, plan).empty());
  ASSERT_TRUE(plan.codesignate(plan.args(first)[0], plan.args(second)[0]));
  const ks::Flaw threat = flaw(second, 0, unvisited);
  EXPECT_EQ(detect_all(*linearize, plan), std::vector<ks::Flaw>{threat});
  const std::vector<ks::Fix> fixes = linearize->fixes(plan, threat);
  ASSERT_EQ(summarize(fixes), (FixSummary{{kPromote, first, second}}));
  ASSERT_TRUE(linearize->apply(plan, threat, fixes[0]));
  EXPECT_TRUE(plan.necessarily_before(first, second));
  EXPECT_TRUE(detect_all(*linearize, plan).empty());
  EXPECT_TRUE(bb::check_well_formed(plan).empty());
}

}  // namespace
}  // namespace ipem::plugins::testing

// reduce on the paper's blocks world: which preconditions are flaws, which
// producers each fix kind offers, and what applying them does to the plan.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "blackboard/well_formed.h"
#include "tests/plugins/plugin_test_support.h"

namespace ipem::plugins::testing {
namespace {

using reduce::kNew;
using reduce::kParallel;
using reduce::kPrior;

class ReduceSussman : public ::testing::Test {
 protected:
  bb::PlanningTask task_ = read_example("blocks/domain.pddl", "blocks/sussman.pddl");
  bb::Plan plan_{task_};
  std::unique_ptr<ks::KnowledgeSource> reduce_ = make_reduce();
  bb::ActionId move_ = action(task_, "move");

  // move(?b, ?from, ?to) supporting goal `goal` (on(?b, ?to)) of END.
  bb::StepId add_mover(std::uint32_t goal) {
    const bb::StepId step = *plan_.add_primitive_step(move_);
    EXPECT_TRUE(plan_.add_range(step, 0, bb::kEndStep, goal));
    return step;
  }
};

TEST_F(ReduceSussman, InfoDeclaresTheFlawClassFixesAndOptions) {
  const ks::KnowledgeSourceInfo& info = reduce_->info();
  EXPECT_EQ(info.name, "reduce");
  EXPECT_EQ(info.flaw_class, "unsupported-precondition");
  EXPECT_EQ(info.fix_kinds, (std::vector<std::string>{"prior", "parallel", "new"}));
  ASSERT_EQ(info.options.size(), 2u);
  EXPECT_EQ(info.options[0].name, "prune-unreachable");
  EXPECT_EQ(info.options[0].default_value, "true");
  EXPECT_EQ(info.options[1].name, "new-in-htn");
  EXPECT_EQ(info.options[1].default_value, "false");
  EXPECT_TRUE(bb::mask_contains(info.triggers, bb::EventKind::kRangeRemoved));
  EXPECT_TRUE(bb::mask_contains(info.triggers, bb::EventKind::kStepAdded));
  // Orders and expansions decide which preconditions a compound step holds
  // (no `new` fixes); its detect reads no bindings.
  EXPECT_TRUE(bb::mask_contains(info.triggers, bb::EventKind::kOrderAdded));
  EXPECT_TRUE(bb::mask_contains(info.triggers, bb::EventKind::kStepExpanded));
  EXPECT_FALSE(bb::mask_contains(info.triggers, bb::EventKind::kBindingAdded));
  EXPECT_EQ(info.detection, ks::DetectionScope::kAnchors);
}

TEST_F(ReduceSussman, TheInitialPlanLacksSupportForBothGoals) {
  EXPECT_EQ(detect_all(*reduce_, plan_), (std::vector<ks::Flaw>{flaw(1, 0), flaw(1, 1)}));
  EXPECT_EQ(reduce_->describe(plan_, flaw(1, 1)), "unsupported precondition 1 on(b, c) of s1 END");
}

TEST_F(ReduceSussman, NewAddsAMoveAndItsRange) {
  const ks::Flaw goal = flaw(bb::kEndStep, 0);
  const std::vector<ks::Fix> fixes = reduce_->fixes(plan_, goal);
  // No CWD fact and no step says on(a, b); only move's first effect can.
  ASSERT_EQ(summarize(fixes), (FixSummary{{kNew, move_, 0}}));
  EXPECT_EQ(fixes[0].cost, 2);
  const std::string before = plan_.dump();
  const std::size_t mark = plan_.mark();
  ASSERT_TRUE(reduce_->apply(plan_, goal, fixes[0]));
  EXPECT_EQ(plan_.dump(),
            "steps\n"
            "  s0 BEGIN begin executing\n"
            "  s1 END end unexecuted consumes r0\n"
            "  s2 move(a, ?x7, b) primitive unexecuted produces r0\n"
            "orders\n"
            "  s0 < s1\n"
            "  s0 < s2\n"
            "  s2 < s1\n"
            "classes\n"
            "  a: a ?x6 | domain a\n"
            "  b: b ?x8 | domain b\n"
            "  ?x7: ?x7 | domain a c t1 t2 t3\n"
            "constraints\n"
            "  ?x6 != ?x8 by step s2\n"
            "  ?x7 != ?x8 by step s2\n"
            "  ?x6 = a by range r0\n"
            "  ?x8 = b by range r0\n"
            "ranges\n"
            "  r0 s2 eff 0 -> s1 pre 0 on(a, b)\n"
            "cwd\n"
            "  f0 on(a, t1)\n"
            "  f1 on(c, a)\n"
            "  f2 on(b, t2)\n"
            "  f3 clear(c)\n"
            "  f4 clear(b)\n"
            "  f5 clear(t3)\n"
            "network\n"
            "  variables\n"
            "  steps\n");
  EXPECT_TRUE(bb::check_well_formed(plan_).empty());
  // The goal is supported; the new step's three preconditions are not.
  EXPECT_EQ(detect_all(*reduce_, plan_),
            (std::vector<ks::Flaw>{flaw(1, 1), flaw(2, 0), flaw(2, 1), flaw(2, 2)}));
  plan_.undo_to(mark);
  EXPECT_EQ(plan_.dump(), before);
}

TEST_F(ReduceSussman, PriorLinksAFactOfBegin) {
  const bb::StepId mover = add_mover(0);  // move(a, ?from, b)
  const ks::Flaw on_a = flaw(mover, 0);   // on(a, ?from)
  const std::vector<ks::Fix> fixes = reduce_->fixes(plan_, on_a);
  // BEGIN's on(a, t1), then new moves of a onto anything.
  ASSERT_EQ(summarize(fixes),
            (FixSummary{{kPrior, 0, fact(plan_, "on", {"a", "t1"})}, {kNew, move_, 0}}));
  EXPECT_EQ(fixes[0].cost, 0);
  const std::string before = plan_.dump();
  const std::size_t mark = plan_.mark();
  ASSERT_TRUE(reduce_->apply(plan_, on_a, fixes[0]));
  EXPECT_EQ(plan_.dump(),
            "steps\n"
            "  s0 BEGIN begin executing produces r1\n"
            "  s1 END end unexecuted consumes r0\n"
            "  s2 move(a, t1, b) primitive unexecuted produces r0 consumes r1\n"
            "orders\n"
            "  s0 < s1\n"
            "  s0 < s2\n"
            "  s2 < s1\n"
            "classes\n"
            "  a: a ?x6 | domain a\n"
            "  b: b ?x8 | domain b\n"
            "  t1: t1 ?x7 | domain t1\n"
            "constraints\n"
            "  ?x6 != ?x8 by step s2\n"
            "  ?x7 != ?x8 by step s2\n"
            "  ?x6 = a by range r0\n"
            "  ?x8 = b by range r0\n"
            "  a = ?x6 by range r1\n"
            "  t1 = ?x7 by range r1\n"
            "ranges\n"
            "  r0 s2 eff 0 -> s1 pre 0 on(a, b)\n"
            "  r1 s0 fact f0 -> s2 pre 0 on(a, t1)\n"
            "cwd\n"
            "  f0 on(a, t1) supports r1\n"
            "  f1 on(c, a)\n"
            "  f2 on(b, t2)\n"
            "  f3 clear(c)\n"
            "  f4 clear(b)\n"
            "  f5 clear(t3)\n"
            "network\n"
            "  variables\n"
            "  steps\n");
  EXPECT_TRUE(bb::check_well_formed(plan_).empty());
  EXPECT_FALSE(contains(detect_all(*reduce_, plan_), on_a));
  // The fix is spent: applying it again finds nothing to do.
  const std::size_t applied = plan_.mark();
  EXPECT_FALSE(reduce_->apply(plan_, on_a, fixes[0]));
  EXPECT_EQ(plan_.mark(), applied);
  plan_.undo_to(mark);
  EXPECT_EQ(plan_.dump(), before);
}

TEST_F(ReduceSussman, ParallelOrdersAnUnorderedProducerFirst) {
  const bb::StepId a_onto_b = add_mover(0);  // move(a, ?f2, b)
  const bb::StepId b_onto_c = add_mover(1);  // move(b, ?f3, c)
  // a_onto_b needs clear(a): BEGIN does not have it (c is on a), but moving
  // b from ?f3 clears ?f3, which may be a, and b_onto_c may come first.
  const ks::Flaw clear_a = flaw(a_onto_b, 1);
  const std::vector<ks::Fix> fixes = reduce_->fixes(plan_, clear_a);
  ASSERT_EQ(summarize(fixes), (FixSummary{{kParallel, b_onto_c, 1}, {kNew, move_, 1}}));
  EXPECT_EQ(fixes[0].cost, 1);
  const std::string before = plan_.dump();
  const std::size_t mark = plan_.mark();
  ASSERT_TRUE(reduce_->apply(plan_, clear_a, fixes[0]));
  EXPECT_TRUE(plan_.necessarily_before(b_onto_c, a_onto_b));
  EXPECT_EQ(plan_.step_name(b_onto_c), "move(b, a, c)");
  EXPECT_NE(plan_.dump().find("  r2 s3 eff 1 -> s2 pre 1 clear(a)\n"), std::string::npos);
  EXPECT_TRUE(bb::check_well_formed(plan_).empty());
  EXPECT_FALSE(contains(detect_all(*reduce_, plan_), clear_a));
  plan_.undo_to(mark);
  EXPECT_EQ(plan_.dump(), before);

  // Once ordered the other way round, b_onto_c can no longer produce for it.
  ASSERT_TRUE(plan_.add_order(a_onto_b, b_onto_c));
  EXPECT_EQ(summarize(reduce_->fixes(plan_, clear_a)), (FixSummary{{kNew, move_, 1}}));
  EXPECT_FALSE(reduce_->apply(plan_, clear_a, fixes[0]));
}

TEST_F(ReduceSussman, PriorAlsoTakesEarlierSteps) {
  const bb::StepId a_onto_b = add_mover(0);
  const bb::StepId b_onto_c = add_mover(1);
  ASSERT_TRUE(plan_.add_order(b_onto_c, a_onto_b));
  // clear(?to) = clear(b) of a_onto_b: BEGIN has it, and b_onto_c, now
  // necessarily earlier, clears its ?f3, which nothing yet keeps from being b.
  const ks::Flaw clear_b = flaw(a_onto_b, 2);
  EXPECT_EQ(
      summarize(reduce_->fixes(plan_, clear_b)),
      (FixSummary{
          {kPrior, 0, fact(plan_, "clear", {"b"})}, {kPrior, b_onto_c, 1}, {kNew, move_, 1}}));
}

TEST_F(ReduceSussman, ExecutingStepsAndTimedOutProducersAreLeftAlone) {
  const bb::StepId a_onto_b = add_mover(0);
  const bb::StepId b_onto_c = add_mover(1);
  ASSERT_TRUE(plan_.set_step_state(b_onto_c, bb::StepState::kExecuting));
  // An executing step's preconditions were settled when it started.
  for (const ks::Flaw& f : detect_all(*reduce_, plan_)) EXPECT_NE(f.key[0], b_onto_c);
  EXPECT_EQ(summarize(reduce_->fixes(plan_, flaw(a_onto_b, 1))),
            (FixSummary{{kParallel, b_onto_c, 1}, {kNew, move_, 1}}));
  // A timed-out step expects nothing more, so it supports nothing new.
  ASSERT_TRUE(plan_.set_step_state(b_onto_c, bb::StepState::kTimedOut));
  EXPECT_EQ(summarize(reduce_->fixes(plan_, flaw(a_onto_b, 1))), (FixSummary{{kNew, move_, 1}}));
  EXPECT_TRUE(reduce_->fixes(plan_, flaw(b_onto_c, 0)).empty());
}

TEST_F(ReduceSussman, SplitDetectionEqualsOneCall) {
  const bb::StepId a_onto_b = add_mover(0);
  const bb::StepId b_onto_c = add_mover(1);
  ASSERT_TRUE(plan_.add_range(bb::kBeginStep, fact(plan_, "clear", {"b"}), a_onto_b, 2));
  ASSERT_TRUE(plan_.add_primitive_step(move_));
  ASSERT_TRUE(plan_.remove_step(b_onto_c));
  const std::vector<ks::Flaw> all = detect_all(*reduce_, plan_);
  EXPECT_EQ(all.size(), 6u);  // END's on(b, c), two of a_onto_b, three of the last
  for (bb::StepId block : {1u, 2u, 3u, 7u}) EXPECT_EQ(detect_split(*reduce_, plan_, block), all);
  std::vector<ks::Flaw> none;
  reduce_->detect(plan_, {40, 50}, none);
  EXPECT_TRUE(none.empty());
}

TEST(ReduceHierarchical, NewStepsOnlyWhenAskedFor) {
  const bb::PlanningTask task =
      read_example("transport/domain.hddl", "transport/two-packages.hddl");
  bb::Plan plan(task);
  const bb::StepId drive = *plan.add_primitive_step(action(task, "drive"));
  const ks::Flaw at_truck = flaw(drive, 0);  // at(?t, ?from), ?t a truck
  // Only truck1's position fits: crates and barrels are not trucks.
  EXPECT_EQ(summarize(make_reduce()->fixes(plan, at_truck)),
            (FixSummary{{kPrior, 0, fact(plan, "at", {"truck1", "depot"})}}));
  // drive's at(?t, ?to) can; drop's at(?p, ?l) puts packages only.
  EXPECT_EQ(summarize(make_reduce({"new-in-htn=true"})->fixes(plan, at_truck)),
            (FixSummary{{kPrior, 0, fact(plan, "at", {"truck1", "depot"})},
                        {kNew, action(task, "drive"), 1}}));
  ks::Fix stray{kNew, {action(task, "drive"), 1}, true, 2};
  EXPECT_FALSE(make_reduce()->apply(plan, at_truck, stray));
}

// Without new steps an expansion is the only source of producers: while a
// compound step that may produce a precondition may still come before its
// consumer, the precondition is not a flaw yet (its fixes would not be all
// it will ever have); once no such compound can, it is.
TEST(ReduceHierarchical, APreconditionACompoundMayStillProduceIsNotAFlawYet) {
  const bb::PlanningTask task =
      read_example("transport/domain.hddl", "transport/two-packages.hddl");
  bb::Plan plan(task);
  ASSERT_FALSE(plan.network_steps().empty());
  const bb::StepId drive = *plan.add_primitive_step(action(task, "drive"));
  const auto reported = [&](const ks::KnowledgeSource& reduce, std::uint32_t precondition) {
    const std::vector<ks::Flaw> flaws = detect_all(reduce, plan);
    return std::find(flaws.begin(), flaws.end(), flaw(drive, precondition)) != flaws.end();
  };
  const auto reduce = make_reduce();
  // at(?t, ?from): the deliveries and get-to decompose into drives, which
  // produce it; road(?from, ?to) nothing produces.
  EXPECT_FALSE(reported(*reduce, 0));
  EXPECT_TRUE(reported(*reduce, 1));
  EXPECT_TRUE(reported(*make_reduce({"new-in-htn=true"}), 0));
  // Before every compound step, no expansion can supply it any more.
  for (const bb::StepId compound : plan.live_steps()) {
    if (plan.kind(compound) == bb::StepKind::kCompound) {
      ASSERT_TRUE(plan.add_order(drive, compound));
    }
  }
  EXPECT_TRUE(reported(*reduce, 0));
  EXPECT_TRUE(reported(*reduce, 1));
}

}  // namespace
}  // namespace ipem::plugins::testing

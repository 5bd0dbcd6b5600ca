// extend-range (paper 3.3.4): ranges whose consumer the world now supports
// move their producer end back to BEGIN; on Figure 1 of the paper, on the
// dinner with Sandy (section 5, Figure 2: the Ivar case) and, for negative
// preconditions, under the closed world.

#include <gtest/gtest.h>

#include "tests/plugins/execution_test_support.h"

namespace ipem::plugins::testing {
namespace {

using extend_range::kExtend;

// s2 move(a, b, r2) takes a off b, predicting clear(b) (effect 1) for s3
// move(b, t1, r3) (range r0); s3's other preconditions are linked to the
// CWD (r1, r2).
class ExtendRangeFigure1 : public ::testing::Test {
 protected:
  void SetUp() override {
    unstack_ = add_move(plan_, "a", "b", "r2");
    b_onto_r3_ = add_move(plan_, "b", "t1", "r3");
    ASSERT_EQ(plan_.add_range(unstack_, 1, b_onto_r3_, 1), 0u);
    ASSERT_TRUE(plan_.add_range(bb::kBeginStep, fact(plan_, "on", {"b", "t1"}), b_onto_r3_, 0));
    ASSERT_TRUE(plan_.add_range(bb::kBeginStep, fact(plan_, "clear", {"r3"}), b_onto_r3_, 2));
    ASSERT_TRUE(well_formed(plan_));
  }

  bb::PlanningTask task_ = read_example("blocks/domain.pddl", "blocks/figure1.pddl");
  bb::Plan plan_{task_};
  std::unique_ptr<ks::KnowledgeSource> extend_ = make_extend_range();
  bb::StepId unstack_ = 0;
  bb::StepId b_onto_r3_ = 0;
  const ks::Flaw clear_b_ = flaw(3, 1, 0);  // {consumer, precondition, range}
};

TEST_F(ExtendRangeFigure1, InfoDeclaresTheFlawClassFixAndOption) {
  const ks::KnowledgeSourceInfo& info = extend_->info();
  EXPECT_EQ(info.name, "extend-range");
  EXPECT_EQ(info.version, "1.0");
  EXPECT_EQ(info.flaw_class, "unextended-range");
  EXPECT_EQ(info.fix_kinds, (std::vector<std::string>{"extend", "keep"}));
  ASSERT_EQ(info.options.size(), 2u);
  EXPECT_EQ(info.options[0].name, "serendipitous");
  EXPECT_EQ(info.options[0].default_value, "false");
  EXPECT_EQ(info.options[1].name, "executing-producers");
  EXPECT_EQ(info.options[1].default_value, "true");
  EXPECT_TRUE(bb::mask_contains(info.triggers, bb::EventKind::kCwdFactAdded));
  EXPECT_TRUE(bb::mask_contains(info.triggers, bb::EventKind::kStepStateChanged));
  EXPECT_TRUE(bb::mask_contains(info.triggers, bb::EventKind::kRangeKept));
}

TEST_F(ExtendRangeFigure1, AnExecutedEffectThatAppearsInTheWorldIsExtended) {
  ASSERT_TRUE(plan_.set_step_state(unstack_, bb::StepState::kExecuting));
  EXPECT_TRUE(detect_all(*extend_, plan_).empty());  // clear(b) is not in the CWD yet
  world_adds(plan_, "clear", {"b"});                 // the effector has picked a up
  ASSERT_EQ(detect_all(*extend_, plan_), std::vector<ks::Flaw>{clear_b_});
  EXPECT_EQ(extend_->describe(plan_, clear_b_),
            "unextended range r0 clear(b) from s2 move(a, b, r2) to s3 move(b, t1, r3) could "
            "start at BEGIN");
  const std::vector<ks::Fix> fixes = extend_->fixes(plan_, clear_b_);
  ASSERT_EQ(summarize(fixes), (FixSummary{{kExtend, bb::kBeginStep, fact(plan_, "clear", {"b"})}}));
  EXPECT_TRUE(fixes[0].backtrackable);
  apply_and_undo(*extend_, plan_, clear_b_, fixes[0], [&] {
    EXPECT_FALSE(plan_.range_alive(0));
    ASSERT_EQ(plan_.ranges_consumed_by(b_onto_r3_).size(), 3u);
    const bb::Range& extended = plan_.range(plan_.ranges_consumed_by(b_onto_r3_).back());
    EXPECT_EQ(extended.producer, bb::kBeginStep);
    EXPECT_EQ(extended.effect, fact(plan_, "clear", {"b"}));
    EXPECT_TRUE(detect_all(*extend_, plan_).empty());
    // s3 now rests on the world alone and can be executed.
    EXPECT_TRUE(contains(detect_all(*make_execute(), plan_), flaw(b_onto_r3_)));
    EXPECT_FALSE(extend_->apply(plan_, clear_b_, fixes[0]));  // spent
  });
  expect_split_detection_agrees(*extend_, plan_);
}

TEST_F(ExtendRangeFigure1, ATimedOutProducerIsExtendedBeforeItIsExcised) {
  world_adds(plan_, "clear", {"b"});
  ASSERT_TRUE(plan_.set_step_state(unstack_, bb::StepState::kTimedOut));
  EXPECT_EQ(detect_all(*extend_, plan_), std::vector<ks::Flaw>{clear_b_});
}

TEST_F(ExtendRangeFigure1, AnUnexecutedProducerIsExtendedOnlyWhenSerendipitous) {
  world_adds(plan_, "clear", {"b"});  // the baby took a off b
  EXPECT_TRUE(detect_all(*extend_, plan_).empty());
  const auto serendipitous = make_extend_range({"serendipitous=true"});
  ASSERT_EQ(detect_all(*serendipitous, plan_), std::vector<ks::Flaw>{clear_b_});
  const std::vector<ks::Fix> fixes = serendipitous->fixes(plan_, clear_b_);
  ASSERT_EQ(fixes.size(), 2u);  // extend, or keep (extend_range_choices_test.cc)
  EXPECT_FALSE(extend_->apply(plan_, clear_b_, fixes[0]));  // not this instance's case
  EXPECT_FALSE(contains(detect_all(*make_excise_redundant(), plan_), flaw(unstack_)));
  apply_and_undo(*serendipitous, plan_, clear_b_, fixes[0], [&] {
    // The unstacking produces for nothing now: a redundant action (s3 was
    // one all along, with no range to END).
    EXPECT_TRUE(contains(detect_all(*make_excise_redundant(), plan_), flaw(unstack_)));
  });
}

// The serendipitous case counts only facts that reached the CWD after the
// range was made: a range the planner made while its fact stood in the CWD
// was its choice, and offering to undo it would let the search loop.
TEST_F(ExtendRangeFigure1, SerendipityIgnoresFactsThatWereThereWhenTheRangeWasMade) {
  const auto serendipitous = make_extend_range({"serendipitous=true"});
  // clear(a) stands in the CWD; a range for s2's clear(a) from a new step
  // s4 move(c, a, r3) (effect 1: clear(a)), made now, is the planner's
  // choice.
  const bb::StepId uncover_a = add_move(plan_, "c", "a", "r3");
  const bb::RangeId chosen = *plan_.add_range(uncover_a, 1, unstack_, 1);
  EXPECT_EQ(plan_.cwd_horizon(chosen), plan_.cwd_slot_count());
  const ks::Flaw unextended = flaw(unstack_, 1, chosen);
  EXPECT_FALSE(contains(detect_all(*serendipitous, plan_), unextended));
  // The world deletes and re-adds clear(a): a new slot, after the range.
  world_removes(plan_, "clear", {"a"});
  world_adds(plan_, "clear", {"a"});
  EXPECT_GE(fact(plan_, "clear", {"a"}), plan_.cwd_horizon(chosen));
  EXPECT_TRUE(contains(detect_all(*serendipitous, plan_), unextended));
  EXPECT_FALSE(contains(detect_all(*extend_, plan_), unextended));  // serendipity off
}

TEST_F(ExtendRangeFigure1, NoExtensionThatAStepBeforeTheConsumerMayClobber) {
  ASSERT_TRUE(plan_.set_step_state(unstack_, bb::StepState::kExecuting));
  world_adds(plan_, "clear", {"b"});
  // s4 move(?x, ?y, ?z) may put something on b before s3 moves it.
  const bb::StepId loose = *plan_.add_primitive_step(action(task_, "move"));
  EXPECT_TRUE(detect_all(*extend_, plan_).empty());
  ASSERT_TRUE(plan_.add_order(b_onto_r3_, loose));
  EXPECT_EQ(detect_all(*extend_, plan_), std::vector<ks::Flaw>{clear_b_});
}

// Paper section 5, Figure 2: dine's (likes sandy ?f) rests on ask's effect
// (likes sandy ?thing), ?thing an Ivar, so ?f cannot be bound while the
// range stands. Sandy's answer extends the range to the CWD and binds ?f.
TEST(ExtendRangeDinner, TheAnswerToAnIvarBindsTheConsumerWhenTheRangeIsExtended) {
  const bb::PlanningTask task = read_example("dinner/domain.hddl", "dinner/sandy.hddl");
  bb::Plan plan(task);
  const auto extend = make_extend_range();
  const std::vector<bb::VarId> to_sandy = {object(task, "sandy"), bb::kFreshVariable};
  const bb::StepId ask = *plan.add_primitive_step(action(task, "ask"), to_sandy);
  const bb::StepId dine = *plan.add_primitive_step(action(task, "dine"), to_sandy);
  const bb::RangeId likes = *plan.add_range(ask, 0, dine, 0);
  const bb::VarId meal = plan.args(dine)[1];
  ASSERT_TRUE(plan.bindings().is_ivar(meal));
  ASSERT_TRUE(plan.set_step_state(ask, bb::StepState::kExecuting));
  EXPECT_TRUE(detect_all(*extend, plan).empty());
  world_adds(plan, "likes", {"sandy", "fondue"});
  const ks::Flaw unextended = flaw(dine, 0, likes);
  ASSERT_EQ(detect_all(*extend, plan), std::vector<ks::Flaw>{unextended});
  const std::vector<ks::Fix> fixes = extend->fixes(plan, unextended);
  ASSERT_EQ(summarize(fixes),
            (FixSummary{{kExtend, bb::kBeginStep, fact(plan, "likes", {"sandy", "fondue"})}}));
  apply_and_undo(*extend, plan, unextended, fixes[0], [&] {
    EXPECT_EQ(plan.bindings().value(meal), object(task, "fondue"));
    EXPECT_FALSE(plan.bindings().is_ivar(meal));
    EXPECT_TRUE(plan.bindings().is_ivar(plan.args(ask)[1]));  // ?thing stays unbound
    EXPECT_FALSE(plan.bindings().value(plan.args(ask)[1]));
  });
  expect_split_detection_agrees(*extend, plan);
}

constexpr std::string_view kGridDomain = R"(
(define (domain grid)
  (:requirements :strips :typing :negative-preconditions)
  (:types cell)
  (:predicates (free ?c - cell) (visited ?c - cell))
  (:action step :parameters (?to - cell)
    :precondition (and (free ?to) (not (visited ?to)))
    :effect (and (visited ?to) (not (free ?to))))
  (:action forget :parameters (?c - cell)
    :precondition (free ?c)
    :effect (not (visited ?c))))
)";

constexpr std::string_view kGridProblem = R"(
(define (problem corridor) (:domain grid)
  (:objects c1 c2 - cell)
  (:init (free c1) (visited c1))
  (:goal (visited c2)))
)";

TEST(ExtendRangeClosedWorld, ANegativePreconditionMovesToTheClosedWorld) {
  const bb::PlanningTask task = read_text(kGridDomain, kGridProblem);
  bb::Plan plan(task);
  const auto extend = make_extend_range();
  const std::vector<bb::VarId> c1 = {object(task, "c1")};
  const bb::StepId forget = *plan.add_primitive_step(action(task, "forget"), c1);
  const bb::StepId step = *plan.add_primitive_step(action(task, "step"), c1);
  const bb::RangeId forgotten = *plan.add_range(forget, 0, step, 1);  // not visited(c1)
  ASSERT_TRUE(plan.set_step_state(forget, bb::StepState::kExecuting));
  EXPECT_TRUE(detect_all(*extend, plan).empty());  // visited(c1) is still in the CWD
  world_removes(plan, "visited", {"c1"});
  const ks::Flaw unextended = flaw(step, 1, forgotten);
  ASSERT_EQ(detect_all(*extend, plan), std::vector<ks::Flaw>{unextended});
  const std::vector<ks::Fix> fixes = extend->fixes(plan, unextended);
  ASSERT_EQ(summarize(fixes), (FixSummary{{kExtend, bb::kBeginStep, bb::kClosedWorldEffect}}));
  apply_and_undo(*extend, plan, unextended, fixes[0], [&] {
    ASSERT_EQ(plan.ranges_consumed_by(step).size(), 1u);
    EXPECT_TRUE(plan.closed_world(plan.ranges_consumed_by(step)[0]));
    EXPECT_TRUE(detect_all(*extend, plan).empty());
  });
  // A step that may visit c1 before the consumer would clobber the range.
  ASSERT_TRUE(plan.add_primitive_step(action(task, "step")));
  EXPECT_TRUE(detect_all(*extend, plan).empty());
}

}  // namespace
}  // namespace ipem::plugins::testing

#include "blackboard/well_formed.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "tests/blackboard/plan_fixture.h"

namespace ipem::blackboard {
namespace {

using namespace blocks;
using Messages = std::vector<std::string>;

bool has(const Messages& messages, const std::string& wanted) {
  return std::find(messages.begin(), messages.end(), wanted) != messages.end();
}

class WellFormedTest : public ::testing::Test {
 protected:
  PlanningTask task_ = make_blocks_task();
  Plan plan_{task_};
};

TEST_F(WellFormedTest, OrdinaryPlansAreWellFormed) {
  EXPECT_TRUE(check_well_formed(plan_).empty());
  const StepId pick = *plan_.add_primitive_step(kPick);
  const StepId put = *plan_.add_primitive_step(kPut);
  ASSERT_TRUE(plan_.add_range(pick, 0, put, 0));
  ASSERT_TRUE(plan_.add_range(kBeginStep, *plan_.find_cwd_fact({kOn, {kC, kA}}), pick, 0));
  EXPECT_TRUE(check_well_formed(plan_).empty());
}

TEST(OrderCycles, AreFoundAndSpelledOut) {
  const std::vector<std::pair<StepId, StepId>> acyclic = {{0, 2}, {2, 3}, {0, 3}, {3, 1}};
  EXPECT_FALSE(find_order_cycle(4, acyclic).has_value());
  const std::vector<std::pair<StepId, StepId>> cyclic = {{0, 2}, {2, 3}, {3, 4}, {4, 2}, {4, 1}};
  EXPECT_EQ(find_order_cycle(5, cyclic), (std::vector<StepId>{2, 3, 4, 2}));
  const std::vector<std::pair<StepId, StepId>> self_loop = {{3, 3}};
  EXPECT_EQ(find_order_cycle(1, self_loop), (std::vector<StepId>{3, 3}));  // grows node_count

  const PlanningTask task = make_blocks_task();
  Plan plan(task);
  const StepId pick = *plan.add_primitive_step(kPick);
  const StepId put = *plan.add_primitive_step(kPut);
  EXPECT_EQ(describe_order_cycle(plan, {pick, put, pick}),
            "order: cycle s2 pick(?x4, ?x5) < s3 put(?x6, ?x7) < s2 pick(?x4, ?x5)");
}

TEST_F(WellFormedTest, BeginAndEndMustBoundEveryStep) {
  const StepId pick = *plan_.add_primitive_step(kPick);
  ASSERT_TRUE(PlanTestAccess::remove_raw_order(plan_, kBeginStep, pick));
  EXPECT_EQ(check_well_formed(plan_),
            Messages{"order: BEGIN is not necessarily before s2 pick(?x4, ?x5)"});
  ASSERT_TRUE(PlanTestAccess::remove_raw_order(plan_, pick, kEndStep));
  EXPECT_EQ(check_well_formed(plan_),
            (Messages{"order: BEGIN is not necessarily before s2 pick(?x4, ?x5)",
                      "order: s2 pick(?x4, ?x5) is not necessarily before END"}));
}

TEST_F(WellFormedTest, RangeProducerMustPrecedeAndArgumentsCodesignate) {
  const StepId put = *plan_.add_primitive_step(kPut);
  const StepId pick = *plan_.add_primitive_step(kPick);
  PlanTestAccess::push_range(plan_, {0, put, 0, pick, 0});
  EXPECT_EQ(check_well_formed(plan_),
            (Messages{"range r0: producer s2 put(?x4, ?x5) is not necessarily before consumer "
                      "s3 pick(?x6, ?x7)",
                      "range r0: argument 1 of effect on(?x4, ?x5) of s2 and precondition "
                      "on(?x6, ?x7) of s3 does not necessarily codesignate",
                      "range r0: argument 2 of effect on(?x4, ?x5) of s2 and precondition "
                      "on(?x6, ?x7) of s3 does not necessarily codesignate"}));
  // Posting what add_range would have posted repairs it.
  ASSERT_TRUE(plan_.add_order(put, pick));
  ASSERT_TRUE(plan_.codesignate(plan_.args(put)[0], plan_.args(pick)[0]));
  ASSERT_TRUE(plan_.codesignate(plan_.args(put)[1], plan_.args(pick)[1]));
  EXPECT_TRUE(check_well_formed(plan_).empty());
}

TEST_F(WellFormedTest, RangeLiteralsMustAgreeInPredicateAndSign) {
  const StepId pick = *plan_.add_primitive_step(kPick);
  const StepId put = *plan_.add_primitive_step(kPut);
  const StepId second_pick = *plan_.add_primitive_step(kPick);
  ASSERT_TRUE(plan_.add_order(pick, put));
  ASSERT_TRUE(plan_.add_order(pick, second_pick));
  ASSERT_TRUE(plan_.codesignate(plan_.args(pick)[0], plan_.args(second_pick)[0]));
  ASSERT_TRUE(plan_.codesignate(plan_.args(pick)[1], plan_.args(second_pick)[1]));
  PlanTestAccess::push_range(plan_, {0, pick, 0, put, 1});          // holding vs clear
  PlanTestAccess::push_range(plan_, {0, pick, 2, second_pick, 0});  // not on vs on
  EXPECT_EQ(check_well_formed(plan_),
            (Messages{"range r0: effect holding(?x4) of s2 and precondition clear(?x7) of s3 are "
                      "different predicates",
                      "range r1: effect not on(?x4, ?x5) of s2 and precondition on(?x4, ?x5) of "
                      "s4 have opposite signs"}));
}

TEST_F(WellFormedTest, RangesMustNameExistingStepsAndIndexes) {
  const StepId pick = *plan_.add_primitive_step(kPick);
  const StepId put = *plan_.add_primitive_step(kPut);
  ASSERT_TRUE(plan_.add_order(pick, put));
  PlanTestAccess::push_range(plan_, {0, kBeginStep, 99, pick, 0});
  PlanTestAccess::push_range(plan_, {0, pick, 99, put, 0});
  PlanTestAccess::push_range(plan_, {0, pick, 0, put, 99});
  PlanTestAccess::push_range(plan_, {0, kEndStep, 0, put, 0});
  PlanTestAccess::push_range(plan_, {0, pick, 0, kBeginStep, 0});
  const Messages messages = check_well_formed(plan_);
  EXPECT_TRUE(has(messages, "range r0: CWD fact f99 does not exist")) << messages.size();
  EXPECT_TRUE(has(messages, "range r1: s2 pick(?x4, ?x5) has no effect 99"));
  EXPECT_TRUE(has(messages, "range r2: s3 put(?x6, ?x7) has no precondition 99"));
  EXPECT_TRUE(has(messages, "range r3: END cannot produce"));
  EXPECT_TRUE(has(messages,
                  "range r3: producer s1 END is not necessarily before consumer s3 "
                  "put(?x6, ?x7)"));
  EXPECT_TRUE(has(messages, "range r3: s1 END has no effect 0"));
  EXPECT_TRUE(has(messages, "range r4: BEGIN cannot consume"));
}

TEST_F(WellFormedTest, RangesAndOrdersMustOnlyMentionLiveSteps) {
  const StepId pick = *plan_.add_primitive_step(kPick);
  const StepId put = *plan_.add_primitive_step(kPut);
  const StepId gone = *plan_.add_primitive_step(kPut);
  // Unowned, so it outlives `gone` and r0's arguments do codesignate.
  ASSERT_TRUE(plan_.codesignate(plan_.args(pick)[0], plan_.args(gone)[0]));
  ASSERT_TRUE(plan_.remove_step(gone));
  PlanTestAccess::push_range(plan_, {0, pick, 0, gone, 0});
  PlanTestAccess::push_range(plan_, {0, 42, 0, put, 0});
  PlanTestAccess::mark_dead(plan_, put);  // dead, but its order node lives on
  const Messages messages = check_well_formed(plan_);
  EXPECT_TRUE(has(messages, "range r0: consumer s4 is not a live step"));
  EXPECT_TRUE(has(messages, "range r1: producer s42 is not a live step"));
  EXPECT_TRUE(has(messages, "range r1: consumer s3 is not a live step"));
  EXPECT_TRUE(has(messages, "order: s0 < s3 mentions s3, which is not a live step"));
  EXPECT_TRUE(has(messages, "order: s3 < s1 mentions s3, which is not a live step"));
  EXPECT_TRUE(has(messages, "order: s3 put(?x6, ?x7) is not live but keeps an order node"));
  EXPECT_EQ(messages.size(), 6u) << ::testing::PrintToString(messages);
}

TEST_F(WellFormedTest, RangeIndexesMustListTheRange) {
  const StepId put = *plan_.add_primitive_step(kPut);
  ASSERT_TRUE(plan_.add_range(kBeginStep, *plan_.find_cwd_fact({kClear, {kB}}), put, 1));
  PlanTestAccess::unlist_consumed(plan_, put);
  EXPECT_EQ(check_well_formed(plan_), Messages{"range r0: missing from the ranges consumed by s2"});
}

TEST_F(WellFormedTest, UnsupportedRangesAreAFlawNotIllFormedness) {
  const StepId put = *plan_.add_primitive_step(kPut);
  const RangeId range = *plan_.add_range(kBeginStep, *plan_.find_cwd_fact({kClear, {kB}}), put, 1);
  ASSERT_TRUE(plan_.remove_cwd_fact({kClear, {kB}}));
  EXPECT_TRUE(check_well_formed(plan_).empty());
  EXPECT_EQ(plan_.unsupported_ranges(), std::vector<RangeId>{range});
}

TEST_F(WellFormedTest, ArgumentsMustFitTheirTypes) {
  const StepId pick = *plan_.add_primitive_step(kPick);
  PlanTestAccess::set_argument(plan_, pick, 0, kT);  // the table is no block
  EXPECT_EQ(check_well_formed(plan_),
            Messages{"binding: argument 1 (?x) of s2 pick(t, ?x5) is bound to t, which does not "
                     "fit its type"});
}

TEST_F(WellFormedTest, IvarsMustNotBeBoundToConstants) {
  const StepId sense = *plan_.add_primitive_step(kSense);
  PlanTestAccess::set_argument(plan_, sense, 0, kA);
  EXPECT_EQ(check_well_formed(plan_),
            Messages{"binding: Ivar argument 1 (?x) of s2 sense(a) is bound to the constant a"});
}

TEST_F(WellFormedTest, AnIvarTheWorldAnsweredMayBeBoundAndUndoRestoresTheHold) {
  const StepId sense = *plan_.add_primitive_step(kSense);
  const VarId ivar = plan_.args(sense)[0];
  EXPECT_FALSE(plan_.codesignate(ivar, kA)) << "planning must not bind an unsensed Ivar";
  const std::size_t mark = plan_.mark();
  ASSERT_TRUE(plan_.settle_ivar(ivar));
  EXPECT_FALSE(plan_.settle_ivar(ivar)) << "settled once";
  EXPECT_EQ(plan_.events().back().kind, EventKind::kIvarSettled);
  ASSERT_TRUE(plan_.codesignate(ivar, kA));
  EXPECT_EQ(check_well_formed(plan_), Messages{});
  plan_.undo_to(mark);
  EXPECT_TRUE(plan_.bindings().is_ivar(ivar));
  EXPECT_FALSE(plan_.bindings().value(ivar));
  EXPECT_FALSE(plan_.codesignate(ivar, kA));
}

TEST_F(WellFormedTest, EveryClassMustDenoteAnObject) {
  const StepId pick = *plan_.add_primitive_step(kPick);
  const VarId gripper = PlanTestAccess::add_raw_variable(
      plan_, task_.domain.actions[kGrab].parameters[0].type, pick, 0);
  PlanTestAccess::set_argument(plan_, pick, 0, gripper);
  EXPECT_EQ(check_well_formed(plan_),
            Messages{"binding: the class of ?x6 (argument 1 of s2 pick(?x6, ?x5)) can denote no "
                     "object"});
}

TEST_F(WellFormedTest, PostedConstraintsMustHold) {
  const StepId pick = *plan_.add_primitive_step(kPick);
  PlanTestAccess::push_constraint(plan_, false, plan_.args(pick)[0], plan_.args(pick)[0]);
  PlanTestAccess::push_constraint(plan_, true, kA, kB);
  EXPECT_EQ(check_well_formed(plan_), (Messages{"binding: ?x4 != ?x4 posted by none does not hold",
                                                "binding: a = b posted by none does not hold"}));
}

TEST(WellFormedHtn, InitialNetworkIsWellFormed) {
  const PlanningTask task = make_blocks_task(true);
  const Plan plan(task);
  EXPECT_TRUE(check_well_formed(plan).empty());
}

}  // namespace
}  // namespace ipem::blackboard

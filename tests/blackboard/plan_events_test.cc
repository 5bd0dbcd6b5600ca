// Undo of every event kind, subscriptions and event names.
#include <gtest/gtest.h>

#include <functional>
#include <utility>

#include "blackboard/events.h"
#include "blackboard/plan.h"
#include "blackboard/well_formed.h"
#include "tests/blackboard/plan_fixture.h"

namespace ipem::blackboard {
namespace {

using namespace blocks;

// A plan with some of everything, so that undo has state to get wrong.
class PlanUndoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::vector<VarId> c_on_a = {kC, kA};
    pick_ = *plan_.add_primitive_step(kPick, c_on_a);
    put_ = *plan_.add_primitive_step(kPut);
    move_ = *plan_.add_compound_step(kMove);
    ASSERT_TRUE(plan_.add_range(kBeginStep, *plan_.find_cwd_fact({kOn, {kC, kA}}), pick_, 0));
    ASSERT_TRUE(plan_.add_range(pick_, 0, put_, 0));
    ASSERT_TRUE(plan_.separate(plan_.args(put_)[1], kT, 3));
    ASSERT_TRUE(plan_.add_order(move_, put_));
    ASSERT_TRUE(plan_.set_step_state(pick_, StepState::kExecuting));
    ASSERT_TRUE(check_well_formed(plan_).empty());
  }

  // Runs `operation`, which must record exactly `kinds`, then checks that
  // undoing restores the exact earlier state and notifies in reverse.
  void expect_exact_undo(const std::function<bool()>& operation, std::vector<EventKind> kinds) {
    const std::string before = plan_.dump();
    const std::size_t mark = plan_.mark();
    std::vector<std::pair<EventKind, bool>> heard;
    const auto id = plan_.subscribe(kAllEvents, [&](const Event& event, bool undone) {
      heard.emplace_back(event.kind, undone);
    });
    ASSERT_TRUE(operation());
    std::vector<EventKind> recorded;
    for (std::size_t i = mark; i < plan_.events().size(); ++i)
      recorded.push_back(plan_.events()[i].kind);
    EXPECT_EQ(recorded, kinds);
    EXPECT_NE(plan_.dump(), before);
    EXPECT_TRUE(check_well_formed(plan_).empty());
    plan_.undo_to(mark);
    EXPECT_EQ(plan_.mark(), mark);
    EXPECT_EQ(plan_.dump(), before);
    EXPECT_TRUE(check_well_formed(plan_).empty());
    std::vector<std::pair<EventKind, bool>> expected;
    for (EventKind kind : kinds) expected.emplace_back(kind, false);
    for (auto it = kinds.rbegin(); it != kinds.rend(); ++it) expected.emplace_back(*it, true);
    EXPECT_EQ(heard, expected);
    plan_.unsubscribe(id);
  }

  PlanningTask task_ = make_blocks_task();
  Plan plan_{task_};
  StepId pick_ = 0, put_ = 0, move_ = 0;
};

TEST_F(PlanUndoTest, StepAdded) {
  expect_exact_undo([&] { return plan_.add_primitive_step(kPick).has_value(); },
                    {EventKind::kStepAdded});
  // The undone step's id and variables are handed out again.
  const StepId again = *plan_.add_primitive_step(kPut);
  EXPECT_EQ(again, move_ + 1);
}

TEST_F(PlanUndoTest, StepRemoved) {
  expect_exact_undo(
      [&] { return plan_.remove_step(pick_); },
      {EventKind::kRangeRemoved, EventKind::kBindingsWithdrawn, EventKind::kRangeRemoved,
       EventKind::kBindingsWithdrawn, EventKind::kBindingsWithdrawn, EventKind::kStepRemoved});
  EXPECT_TRUE(plan_.necessarily_before(kBeginStep, pick_));
  EXPECT_EQ(plan_.ranges_consumed_by(put_).size(), 1u);
}

TEST_F(PlanUndoTest, OrderAddedAndRemoved) {
  expect_exact_undo([&] { return plan_.add_order(pick_, move_); }, {EventKind::kOrderAdded});
  EXPECT_TRUE(plan_.possibly_before(move_, pick_));
  expect_exact_undo([&] { return plan_.remove_order(move_, put_); }, {EventKind::kOrderRemoved});
  EXPECT_TRUE(plan_.necessarily_before(move_, put_));
}

TEST_F(PlanUndoTest, BindingAndSeparationAdded) {
  expect_exact_undo([&] { return plan_.codesignate(plan_.args(move_)[0], kB, 4); },
                    {EventKind::kBindingAdded});
  EXPECT_FALSE(plan_.bindings().value(plan_.args(move_)[0]).has_value());
  expect_exact_undo([&] { return plan_.separate(plan_.args(move_)[0], plan_.args(put_)[0], 4); },
                    {EventKind::kSeparationAdded});
  EXPECT_TRUE(plan_.bindings().possibly_codesignate(plan_.args(move_)[0], plan_.args(put_)[0]));
}

TEST_F(PlanUndoTest, BindingsWithdrawn) {
  expect_exact_undo([&] { return plan_.withdraw(3); }, {EventKind::kBindingsWithdrawn});
  EXPECT_FALSE(plan_.bindings().possibly_codesignate(plan_.args(put_)[1], kT));
}

TEST_F(PlanUndoTest, RangeAddedAndRemoved) {
  const CwdFactId clear_b = *plan_.find_cwd_fact({kClear, {kB}});
  expect_exact_undo([&] { return plan_.add_range(kBeginStep, clear_b, put_, 1).has_value(); },
                    {EventKind::kBindingAdded, EventKind::kRangeAdded});
  const StepId other = *plan_.add_primitive_step(kPick);
  expect_exact_undo([&] { return plan_.add_range(put_, 0, other, 0).has_value(); },
                    {EventKind::kOrderAdded, EventKind::kBindingAdded, EventKind::kBindingAdded,
                     EventKind::kRangeAdded});
  // The range in the middle of the BEGIN list goes back to its place.
  ASSERT_TRUE(plan_.add_range(kBeginStep, clear_b, put_, 1));
  expect_exact_undo([&] { return plan_.remove_range(plan_.ranges_produced_by(kBeginStep)[0]); },
                    {EventKind::kRangeRemoved, EventKind::kBindingsWithdrawn});
}

TEST_F(PlanUndoTest, CwdFactAddedAndRemoved) {
  expect_exact_undo(
      [&] {
        return plan_.add_cwd_fact({kHolding, {kB}}).has_value();
      },
      {EventKind::kCwdFactAdded});
  EXPECT_FALSE(plan_.in_cwd({kHolding, {kB}}));
  expect_exact_undo(
      [&] {
        return plan_.remove_cwd_fact({kOn, {kC, kA}});
      },
      {EventKind::kCwdFactRemoved});
  EXPECT_TRUE(plan_.in_cwd({kOn, {kC, kA}}));
  EXPECT_TRUE(plan_.unsupported_ranges().empty());
}

TEST_F(PlanUndoTest, StepStateChanged) {
  expect_exact_undo([&] { return plan_.set_step_state(pick_, StepState::kTimedOut); },
                    {EventKind::kStepStateChanged});
  EXPECT_EQ(plan_.state(pick_), StepState::kExecuting);
}

TEST_F(PlanUndoTest, RangeKept) {
  const RangeId range = plan_.ranges_consumed_by(put_)[0];
  const std::size_t made = plan_.range_news_after(range);
  EXPECT_GT(made, 0u);
  expect_exact_undo([&] { return plan_.keep_range(range); }, {EventKind::kRangeKept});
  EXPECT_EQ(plan_.range_news_after(range), made);
  ASSERT_TRUE(plan_.keep_range(range));
  EXPECT_EQ(plan_.range_news_after(range), plan_.mark());
  // A kept range kept again moves on; undo goes back one keep at a time.
  const std::size_t first_keep = plan_.mark();
  ASSERT_TRUE(plan_.add_cwd_fact({kHolding, {kB}}));
  expect_exact_undo([&] { return plan_.keep_range(range); }, {EventKind::kRangeKept});
  EXPECT_EQ(plan_.range_news_after(range), first_keep);
  ASSERT_TRUE(plan_.remove_range(range));
  const std::size_t mark = plan_.mark();
  EXPECT_FALSE(plan_.keep_range(range));  // not live: nothing recorded
  EXPECT_EQ(plan_.mark(), mark);
}

// History positions: what reached the plan when, for "is it news to this
// range?" (Plan::range_news_after). The constructed plan is position 0.
TEST_F(PlanUndoTest, HistoryPositionsOfFactsStartsAndRanges) {
  EXPECT_EQ(plan_.cwd_fact_added_at(*plan_.find_cwd_fact({kOn, {kC, kA}})), 0u);
  EXPECT_GT(plan_.step_started_at(pick_), 0u);
  EXPECT_EQ(plan_.step_started_at(put_), 0u);
  const CwdFactId holding = *plan_.add_cwd_fact({kHolding, {kB}});
  EXPECT_EQ(plan_.cwd_fact_added_at(holding), plan_.mark());
  const std::size_t before = plan_.mark();
  ASSERT_TRUE(plan_.set_step_state(put_, StepState::kExecuting));
  EXPECT_EQ(plan_.step_started_at(put_), plan_.mark());
  EXPECT_GT(plan_.step_started_at(put_), plan_.range_news_after(plan_.ranges_consumed_by(put_)[0]));
  plan_.undo_to(before);
  EXPECT_EQ(plan_.step_started_at(put_), 0u);
  const RangeId range = *plan_.add_range(kBeginStep, *plan_.find_cwd_fact({kClear, {kB}}), put_, 1);
  EXPECT_EQ(plan_.range_news_after(range), plan_.mark());
  EXPECT_LT(plan_.cwd_fact_added_at(holding), plan_.range_news_after(range));
}

TEST_F(PlanUndoTest, StepExpanded) {
  const std::vector<VarId> pick_args = {plan_.args(move_)[0], kFreshVariable};
  const StepId child_pick = *plan_.add_primitive_step(kPick, pick_args);
  const std::vector<VarId> put_args = {plan_.args(move_)[0], plan_.args(move_)[1]};
  const StepId child_put = *plan_.add_primitive_step(kPut, put_args);
  expect_exact_undo(
      [&] {
        return plan_.expand(move_, kMoveMethod, {child_pick, child_put});
      },
      {EventKind::kOrderAdded, EventKind::kOrderAdded, EventKind::kStepExpanded});
  EXPECT_TRUE(plan_.alive(move_));
  EXPECT_EQ(plan_.parent(child_pick), kNoStep);
  EXPECT_TRUE(plan_.children(move_).empty());
  // After the undo the same expansion is possible again.
  EXPECT_TRUE(plan_.expand(move_, kMoveMethod, {child_pick, child_put}));
}

TEST_F(PlanUndoTest, UndoToTheBaseRestoresTheConstructedPlan) {
  const Plan fresh(task_);
  plan_.undo_to(0);
  EXPECT_EQ(plan_.dump(), fresh.dump());
  EXPECT_THROW(plan_.undo_to(1), std::out_of_range);
}

TEST_F(PlanUndoTest, MovedPlanKeepsItsLiteralsAndHistory) {
  const std::string before = plan_.dump();
  const std::size_t mark = plan_.mark();
  Plan moved(std::move(plan_));
  EXPECT_EQ(moved.dump(), before);
  EXPECT_EQ(moved.preconditions(pick_)[0].args[0], moved.args(pick_)[0]);
  EXPECT_EQ(moved.bindings().value(moved.preconditions(pick_)[0].args[0]), kC);
  EXPECT_EQ(moved.effects(kBeginStep)[2].args[1], kA);
  ASSERT_TRUE(moved.add_cwd_fact({kHolding, {kB}}));
  moved.undo_to(mark);
  EXPECT_EQ(moved.dump(), before);
  moved.undo_to(0);
  EXPECT_EQ(moved.dump(), Plan(task_).dump());
}

TEST(PlanSubscriptions, FilterByKindAndReportUndone) {
  const PlanningTask task = make_blocks_task();
  Plan plan(task);
  std::vector<std::pair<Event, bool>> steps;
  std::vector<std::pair<Event, bool>> ranges;
  const auto step_id =
      plan.subscribe(EventKind::kStepAdded | EventKind::kStepRemoved,
                     [&](const Event& e, bool undone) { steps.emplace_back(e, undone); });
  plan.subscribe(event_mask(EventKind::kRangeAdded),
                 [&](const Event& e, bool undone) { ranges.emplace_back(e, undone); });
  const std::size_t mark = plan.mark();
  const StepId pick = *plan.add_primitive_step(kPick);
  ASSERT_TRUE(plan.add_range(kBeginStep, *plan.find_cwd_fact({kOn, {kC, kA}}), pick, 0));
  ASSERT_TRUE(plan.add_cwd_fact({kHolding, {kA}}));
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_EQ(steps[0].first.kind, EventKind::kStepAdded);
  EXPECT_EQ(steps[0].first.step, pick);
  EXPECT_FALSE(steps[0].second);
  ASSERT_EQ(ranges.size(), 1u);
  EXPECT_EQ(ranges[0].first.range, 0u);

  plan.undo_to(mark);
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[1].first, steps[0].first);
  EXPECT_TRUE(steps[1].second);
  ASSERT_EQ(ranges.size(), 2u);
  EXPECT_TRUE(ranges[1].second);

  EXPECT_TRUE(plan.unsubscribe(step_id));
  EXPECT_FALSE(plan.unsubscribe(step_id));
  ASSERT_TRUE(plan.add_primitive_step(kPick));
  EXPECT_EQ(steps.size(), 2u);
}

TEST(PlanSubscriptions, ListenersMayUnsubscribeAndSubscribeWhileNotified) {
  const PlanningTask task = make_blocks_task();
  Plan plan(task);
  int once_calls = 0, late_calls = 0, steady_calls = 0;
  Plan::SubscriptionId once = 0;
  once = plan.subscribe(kAllEvents, [&](const Event&, bool) {
    ++once_calls;
    plan.unsubscribe(once);
    plan.subscribe(kAllEvents, [&](const Event&, bool) { ++late_calls; });
  });
  plan.subscribe(kAllEvents, [&](const Event&, bool) { ++steady_calls; });
  ASSERT_TRUE(plan.add_primitive_step(kSense));
  EXPECT_EQ(once_calls, 1);
  EXPECT_EQ(steady_calls, 1);
  EXPECT_EQ(late_calls, 0);  // subscribed during the event, hears the next
  ASSERT_TRUE(plan.add_primitive_step(kSense));
  EXPECT_EQ(once_calls, 1);
  EXPECT_EQ(steady_calls, 2);
  EXPECT_EQ(late_calls, 1);
}

TEST(EventKinds, NamesRoundTripAndMasksParse) {
  ASSERT_EQ(all_event_kinds().size(), kEventKindCount);
  for (EventKind kind : all_event_kinds()) {
    EXPECT_EQ(parse_event_kind(to_string(kind)), kind);
    EXPECT_TRUE(mask_contains(kAllEvents, kind));
  }
  EXPECT_EQ(to_string(EventKind::kStepAdded), "StepAdded");
  EXPECT_EQ(to_string(EventKind::kBindingsWithdrawn), "BindingsWithdrawn");
  EXPECT_EQ(parse_event_kind("rangeremoved"), EventKind::kRangeRemoved);
  EXPECT_EQ(parse_event_kind(" CwdFactAdded "), EventKind::kCwdFactAdded);
  EXPECT_FALSE(parse_event_kind("StepAddedd").has_value());

  const EventMask mask = EventKind::kStepAdded | EventKind::kRangeRemoved;
  EXPECT_TRUE(mask_contains(mask, EventKind::kStepAdded));
  EXPECT_FALSE(mask_contains(mask, EventKind::kStepRemoved));
  EXPECT_EQ(parse_event_mask("StepAdded, rangeremoved"), mask);
  EXPECT_EQ(parse_event_mask("StepAdded|RangeRemoved"), mask);
  EXPECT_EQ(parse_event_mask("all"), kAllEvents);
  EXPECT_EQ(parse_event_mask("none"), kNoEvents);
  EXPECT_FALSE(parse_event_mask("StepAdded,Nope").has_value());
  EXPECT_EQ(describe_event_mask(mask), "StepAdded,RangeRemoved");
  EXPECT_EQ(parse_event_mask(describe_event_mask(kAllEvents)), kAllEvents);

  Event order;
  order.kind = EventKind::kOrderAdded;
  order.step = 3;
  order.other_step = 5;
  EXPECT_EQ(describe_event(order), "OrderAdded s3 < s5");
  Event kept;
  kept.kind = EventKind::kRangeKept;
  kept.range = 4;
  EXPECT_EQ(describe_event(kept), "RangeKept r4");
  EXPECT_EQ(parse_event_kind("rangekept"), EventKind::kRangeKept);
}

}  // namespace
}  // namespace ipem::blackboard

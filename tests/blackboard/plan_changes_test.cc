// Plan::changes_since (blackboard/plan_changes.h): what a stretch of events
// changed, net, through the order closure and whole codesignation classes.

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "blackboard/plan.h"
#include "tests/blackboard/plan_fixture.h"

namespace ipem::blackboard {
namespace {

using namespace blocks;

std::vector<std::uint32_t> ids(const IdSet& set) { return {set.ids().begin(), set.ids().end()}; }

class PlanChangesTest : public ::testing::Test {
 protected:
  PlanChangesTest() : task_(make_blocks_task()), plan_(task_) {}

  StepId pick() { return *plan_.add_primitive_step(kPick); }
  VarId arg(StepId step, std::uint32_t i) { return plan_.args(step)[i]; }

  PlanningTask task_;
  Plan plan_;
};

TEST_F(PlanChangesTest, AnOrderReachesBothSidesOfTheClosure) {
  const StepId s2 = pick(), s3 = pick(), s4 = pick(), s5 = pick();
  ASSERT_TRUE(plan_.add_order(s2, s3));
  ASSERT_TRUE(plan_.add_order(s4, s5));
  std::size_t mark = plan_.mark();
  ASSERT_TRUE(plan_.add_order(s3, s4));
  PlanChanges changes = plan_.changes_since(mark);
  EXPECT_EQ(ids(changes.ordered_steps()), (std::vector<std::uint32_t>{s2, s3, s4, s5}));
  EXPECT_TRUE(changes.unordered_steps().empty());
  // Pair by pair, and which steps have other predecessors now.
  EXPECT_TRUE(changes.order_changed(s2, s5));
  EXPECT_TRUE(changes.order_changed(s5, s2));
  EXPECT_TRUE(changes.order_changed(s3, s4));
  EXPECT_FALSE(changes.order_changed(s2, s3));
  EXPECT_FALSE(changes.order_changed(s4, s5));
  EXPECT_FALSE(changes.order_changed(kBeginStep, s4));
  EXPECT_TRUE(changes.predecessors_changed(s4));
  EXPECT_TRUE(changes.predecessors_changed(s5));
  EXPECT_FALSE(changes.predecessors_changed(s3));
  EXPECT_FALSE(changes.predecessors_changed(s2));
  EXPECT_EQ(changes.kinds(), event_mask(EventKind::kOrderAdded));
  EXPECT_EQ(changes.from(), mark);
  EXPECT_EQ(changes.to(), plan_.mark());
  ASSERT_EQ(changes.events().size(), 1u);

  // An order already implied changes no pair; only its ends are touched.
  mark = plan_.mark();
  ASSERT_TRUE(plan_.add_order(s2, s5));
  changes = plan_.changes_since(mark);
  EXPECT_TRUE(changes.ordered_steps().empty());
  EXPECT_EQ(ids(changes.touched_steps()), (std::vector<std::uint32_t>{s2, s5}));

  // Removing the edge in the middle unorders both sides again, but s2 < s5
  // stays (explicit now).
  mark = plan_.mark();
  ASSERT_TRUE(plan_.remove_order(s3, s4));
  changes = plan_.changes_since(mark);
  EXPECT_EQ(ids(changes.unordered_steps()), (std::vector<std::uint32_t>{s2, s3, s4, s5}));
  EXPECT_TRUE(changes.ordered_steps().empty());
}

TEST_F(PlanChangesTest, ChangesAreNetOverTheStretch) {
  const StepId s2 = pick(), s3 = pick();
  const std::size_t mark = plan_.mark();
  ASSERT_TRUE(plan_.add_order(s2, s3));
  ASSERT_TRUE(plan_.remove_order(s2, s3));
  const PlanChanges changes = plan_.changes_since(mark);
  EXPECT_TRUE(changes.ordered_steps().empty());
  EXPECT_TRUE(changes.unordered_steps().empty());
  EXPECT_EQ(changes.events().size(), 2u);
}

TEST_F(PlanChangesTest, AnExcisionUnordersWhatWasOrderedThroughTheStep) {
  const StepId s2 = pick(), s3 = pick(), s4 = pick();
  ASSERT_TRUE(plan_.add_order(s2, s3));
  ASSERT_TRUE(plan_.add_order(s3, s4));
  const std::size_t mark = plan_.mark();
  ASSERT_TRUE(plan_.remove_step(s3));
  const PlanChanges changes = plan_.changes_since(mark);
  EXPECT_TRUE(changes.unordered_steps().contains(s2));
  EXPECT_TRUE(changes.unordered_steps().contains(s4));
  EXPECT_EQ(ids(changes.changed_steps()), std::vector<std::uint32_t>{s3});
}

TEST_F(PlanChangesTest, ABindingReachesItsWholeClass) {
  const StepId s2 = pick(), s3 = pick(), s4 = pick();
  ASSERT_TRUE(plan_.codesignate(arg(s3, 0), kA));  // s3's block is a
  std::size_t mark = plan_.mark();
  ASSERT_TRUE(plan_.codesignate(arg(s2, 0), kA));
  PlanChanges changes = plan_.changes_since(mark);
  EXPECT_TRUE(changes.regrouped_nodes().contains(arg(s3, 0)));
  EXPECT_TRUE(changes.regrouped_nodes().contains(kA));
  EXPECT_EQ(ids(changes.regrouped_steps()), (std::vector<std::uint32_t>{s2, s3}));
  EXPECT_FALSE(changes.rebound_steps().contains(s4));

  // Codesignating nodes that already codesignate joins nothing.
  mark = plan_.mark();
  ASSERT_TRUE(plan_.codesignate(arg(s2, 0), arg(s3, 0)));
  changes = plan_.changes_since(mark);
  EXPECT_TRUE(changes.regrouped_nodes().empty());
  EXPECT_TRUE(changes.rebound_nodes().empty());

  // A separation rebinds both classes without regrouping them.
  mark = plan_.mark();
  ASSERT_TRUE(plan_.separate(arg(s4, 0), arg(s2, 1)));
  changes = plan_.changes_since(mark);
  EXPECT_TRUE(changes.regrouped_nodes().empty());
  EXPECT_TRUE(changes.rebound_steps().contains(s4));
  EXPECT_TRUE(changes.rebound_steps().contains(s2));
}

TEST_F(PlanChangesTest, AClassThatGetsAConstantRebindsTheClassesSeparatedFromIt) {
  const StepId s2 = pick(), s3 = pick();
  ASSERT_TRUE(plan_.separate(arg(s2, 0), arg(s3, 0)));
  const std::size_t mark = plan_.mark();
  ASSERT_TRUE(plan_.codesignate(arg(s2, 0), kB));  // b leaves s3's block's domain
  const PlanChanges changes = plan_.changes_since(mark);
  EXPECT_FALSE(changes.regrouped_nodes().contains(arg(s3, 0)));
  EXPECT_TRUE(changes.rebound_nodes().contains(arg(s3, 0)));
  EXPECT_TRUE(changes.rebound_steps().contains(s3));
}

TEST_F(PlanChangesTest, AWithdrawalRegroupsTheClassesItSplits) {
  const StepId s2 = pick(), s3 = pick();
  ASSERT_TRUE(plan_.codesignate(arg(s2, 0), arg(s3, 0), 7));
  const std::size_t mark = plan_.mark();
  ASSERT_TRUE(plan_.withdraw(7));
  const PlanChanges changes = plan_.changes_since(mark);
  EXPECT_TRUE(changes.regrouped_nodes().contains(arg(s2, 0)));
  EXPECT_TRUE(changes.regrouped_nodes().contains(arg(s3, 0)));
  EXPECT_EQ(ids(changes.regrouped_steps()), (std::vector<std::uint32_t>{s2, s3}));
}

TEST_F(PlanChangesTest, AStepBoundAsItComesRegroupsTheClassesItJoins) {
  const StepId s2 = pick();
  const std::size_t mark = plan_.mark();
  const std::vector<VarId> bind = {arg(s2, 0), kFreshVariable};
  const StepId s3 = *plan_.add_primitive_step(kPut, bind);
  const PlanChanges changes = plan_.changes_since(mark);
  EXPECT_EQ(ids(changes.changed_steps()), std::vector<std::uint32_t>{s3});
  EXPECT_EQ(ids(changes.regrouped_steps()), (std::vector<std::uint32_t>{s2, s3}));
  // New: ordered after BEGIN and before END.
  EXPECT_TRUE(changes.ordered_steps().contains(s3));
  EXPECT_TRUE(changes.ordered_steps().contains(kBeginStep));
}

TEST_F(PlanChangesTest, RangesAndFactsNameTheirSteps) {
  const StepId s2 = pick();
  const CwdFactId clear_b = *plan_.find_cwd_fact(GroundAtom{kClear, {kB}});
  std::size_t mark = plan_.mark();
  const RangeId r = *plan_.add_range(kBeginStep, clear_b, s2, 1);
  PlanChanges changes = plan_.changes_since(mark);
  EXPECT_EQ(std::vector<RangeId>(changes.added_ranges().begin(), changes.added_ranges().end()),
            std::vector<RangeId>{r});
  EXPECT_TRUE(changes.touched_steps().contains(s2));
  EXPECT_TRUE(changes.touched_steps().contains(kBeginStep));

  mark = plan_.mark();
  ASSERT_TRUE(plan_.remove_cwd_fact(GroundAtom{kClear, {kB}}));
  changes = plan_.changes_since(mark);
  EXPECT_EQ(std::vector<CwdFactId>(changes.removed_facts().begin(), changes.removed_facts().end()),
            std::vector<CwdFactId>{clear_b});
  EXPECT_EQ(ids(changes.touched_steps()), (std::vector<std::uint32_t>{kBeginStep, s2}));

  mark = plan_.mark();
  ASSERT_TRUE(plan_.remove_range(r));
  changes = plan_.changes_since(mark);
  EXPECT_EQ(std::vector<RangeId>(changes.removed_ranges().begin(), changes.removed_ranges().end()),
            std::vector<RangeId>{r});
  EXPECT_EQ(changes.kinds(), EventKind::kRangeRemoved | EventKind::kBindingsWithdrawn);
}

TEST_F(PlanChangesTest, AnExpansionChangesTheCompoundAndItsChildren) {
  const StepId compound = *plan_.add_compound_step(kMove);
  const std::size_t mark = plan_.mark();
  ASSERT_TRUE(plan_.expand(compound, kStayMethod, {}));
  const PlanChanges changes = plan_.changes_since(mark);
  EXPECT_EQ(ids(changes.changed_steps()), std::vector<std::uint32_t>{compound});
  EXPECT_TRUE(changes.unordered_steps().contains(compound));
}

TEST_F(PlanChangesTest, NothingSinceNow) {
  pick();
  const PlanChanges changes = plan_.changes_since(plan_.mark());
  EXPECT_TRUE(changes.events().empty());
  EXPECT_EQ(changes.kinds(), kNoEvents);
  EXPECT_TRUE(changes.touched_steps().empty());
  EXPECT_THROW(plan_.changes_since(plan_.mark() + 1), std::out_of_range);
}

}  // namespace
}  // namespace ipem::blackboard

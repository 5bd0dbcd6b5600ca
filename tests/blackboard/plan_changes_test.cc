// Plan::changes_since (blackboard/plan_changes.h): what a stretch of events
// changed, net, through the order closure and the codesignation classes.

#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <random>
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

TEST_F(PlanChangesTest, ABindingOfUnboundClassesReachesTheWholeClass) {
  const StepId s2 = pick(), s3 = pick(), s4 = pick();
  const std::size_t mark = plan_.mark();
  ASSERT_TRUE(plan_.codesignate(arg(s2, 0), arg(s3, 0)));
  const PlanChanges changes = plan_.changes_since(mark);
  EXPECT_TRUE(changes.regrouped_nodes().contains(arg(s2, 0)));
  EXPECT_TRUE(changes.regrouped_nodes().contains(arg(s3, 0)));
  EXPECT_EQ(ids(changes.regrouped_steps()), (std::vector<std::uint32_t>{s2, s3}));
  EXPECT_FALSE(changes.rebound_steps().contains(s4));
}

TEST_F(PlanChangesTest, ABindingToABoundClassReachesOnlyTheSideItBinds) {
  const StepId s2 = pick(), s3 = pick(), s4 = pick(), s5 = pick();
  ASSERT_TRUE(plan_.codesignate(arg(s3, 0), kA));  // s3's block is a
  ASSERT_TRUE(plan_.separate(arg(s3, 0), arg(s5, 0)));
  std::size_t mark = plan_.mark();
  // s2's block joins a's class, which keeps its root and its constant: s3
  // (and s5, separated from a already) answer as before against any node
  // outside s2's side.
  ASSERT_TRUE(plan_.codesignate(arg(s2, 0), kA));
  PlanChanges changes = plan_.changes_since(mark);
  EXPECT_TRUE(changes.regrouped_nodes().contains(arg(s2, 0)));
  EXPECT_FALSE(changes.regrouped_nodes().contains(arg(s3, 0)));
  EXPECT_FALSE(changes.regrouped_nodes().contains(kA));
  EXPECT_EQ(ids(changes.regrouped_steps()), (std::vector<std::uint32_t>{s2}));
  EXPECT_EQ(ids(changes.rebound_steps()), (std::vector<std::uint32_t>{s2}));
  // The pair that changed has a node on the list.
  EXPECT_TRUE(plan_.bindings().necessarily_codesignate(arg(s2, 0), arg(s3, 0)));

  // An unbound class bigger than the bound one takes the root: its whole
  // class is reached (find answers otherwise for a's side too).
  const StepId s6 = pick(), s7 = pick();
  ASSERT_TRUE(plan_.codesignate(arg(s4, 0), arg(s5, 1)));
  ASSERT_TRUE(plan_.codesignate(arg(s4, 0), arg(s7, 0)));
  ASSERT_TRUE(plan_.codesignate(arg(s6, 0), kB));
  mark = plan_.mark();
  ASSERT_TRUE(plan_.codesignate(arg(s4, 0), kB));
  changes = plan_.changes_since(mark);
  EXPECT_TRUE(changes.regrouped_nodes().contains(arg(s6, 0)));
  EXPECT_TRUE(changes.regrouped_nodes().contains(kB));
  EXPECT_TRUE(changes.regrouped_nodes().contains(arg(s5, 1)));
  EXPECT_EQ(ids(changes.regrouped_steps()), (std::vector<std::uint32_t>{s4, s5, s6, s7}));
  // s5's block, separated from s5's location, may no longer be b.
  EXPECT_TRUE(changes.rebound_nodes().contains(arg(s5, 0)));
}

TEST_F(PlanChangesTest, ABindingThatJoinsNothingReachesNothing) {
  const StepId s2 = pick(), s3 = pick(), s4 = pick();
  ASSERT_TRUE(plan_.codesignate(arg(s3, 0), kA));
  ASSERT_TRUE(plan_.codesignate(arg(s2, 0), kA));
  PlanChanges changes;
  std::size_t mark = 0;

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

// What the codesignation answers, node by node and pair by pair.
struct BindingAnswers {
  std::vector<std::optional<ObjectId>> values;
  std::vector<std::vector<ObjectId>> domains;
  std::vector<std::vector<bool>> necessarily, possibly;

  explicit BindingAnswers(const Codesignation& bindings) {
    const std::size_t n = bindings.node_count();
    necessarily.assign(n, std::vector<bool>(n));
    possibly.assign(n, std::vector<bool>(n));
    for (VarId u = 0; u < n; ++u) {
      values.push_back(bindings.value(u));
      domains.push_back(bindings.domain(u));
      for (VarId v = 0; v < n; ++v) {
        necessarily[u][v] = bindings.necessarily_codesignate(u, v);
        possibly[u][v] = bindings.possibly_codesignate(u, v);
      }
    }
  }
};

// Every answer that changed has a node on the lists (plan_changes.h): a
// node's own answers on its list, a pair's on one of its two nodes; for
// random steps, bindings to objects and to each other, separations and
// withdrawals.
TEST_F(PlanChangesTest, EveryChangedAnswerHasANodeOnTheLists) {
  std::mt19937 random(7);
  const auto below = [&](std::size_t n) {
    return static_cast<std::size_t>(std::uniform_int_distribution<std::size_t>(0, n - 1)(random));
  };
  std::size_t checked = 0;
  for (int round = 0; round < 40; ++round) {
    Plan plan(task_);
    for (int op = 0; op < 30; ++op) {
      const BindingAnswers before(plan.bindings());
      const std::size_t nodes = plan.bindings().node_count();
      const std::size_t mark = plan.mark();
      const auto node = [&] { return static_cast<VarId>(below(nodes)); };
      const auto owner = [&] { return static_cast<ConstraintOwner>(below(3)); };
      switch (below(op < 4 ? 1 : 6)) {
        case 0: {
          std::vector<VarId> bind(2, kFreshVariable);
          for (VarId& to : bind)
            if (below(3) == 0) to = node();
          plan.add_primitive_step(below(2) == 0 ? kPick : kPut, bind);
          break;
        }
        case 1:
        case 2:
          plan.codesignate(node(), node(), owner());
          break;
        case 3:
        case 4:
          plan.separate(node(), node(), owner());
          break;
        default:
          plan.withdraw(1 + owner());
          break;
      }
      const BindingAnswers after(plan.bindings());
      const PlanChanges changes = plan.changes_since(mark);
      const IdSet& regrouped = changes.regrouped_nodes();
      const IdSet& rebound = changes.rebound_nodes();
      for (VarId u = 0; u < nodes; ++u) {
        EXPECT_TRUE(after.values[u] == before.values[u] || regrouped.contains(u)) << "value " << u;
        EXPECT_TRUE(after.domains[u] == before.domains[u] || rebound.contains(u)) << "domain " << u;
        for (VarId v = 0; v < nodes; ++v) {
          EXPECT_TRUE(after.necessarily[u][v] == before.necessarily[u][v] ||
                      regrouped.contains(u) || regrouped.contains(v))
              << "necessarily " << u << " " << v << " round " << round << " op " << op;
          EXPECT_TRUE(after.possibly[u][v] == before.possibly[u][v] || rebound.contains(u) ||
                      rebound.contains(v))
              << "possibly " << u << " " << v << " round " << round << " op " << op;
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 10000u);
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

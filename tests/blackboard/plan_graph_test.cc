#include "blackboard/plan_graph.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <boost/graph/topological_sort.hpp>
#include <iterator>
#include <sstream>

#include "tests/blackboard/plan_fixture.h"
#include "tests/blackboard/random_plan.h"

namespace ipem::blackboard {
namespace {

using namespace blocks;

// True when `order` lists each live step once and respects every order.
::testing::AssertionResult is_linearization(const Plan& plan, const std::vector<StepId>& order) {
  std::vector<StepId> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  if (sorted != plan.live_steps()) return ::testing::AssertionFailure() << "not the live steps";
  std::vector<std::size_t> position(plan.step_count());
  for (std::size_t i = 0; i < order.size(); ++i) position[order[i]] = i;
  for (StepId a : order)
    for (StepId b : order)
      if (plan.necessarily_before(a, b) && position[a] >= position[b])
        return ::testing::AssertionFailure() << "s" << a << " must precede s" << b;
  return ::testing::AssertionSuccess();
}

TEST(TopologicalOrder, TakesTheSmallestReadyStepFirst) {
  const PlanningTask task = make_blocks_task();
  Plan plan(task);
  const StepId s2 = *plan.add_primitive_step(kSense);
  const StepId s3 = *plan.add_primitive_step(kSense);
  const StepId s4 = *plan.add_primitive_step(kSense);
  const StepId s5 = *plan.add_primitive_step(kSense);
  ASSERT_TRUE(plan.add_order(s4, s2));
  ASSERT_TRUE(plan.add_order(s3, s2));
  EXPECT_EQ(topological_order(plan), (std::vector<StepId>{kBeginStep, s3, s4, s2, s5, kEndStep}));
  ASSERT_TRUE(plan.remove_step(s3));
  EXPECT_EQ(topological_order(plan), (std::vector<StepId>{kBeginStep, s4, s2, s5, kEndStep}));
}

TEST(TopologicalOrder, LinearizesRandomPlansLikeBoost) {
  for (unsigned seed : {5u, 6u, 7u, 8u}) {
    const PlanningTask task = make_blocks_task(seed % 2 == 0);
    Plan plan(task);
    RandomPlanDriver driver(plan, seed);
    for (int i = 0; i < 300; ++i) {
      driver.step();
      if (i % 10 != 0) continue;
      const std::vector<StepId> order = topological_order(plan);
      ASSERT_TRUE(is_linearization(plan, order)) << "seed " << seed << " iteration " << i;
      EXPECT_EQ(order.front(), kBeginStep);
      EXPECT_EQ(order.back(), kEndStep);

      // Boost's own sort of the same graph must also be a linearization, and
      // when the order is total the two must agree.
      const PlanBoostGraph graph = make_plan_graph(plan);
      std::vector<PlanBoostGraph::vertex_descriptor> reversed;
      boost::topological_sort(graph, std::back_inserter(reversed));
      std::vector<StepId> from_boost;
      for (auto it = reversed.rbegin(); it != reversed.rend(); ++it)
        from_boost.push_back(graph[*it].step);
      ASSERT_TRUE(is_linearization(plan, from_boost));
      bool total = true;
      for (std::size_t k = 0; k + 1 < order.size(); ++k)
        total = total && plan.necessarily_before(order[k], order[k + 1]);
      if (total) {
        EXPECT_EQ(order, from_boost);
      }

      // Smallest first: no later step could have been placed earlier.
      for (std::size_t k = 0; k < order.size(); ++k)
        for (std::size_t later = k + 1; later < order.size(); ++later) {
          if (order[later] > order[k]) continue;
          bool blocked = false;
          for (std::size_t j = k; j < later && !blocked; ++j)
            blocked = plan.necessarily_before(order[j], order[later]);
          ASSERT_TRUE(blocked) << "s" << order[later] << " was ready before s" << order[k];
        }
    }
  }
}

TEST(PlanGraph, HoldsLiveStepsOrdersAndOptionallyRanges) {
  const PlanningTask task = make_blocks_task();
  Plan plan(task);
  const StepId pick = *plan.add_primitive_step(kPick);
  const StepId put = *plan.add_primitive_step(kPut);
  const StepId gone = *plan.add_primitive_step(kSense);
  ASSERT_TRUE(plan.add_range(pick, 0, put, 0));
  ASSERT_TRUE(plan.remove_step(gone));
  const PlanBoostGraph orders = make_plan_graph(plan);
  EXPECT_EQ(boost::num_vertices(orders), 4u);
  EXPECT_EQ(boost::num_edges(orders), plan.orders().edges().size());
  const PlanBoostGraph with_ranges = make_plan_graph(plan, true);
  EXPECT_EQ(boost::num_edges(with_ranges), plan.orders().edges().size() + 1);
  EXPECT_EQ(with_ranges[2].step, pick);
}

TEST(WriteDot, LabelsStepsStatesOrdersAndRanges) {
  const PlanningTask task = make_blocks_task();
  Plan plan(task);
  const std::vector<VarId> c_on_a = {kC, kA};
  const StepId pick = *plan.add_primitive_step(kPick, c_on_a);
  const StepId put = *plan.add_primitive_step(kPut);
  const StepId move = *plan.add_compound_step(kMove);
  const StepId gone = *plan.add_primitive_step(kSense);
  ASSERT_TRUE(plan.add_range(kBeginStep, *plan.find_cwd_fact({kOn, {kC, kA}}), pick, 0));
  ASSERT_TRUE(plan.add_range(pick, 0, put, 0));
  const RangeId clear_b = *plan.add_range(kBeginStep, *plan.find_cwd_fact({kClear, {kB}}), put, 1);
  ASSERT_TRUE(plan.set_step_state(pick, StepState::kExecuting));
  ASSERT_TRUE(plan.remove_step(gone));
  ASSERT_TRUE(plan.remove_cwd_fact({kClear, {kB}}));
  std::ostringstream out;
  write_dot(plan, out);
  const std::string dot = out.str();
  auto contains = [&](const std::string& text) { return dot.find(text) != std::string::npos; };

  EXPECT_EQ(dot.rfind("digraph G {", 0), 0u) << dot;
  EXPECT_TRUE(contains("rankdir=LR;")) << dot;
  EXPECT_TRUE(contains("s0[label=\"s0 BEGIN [executing]\", shape=doubleoctagon")) << dot;
  EXPECT_TRUE(contains("s1[label=\"s1 END\", shape=doubleoctagon]")) << dot;
  EXPECT_TRUE(contains("s2[label=\"s2 pick(c, a) [executing]\", shape=box, style=filled")) << dot;
  EXPECT_TRUE(contains("s3[label=\"s3 put(c, b)\", shape=box]")) << dot;
  EXPECT_TRUE(contains("s" + std::to_string(move) + "[label=\"s4 move(?x8, ?x9)\", shape=ellipse]"))
      << dot;
  EXPECT_FALSE(contains("sense")) << dot;  // removed steps are not drawn
  EXPECT_TRUE(contains("s2->s3 [style=solid]")) << dot;
  EXPECT_TRUE(contains("s0->s4 [style=solid]")) << dot;
  EXPECT_TRUE(contains("s0->s2 [style=dashed, label=\"r0 on(c, a)\"]")) << dot;
  EXPECT_TRUE(contains("s2->s3 [style=dashed, label=\"r1 holding(c)\"]")) << dot;
  EXPECT_TRUE(contains("s0->s3 [style=dashed, label=\"r" + std::to_string(clear_b) +
                       " clear(b)\", color=red]"))
      << dot;
  EXPECT_EQ(dot.substr(dot.size() - 2), "}\n");
}

}  // namespace
}  // namespace ipem::blackboard

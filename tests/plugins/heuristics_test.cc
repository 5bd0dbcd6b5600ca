// The per-task cache of the heuristic tables (plugins/heuristics/heuristics.h),
// and the tables on the shared IPC benchmarks: every goal of rovers and
// logistics has a finite cost, gripper's relaxed plan moves once. The
// tables themselves are tested in relaxed_costs_test.cc,
// relaxed_plan_test.cc and task_costs_test.cc.

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "plugins/heuristics/heuristics.h"
#include "plugins/heuristics/relaxed_costs.h"
#include "plugins/heuristics/relaxed_plan.h"
#include "plugins/reduce/reachability.h"
#include "tests/plugins/ground_support.h"
#include "tests/plugins/heuristics_support.h"
#include "tests/plugins/plugin_test_support.h"

namespace ipem::plugins::testing {
namespace {

using heuristics::kInfiniteCost;
using heuristics::relaxed_plan_cost;
using heuristics::RelaxedCosts;
using heuristics::RelaxedPlanScratch;

TEST(HeuristicsCache, ComputesOncePerTaskForEveryThread) {
  const bb::PlanningTask first = read_text(kChainDomain, kChainProblem);
  const bb::PlanningTask second =
      read_example("transport/domain.hddl", "transport/two-packages.hddl");
  const heuristics::HeuristicsCache cache;
  std::vector<std::shared_ptr<const heuristics::TaskHeuristics>> seen(8);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < seen.size(); ++i)
    threads.emplace_back([&, i] { seen[i] = cache.get(i % 2 == 0 ? first : second); });
  for (std::thread& thread : threads) thread.join();
  for (std::size_t i = 2; i < seen.size(); ++i) EXPECT_EQ(seen[i], seen[i % 2]);
  EXPECT_NE(seen[0], seen[1]);
  EXPECT_EQ(seen[0]->relaxed.cost(atom(first, "joined", {})), 4.0);
  EXPECT_EQ(seen[1]->decomposition.min_primitive_steps(compound(second, "deliver")), 2.0);

  const auto shared = heuristics::shared_heuristics(first);
  EXPECT_EQ(heuristics::shared_heuristics(first), shared);
  EXPECT_NE(heuristics::shared_heuristics(second), shared);
  EXPECT_EQ(shared->relaxed.cost(atom(first, "p3", {})), 3.0);
}

// ---- the shared IPC benchmarks -------------------------------------------

const std::filesystem::path kBenchmarks = IPEM_SHARED_BENCHMARKS;

void expect_every_goal_reachable(const std::string& domain, const std::string& problem) {
  bb::PlanningTask task = pddl::read_files(kBenchmarks / domain, kBenchmarks / problem);
  blackboard::prepare_hierarchical_task(task);
  const RelaxedCosts costs(task);
  ASSERT_TRUE(task.problem.has_goal);
  bb::Plan plan(task);
  const auto goals = plan.preconditions(bb::kEndStep);
  ASSERT_EQ(goals.size(), task.problem.goal.literals.size());
  for (std::size_t g = 0; g < goals.size(); ++g) {
    const bb::Literal& literal = task.problem.goal.literals[g];
    bb::GroundAtom ground{literal.atom.predicate, {}};
    for (const bb::Term& term : literal.atom.args) ground.args.push_back(term.index);
    const double cost = literal.positive ? costs.cost(ground) : costs.negated_cost(ground);
    EXPECT_LT(cost, kInfiniteCost) << problem << " goal " << g;
    EXPECT_EQ(costs.estimate(plan, goals[g]), cost) << problem << " goal " << g;
  }
  EXPECT_EQ(costs.reached_count(), reduce::RelaxedReachability(task).reached_count()) << problem;
}

TEST(SharedBenchmarks, EveryGoalOfRoversAndLogisticsHasAFiniteCost) {
  if (!std::filesystem::is_directory(kBenchmarks))
    GTEST_SKIP() << "shared benchmarks not found at " << kBenchmarks;
  expect_every_goal_reachable("pddl/rovers/domain.pddl", "pddl/rovers/p05.pddl");
  expect_every_goal_reachable("pddl/logistics00/domain.pddl",
                              "pddl/logistics00/probLOGISTICS-6-0.pddl");
}

TEST(SharedBenchmarks, GripperMovesOnceInTheRelaxedPlan) {
  if (!std::filesystem::is_directory(kBenchmarks))
    GTEST_SKIP() << "shared benchmarks not found at " << kBenchmarks;
  bb::PlanningTask task = pddl::read_files(kBenchmarks / "pddl/gripper/domain.pddl",
                                           kBenchmarks / "pddl/gripper/prob01.pddl");
  blackboard::prepare_hierarchical_task(task);
  const RelaxedCosts costs(task);
  bb::Plan plan(task);
  std::vector<const bb::PlanLiteral*> goals;
  double additive = 0;
  for (const bb::PlanLiteral& goal : plan.preconditions(bb::kEndStep)) {
    goals.push_back(&goal);
    additive += costs.estimate(plan, goal);
  }
  // Each of the four balls: pick (1) then drop, which also needs the robot
  // in roomb (1): 3 apiece, 12 in all. The relaxed plan moves once: four
  // picks, four drops and one move.
  EXPECT_EQ(additive, 12.0);
  RelaxedPlanScratch scratch;
  EXPECT_EQ(relaxed_plan_cost(costs, plan, goals, scratch), 9.0);
}

}  // namespace
}  // namespace ipem::plugins::testing

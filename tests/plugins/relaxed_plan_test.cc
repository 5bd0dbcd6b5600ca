// Relaxed plans (plugins/heuristics/relaxed_plan.h): the cost of the relaxed
// plan of ground goals and of plan literals, a subgoal shared by several
// goals counted once, and the same achievers across scratches, tables and
// threads. Expected values are worked out by hand in the comments.

#include <gtest/gtest.h>

#include <algorithm>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "plugins/heuristics/relaxed_costs.h"
#include "plugins/heuristics/relaxed_plan.h"
#include "tests/plugins/ground_support.h"
#include "tests/plugins/heuristics_support.h"
#include "tests/plugins/plugin_test_support.h"

namespace ipem::plugins::testing {
namespace {

using heuristics::kInfiniteCost;
using heuristics::relaxed_plan_cost;
using heuristics::RelaxedCosts;
using heuristics::RelaxedPlanScratch;

// The names of the actions of the last relaxed plan, sorted.
std::vector<std::string> relaxed_plan_actions(const bb::PlanningTask& task,
                                              const RelaxedCosts& costs,
                                              const RelaxedPlanScratch& scratch) {
  std::vector<std::string> names;
  for (heuristics::AchieverId a : scratch.achievers())
    names.push_back(task.domain.symbols.name(task.domain.actions[costs.achiever_action(a)].name));
  std::sort(names.begin(), names.end());
  return names;
}

TEST(RelaxedPlan, ASharedSubgoalCountsOnce) {
  const bb::PlanningTask task = read_text(kChainDomain, kChainProblem);
  const RelaxedCosts costs(task);
  RelaxedPlanScratch scratch;
  // h_add: p3 (3) + joined (4) = 7, counting one and two twice; the relaxed
  // plan is one, two, three, side, join.
  const std::vector<bb::GroundAtom> goals{atom(task, "p3", {}), atom(task, "joined", {})};
  EXPECT_EQ(costs.cost(goals[0]) + costs.cost(goals[1]), 7.0);
  EXPECT_EQ(relaxed_plan_cost(costs, goals, scratch), 5.0);
  EXPECT_EQ(relaxed_plan_actions(task, costs, scratch),
            (std::vector<std::string>{"join", "one", "side", "three", "two"}));
  // both and joined share p1 and q1: h_add 3 + 4, the relaxed plan one,
  // side, pair-up, two, join.
  const std::vector<bb::GroundAtom> pair{atom(task, "both", {}), atom(task, "joined", {})};
  EXPECT_EQ(relaxed_plan_cost(costs, pair, scratch), 5.0);
  // One goal: the relaxed plan of a chain is its h_add.
  const std::vector<bb::GroundAtom> single{atom(task, "p3", {})};
  EXPECT_EQ(relaxed_plan_cost(costs, single, scratch), 3.0);
  // The same goal twice is one goal.
  const std::vector<bb::GroundAtom> twice{atom(task, "p2", {}), atom(task, "p2", {})};
  EXPECT_EQ(relaxed_plan_cost(costs, twice, scratch), 2.0);
}

TEST(RelaxedPlan, InitAtomsAndNoGoalsCostNothing) {
  const bb::PlanningTask task = read_text(kChainDomain, kChainProblem);
  const RelaxedCosts costs(task);
  RelaxedPlanScratch scratch;
  const std::vector<bb::GroundAtom> init{atom(task, "start", {}), atom(task, "ready", {"n1"})};
  EXPECT_EQ(relaxed_plan_cost(costs, init, scratch), 0.0);
  EXPECT_TRUE(scratch.achievers().empty());
  EXPECT_EQ(relaxed_plan_cost(costs, std::span<const bb::GroundAtom>{}, scratch), 0.0);
}

TEST(RelaxedPlan, AnUnreachableGoalIsInfinite) {
  const bb::PlanningTask task = read_text(kChainDomain, kChainProblem);
  const RelaxedCosts costs(task);
  RelaxedPlanScratch scratch;
  const std::vector<bb::GroundAtom> goals{atom(task, "p3", {}), atom(task, "never", {})};
  EXPECT_EQ(relaxed_plan_cost(costs, goals, scratch), kInfiniteCost);
  const std::vector<bb::GroundAtom> link{atom(task, "link", {"n3", "n1"})};
  EXPECT_EQ(relaxed_plan_cost(costs, link, scratch), kInfiniteCost);

  bb::Plan plan(task);
  const bb::StepId dead = *plan.add_primitive_step(action(task, "dead"));
  const bb::PlanLiteral* literals[] = {&plan.preconditions(bb::kEndStep)[0],
                                       &plan.preconditions(dead)[0]};
  EXPECT_EQ(relaxed_plan_cost(costs, plan, literals, scratch), kInfiniteCost);
}

TEST(RelaxedPlan, PlanLiteralsUseTheirCheapestGroundingAndNegativesAdd) {
  const bb::PlanningTask task = read_text(kChainDomain, kChainProblem);
  const RelaxedCosts costs(task);
  RelaxedPlanScratch scratch;
  bb::Plan plan(task);
  // END's goals p3 and joined, as ground atoms above.
  const auto goals = plan.preconditions(bb::kEndStep);
  ASSERT_EQ(goals.size(), 2u);
  const bb::PlanLiteral* end_goals[] = {&goals[0], &goals[1]};
  EXPECT_EQ(relaxed_plan_cost(costs, plan, end_goals, scratch), 5.0);

  // (not (start)) of three is bound and true in init: deleting it costs 3
  // (three itself), added to the relaxed plan of p3 (3).
  const bb::StepId three = *plan.add_primitive_step(action(task, "three"));
  const bb::PlanLiteral& not_start = plan.effects(three)[1];
  ASSERT_FALSE(not_start.positive);
  const bb::PlanLiteral* with_negative[] = {&goals[0], &not_start};
  EXPECT_EQ(relaxed_plan_cost(costs, plan, with_negative, scratch), 6.0);

  // use's link(?a, ?b) and twin(?a, ?b): the cheapest groundings are the
  // init atoms link(n1, n2) and twin(n3, n3), so nothing is needed. Each
  // literal picks its own grounding: with ?a = ?b, link(n1, n1) needs
  // connect(n1, n1) and twin(n3, n3) still holds.
  const bb::StepId use = *plan.add_primitive_step(action(task, "use"));
  const bb::PlanLiteral* use_needs[] = {&plan.preconditions(use)[0], &plan.preconditions(use)[1]};
  EXPECT_EQ(relaxed_plan_cost(costs, plan, use_needs, scratch), 0.0);
  const auto args = plan.args(use);
  ASSERT_TRUE(plan.codesignate(args[0], args[1]));
  EXPECT_EQ(costs.estimate(plan, *use_needs[0]) + costs.estimate(plan, *use_needs[1]), 1.0);
  EXPECT_EQ(relaxed_plan_cost(costs, plan, use_needs, scratch), 1.0);
  // With ?a = n1 both need connect(n1, n1): h_add 1 + 1, one action.
  ASSERT_TRUE(plan.codesignate(args[0], object(task, "n1")));
  EXPECT_EQ(costs.estimate(plan, *use_needs[0]) + costs.estimate(plan, *use_needs[1]), 2.0);
  EXPECT_EQ(relaxed_plan_cost(costs, plan, use_needs, scratch), 1.0);
  for (const bb::PlanLiteral* literal : use_needs) {
    const auto chosen = costs.cheapest_atom(plan, *literal);
    ASSERT_TRUE(chosen.has_value());
    EXPECT_EQ(costs.cost(*chosen), costs.estimate(plan, *literal));
  }
}

TEST(RelaxedPlan, SharedBlocksSubgoals) {
  // Sussman: on(a, b) needs clear(a), which takes c off a; on(b, c) is one
  // move. h_add says 2 + 1; the relaxed plan has the same three moves.
  const bb::PlanningTask task = read_example("blocks/domain.pddl", "blocks/sussman.pddl");
  const RelaxedCosts costs(task);
  RelaxedPlanScratch scratch;
  const std::vector<bb::GroundAtom> goals{atom(task, "on", {"a", "b"}),
                                          atom(task, "on", {"b", "c"})};
  EXPECT_EQ(relaxed_plan_cost(costs, goals, scratch), 3.0);
  // clear(a) alongside on(a, b) is the same move of c, counted once.
  const std::vector<bb::GroundAtom> shared{atom(task, "on", {"a", "b"}),
                                           atom(task, "clear", {"a"})};
  EXPECT_EQ(costs.cost(shared[0]) + costs.cost(shared[1]), 3.0);
  EXPECT_EQ(relaxed_plan_cost(costs, shared, scratch), 2.0);
}

TEST(RelaxedPlan, DeterministicAcrossScratchesAndBuilds) {
  const bb::PlanningTask task = read_example("blocks/domain.pddl", "blocks/figure1.pddl");
  const RelaxedCosts first(task);
  const RelaxedCosts second(task);
  bb::Plan plan(task);
  const auto goals = plan.preconditions(bb::kEndStep);
  std::vector<const bb::PlanLiteral*> literals;
  for (const bb::PlanLiteral& goal : goals) literals.push_back(&goal);

  RelaxedPlanScratch reused;
  const double cost = relaxed_plan_cost(first, plan, literals, reused);
  ASSERT_LT(cost, kInfiniteCost);
  EXPECT_GE(cost, 1.0);
  const std::vector<heuristics::AchieverId> achievers(reused.achievers().begin(),
                                                  reused.achievers().end());
  // Again on the used scratch, interleaved with another query.
  const std::vector<bb::GroundAtom> other{atom(task, "clear", {"t1"})};
  EXPECT_EQ(relaxed_plan_cost(first, other, reused), 2.0);
  EXPECT_EQ(relaxed_plan_cost(first, plan, literals, reused), cost);
  EXPECT_EQ(std::vector<heuristics::AchieverId>(reused.achievers().begin(), reused.achievers().end()),
            achievers);
  // Tables built twice pick the same achievers.
  RelaxedPlanScratch fresh;
  EXPECT_EQ(relaxed_plan_cost(second, plan, literals, fresh), cost);
  ASSERT_EQ(fresh.achievers().size(), achievers.size());
  for (std::size_t i = 0; i < achievers.size(); ++i) {
    EXPECT_EQ(second.achiever_action(fresh.achievers()[i]), first.achiever_action(achievers[i]));
    EXPECT_TRUE(std::ranges::equal(second.achiever_preconditions(fresh.achievers()[i]),
                                   first.achiever_preconditions(achievers[i])));
  }
  // Concurrent callers, each with its own scratch.
  std::vector<double> seen(4, -1);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < seen.size(); ++t)
    threads.emplace_back([&, t] {
      RelaxedPlanScratch own;
      for (int round = 0; round < 100; ++round)
        seen[t] = relaxed_plan_cost(first, plan, literals, own);
    });
  for (std::thread& thread : threads) thread.join();
  for (double value : seen) EXPECT_EQ(value, cost);
}

}  // namespace
}  // namespace ipem::plugins::testing

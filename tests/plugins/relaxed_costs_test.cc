// h_add over ground atoms and over lifted plan literals
// (plugins/heuristics/relaxed_costs.h): ground costs, the estimate of a partly
// bound literal (checked against the slow specification: every grounding
// the bindings still allow) and the best achiever kept for each atom.
// Expected values are worked out by hand in the comments.

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <thread>
#include <vector>

#include "plugins/heuristics/relaxed_costs.h"
#include "plugins/reduce/reachability.h"
#include "tests/plugins/ground_support.h"
#include "tests/plugins/heuristics_support.h"
#include "tests/plugins/plugin_test_support.h"

namespace ipem::plugins::testing {
namespace {

using heuristics::kInfiniteCost;
using heuristics::RelaxedCosts;

// The specification of RelaxedCosts::estimate for a positive literal,
// evaluated the slow way: every grounding the bindings still allow, with
// codesignated positions equal and separated ones different.
double least_grounding_cost(const bb::Plan& plan, const RelaxedCosts& costs,
                            const bb::PlanLiteral& literal) {
  const bb::Codesignation& bindings = plan.bindings();
  const std::size_t arity = literal.args.size();
  std::vector<std::vector<bb::ObjectId>> domains;
  for (bb::VarId v : literal.args) domains.push_back(bindings.domain(v));
  bb::GroundAtom ground{literal.predicate, std::vector<bb::ObjectId>(arity)};
  double best = kInfiniteCost;
  std::function<void(std::size_t)> choose = [&](std::size_t i) {
    if (i == arity) {
      best = std::min(best, costs.cost(ground));
      return;
    }
    for (bb::ObjectId o : domains[i]) {
      bool fits = true;
      for (std::size_t j = 0; j < i && fits; ++j) {
        if (bindings.necessarily_codesignate(literal.args[i], literal.args[j]))
          fits = ground.args[j] == o;
        else if (bindings.separated(literal.args[i], literal.args[j]))
          fits = ground.args[j] != o;
      }
      if (!fits) continue;
      ground.args[i] = o;
      choose(i + 1);
    }
  };
  choose(0);
  return best;
}

// Every positive literal of `step` estimates as the slow specification says.
void expect_estimates_match_groundings(const bb::Plan& plan, const RelaxedCosts& costs,
                                       bb::StepId step) {
  for (const auto literals : {plan.preconditions(step), plan.effects(step)})
    for (const bb::PlanLiteral& literal : literals) {
      if (!literal.positive) continue;
      EXPECT_EQ(costs.estimate(plan, literal), least_grounding_cost(plan, costs, literal))
          << plan.domain().symbols.name(plan.domain().predicates[literal.predicate].name);
    }
}

// ---- ground costs -------------------------------------------------------

TEST(RelaxedCosts, TheSussmanAnomaly) {
  const bb::PlanningTask task = read_example("blocks/domain.pddl", "blocks/sussman.pddl");
  const RelaxedCosts costs(task);
  EXPECT_EQ(costs.cost(atom(task, "on", {"c", "a"})), 0.0);  // init
  // move(b, t2, c): on(b, t2), clear(b), clear(c) all hold: 1 + 0.
  EXPECT_EQ(costs.cost(atom(task, "on", {"b", "c"})), 1.0);
  // clear(a) costs 1 (c goes off a); move(a, t1, b) then costs 1 + 0 + 1 + 0.
  EXPECT_EQ(costs.cost(atom(task, "clear", {"a"})), 1.0);
  EXPECT_EQ(costs.cost(atom(task, "on", {"a", "b"})), 2.0);
  // move forbids ?b = ?to, so no block ever stands on itself.
  EXPECT_EQ(costs.cost(atom(task, "on", {"a", "a"})), kInfiniteCost);
  EXPECT_EQ(costs.schema_cost(action(task, "move")), 1.0);
}

TEST(RelaxedCosts, FigureOne) {
  const bb::PlanningTask task = read_example("blocks/domain.pddl", "blocks/figure1.pddl");
  const RelaxedCosts costs(task);
  EXPECT_EQ(costs.cost(atom(task, "on", {"a", "c"})), 1.0);    // move(a, b, c)
  EXPECT_EQ(costs.cost(atom(task, "on", {"u2", "r1"})), 1.0);  // move(u2, t5, r1)
  EXPECT_EQ(costs.cost(atom(task, "clear", {"b"})), 1.0);      // a goes off b
  // b must be clear (1) before it leaves t1 or goes onto a.
  EXPECT_EQ(costs.cost(atom(task, "clear", {"t1"})), 2.0);
  EXPECT_EQ(costs.cost(atom(task, "on", {"b", "a"})), 2.0);
}

TEST(RelaxedCosts, NegatedAtomsCostTheirCheapestDeleter) {
  const bb::PlanningTask task = read_example("blocks/domain.pddl", "blocks/sussman.pddl");
  const RelaxedCosts costs(task);
  EXPECT_EQ(costs.negated_cost(atom(task, "on", {"a", "b"})), 0.0);  // false in init
  EXPECT_EQ(costs.negated_cost(atom(task, "on", {"c", "a"})), 1.0);  // move(c, a, t3)
  EXPECT_EQ(costs.negated_cost(atom(task, "clear", {"b"})), 1.0);    // move(c, a, b)
}

TEST(RelaxedCosts, AChainOfThreeActionsCostsThree) {
  const bb::PlanningTask task = read_text(kChainDomain, kChainProblem);
  const RelaxedCosts costs(task);
  EXPECT_EQ(costs.cost(atom(task, "start", {})), 0.0);
  EXPECT_EQ(costs.cost(atom(task, "p1", {})), 1.0);
  EXPECT_EQ(costs.cost(atom(task, "p2", {})), 2.0);
  EXPECT_EQ(costs.cost(atom(task, "p3", {})), 3.0);  // the negative (not p3) is relaxed away
  EXPECT_EQ(costs.schema_cost(action(task, "three")), 3.0);
}

TEST(RelaxedCosts, PreconditionCostsAddUp) {
  const bb::PlanningTask task = read_text(kChainDomain, kChainProblem);
  const RelaxedCosts costs(task);
  // Additive, not the maximum: 1 + p1 (1) + q1 (1), and 1 + p2 (2) + q1 (1).
  EXPECT_EQ(costs.cost(atom(task, "both", {})), 3.0);
  EXPECT_EQ(costs.cost(atom(task, "joined", {})), 4.0);
  EXPECT_EQ(costs.schema_cost(action(task, "join")), 4.0);
}

TEST(RelaxedCosts, WhatNothingMakesIsInfinite) {
  const bb::PlanningTask task = read_text(kChainDomain, kChainProblem);
  const RelaxedCosts costs(task);
  EXPECT_EQ(costs.cost(atom(task, "never", {})), kInfiniteCost);
  EXPECT_EQ(costs.cost(atom(task, "after-never", {})), kInfiniteCost);
  EXPECT_EQ(costs.schema_cost(action(task, "dead")), kInfiniteCost);
  EXPECT_EQ(costs.cost(atom(task, "ready", {"n3"})), kInfiniteCost);
  EXPECT_EQ(costs.cost(atom(task, "link", {"n3", "n1"})), kInfiniteCost);  // n3 is never ready
  EXPECT_EQ(costs.schema_cost(static_cast<bb::ActionId>(task.domain.actions.size())),
            kInfiniteCost);
  // Only three deletes start; nothing deletes ready(n1).
  EXPECT_EQ(costs.negated_cost(atom(task, "start", {})), 3.0);
  EXPECT_EQ(costs.negated_cost(atom(task, "ready", {"n1"})), kInfiniteCost);
  EXPECT_EQ(costs.negated_cost(atom(task, "p1", {})), 0.0);
  // init: 5; reached: p1 p2 p3 q1 both joined used, link and twin over
  // {n1, n2}^2 less the init's link(n1, n2): 7 + 4 + 3.
  EXPECT_EQ(costs.reached_count(), 19u);
  EXPECT_EQ(costs.reached_count(), reduce::RelaxedReachability(task).reached_count());
}

// ---- lifted estimates ---------------------------------------------------

TEST(RelaxedCostsEstimate, PartlyBoundLiteralsCostTheirCheapestGrounding) {
  const bb::PlanningTask task = read_example("blocks/domain.pddl", "blocks/sussman.pddl");
  const RelaxedCosts costs(task);
  bb::Plan plan(task);
  const bb::StepId move = *plan.add_primitive_step(action(task, "move"));
  const auto args = plan.args(move);  // ?b ?from ?to
  const bb::PlanLiteral on_b_to = plan.effects(move)[0];
  EXPECT_EQ(costs.estimate(plan, on_b_to), 0.0);  // on(a, t1) holds in init
  expect_estimates_match_groundings(plan, costs, move);

  ASSERT_TRUE(plan.codesignate(args[2], object(task, "c")));
  EXPECT_EQ(costs.estimate(plan, on_b_to), 1.0);  // on(b, c); on(a, c) costs 2
  expect_estimates_match_groundings(plan, costs, move);
  ASSERT_TRUE(plan.separate(args[0], object(task, "b")));
  EXPECT_EQ(costs.estimate(plan, on_b_to), 2.0);  // only a is left
  expect_estimates_match_groundings(plan, costs, move);

  // Fully bound: the ground cost. on(a, b) needs clear(a) first.
  ASSERT_TRUE(plan.codesignate(args[0], object(task, "a")));
  ASSERT_TRUE(plan.codesignate(args[1], object(task, "b")));
  EXPECT_EQ(costs.estimate(plan, plan.preconditions(move)[0]),
            costs.cost(atom(task, "on", {"a", "b"})));
  EXPECT_EQ(costs.estimate(plan, plan.preconditions(move)[0]), 2.0);
  expect_estimates_match_groundings(plan, costs, move);

  // END's goals are constants.
  EXPECT_EQ(costs.estimate(plan, plan.preconditions(bb::kEndStep)[0]), 2.0);  // on(a, b)
  EXPECT_EQ(costs.estimate(plan, plan.preconditions(bb::kEndStep)[1]), 1.0);  // on(b, c)
}

TEST(RelaxedCostsEstimate, NegativeLiterals) {
  const bb::PlanningTask task = read_example("blocks/domain.pddl", "blocks/sussman.pddl");
  const RelaxedCosts costs(task);
  bb::Plan plan(task);
  const bb::StepId move = *plan.add_primitive_step(action(task, "move"));
  const auto args = plan.args(move);
  const bb::PlanLiteral not_on_b_from = plan.effects(move)[2];
  ASSERT_FALSE(not_on_b_from.positive);
  EXPECT_EQ(costs.estimate(plan, not_on_b_from), 0.0);  // not fully bound
  ASSERT_TRUE(plan.codesignate(args[0], object(task, "c")));
  ASSERT_TRUE(plan.codesignate(args[1], object(task, "a")));
  EXPECT_EQ(costs.estimate(plan, not_on_b_from), 1.0);  // on(c, a) holds: move c away
  const bb::PlanLiteral not_clear_to = plan.effects(move)[3];
  ASSERT_TRUE(plan.codesignate(args[2], object(task, "t1")));
  EXPECT_EQ(costs.estimate(plan, not_clear_to), 0.0);  // clear(t1) is false in init
}

TEST(RelaxedCostsEstimate, CodesignatedAndSeparatedPositions) {
  const bb::PlanningTask task = read_text(kChainDomain, kChainProblem);
  const RelaxedCosts costs(task);
  bb::Plan plan(task);
  const bb::StepId use = *plan.add_primitive_step(action(task, "use"));
  const auto args = plan.args(use);
  const bb::PlanLiteral link = plan.preconditions(use)[0];
  const bb::PlanLiteral twin = plan.preconditions(use)[1];
  EXPECT_EQ(costs.estimate(plan, link), 0.0);  // link(n1, n2)
  EXPECT_EQ(costs.estimate(plan, twin), 0.0);  // twin(n3, n3)

  const std::size_t start = plan.mark();
  ASSERT_TRUE(plan.codesignate(args[0], args[1]));
  EXPECT_EQ(costs.estimate(plan, link), 1.0);  // link(n1, n1) by connect
  EXPECT_EQ(costs.estimate(plan, twin), 0.0);
  expect_estimates_match_groundings(plan, costs, use);
  ASSERT_TRUE(plan.codesignate(args[0], object(task, "n3")));
  EXPECT_EQ(costs.estimate(plan, link), kInfiniteCost);  // n3 is never ready
  EXPECT_EQ(costs.estimate(plan, twin), 0.0);
  plan.undo_to(start);

  ASSERT_TRUE(plan.separate(args[0], args[1]));
  EXPECT_EQ(costs.estimate(plan, link), 0.0);
  EXPECT_EQ(costs.estimate(plan, twin), 1.0);  // twin(n1, n2) by connect
  expect_estimates_match_groundings(plan, costs, use);
}

TEST(RelaxedCostsEstimate, ConcurrentCallsAgree) {
  const bb::PlanningTask task = read_example("blocks/domain.pddl", "blocks/figure1.pddl");
  const RelaxedCosts costs(task);
  bb::Plan plan(task);
  const bb::StepId move = *plan.add_primitive_step(action(task, "move"));
  ASSERT_TRUE(plan.codesignate(plan.args(move)[2], object(task, "r1")));
  std::vector<double> expected;
  for (const auto literals : {plan.preconditions(move), plan.effects(move)})
    for (const bb::PlanLiteral& literal : literals)
      expected.push_back(costs.estimate(plan, literal));
  std::vector<std::vector<double>> seen(4);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < seen.size(); ++t)
    threads.emplace_back([&, t] {
      for (int round = 0; round < 200; ++round) {
        seen[t].clear();
        for (const auto literals : {plan.preconditions(move), plan.effects(move)})
          for (const bb::PlanLiteral& literal : literals)
            seen[t].push_back(costs.estimate(plan, literal));
      }
    });
  for (std::thread& thread : threads) thread.join();
  for (const std::vector<double>& values : seen) EXPECT_EQ(values, expected);
}

TEST(RelaxedCostsAchievers, EachReachedAtomKeepsItsCheapestAchiever) {
  const bb::PlanningTask task = read_text(kChainDomain, kChainProblem);
  const RelaxedCosts costs(task);
  const auto p2 = costs.reached_atom(atom(task, "p2", {}));
  const auto p1 = costs.reached_atom(atom(task, "p1", {}));
  const auto start = costs.reached_atom(atom(task, "start", {}));
  ASSERT_TRUE(p2 && p1 && start);
  EXPECT_EQ(costs.best_achiever(*start), heuristics::kNoAchiever);  // init
  EXPECT_EQ(costs.achiever_action(costs.best_achiever(*p2)), action(task, "two"));
  EXPECT_EQ(std::vector<heuristics::ReachedAtom>(
                costs.achiever_preconditions(costs.best_achiever(*p2)).begin(),
                costs.achiever_preconditions(costs.best_achiever(*p2)).end()),
            std::vector<heuristics::ReachedAtom>{*p1});
  EXPECT_EQ(costs.cost(*p2), 2.0);
  EXPECT_EQ(costs.ground(*p2), atom(task, "p2", {}));
  // twin(n1, n2) comes from connect(n1, n2) and link(n2, n1) from another
  // instance, connect(n2, n1).
  const auto twin = costs.reached_atom(atom(task, "twin", {"n1", "n2"}));
  const auto link = costs.reached_atom(atom(task, "link", {"n2", "n1"}));
  ASSERT_TRUE(twin && link);
  EXPECT_EQ(costs.achiever_action(costs.best_achiever(*twin)), action(task, "connect"));
  EXPECT_NE(costs.best_achiever(*twin), costs.best_achiever(*link));
  EXPECT_FALSE(costs.reached_atom(atom(task, "never", {})).has_value());
  // Only best achievers are kept: one, two, three, side, pair-up, join, use
  // (the cheapest instance for used) and the four instances of connect over
  // {n1, n2}^2.
  EXPECT_EQ(costs.best_achiever_count(), 11u);
}

}  // namespace
}  // namespace ipem::plugins::testing

// The heuristics library of plugins/common: h_add over ground atoms and
// lifted plan literals (relaxed_costs.h), relaxed plans (relaxed_plan.h), the decomposition costs
// of HDDL tasks (task_costs.h) and the per-task cache (heuristics.h). Expected values are worked
// out by hand in the comments.

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <thread>

#include "plugins/heuristics/heuristics.h"
#include "plugins/heuristics/relaxed_costs.h"
#include "plugins/heuristics/relaxed_plan.h"
#include "plugins/heuristics/task_costs.h"
#include "plugins/reduce/reachability.h"
#include "tests/plugins/ground_support.h"
#include "tests/plugins/plugin_test_support.h"

namespace ipem::plugins::testing {
namespace {

using heuristics::kInfiniteCost;
using heuristics::RelaxedCosts;
using heuristics::TaskDecompositionCosts;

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

// A chain start -> p1 -> p2 -> p3, a side branch q1, conjunctions over them,
// an action that needs what nothing makes, and nodes to link.
constexpr std::string_view kChainDomain = R"(
(define (domain chain)
  (:requirements :strips :typing :negative-preconditions :equality)
  (:types node)
  (:predicates (start) (p1) (p2) (p3) (q1) (both) (joined) (never) (after-never)
               (ready ?n - node) (link ?a ?b - node) (twin ?a ?b - node) (used))
  (:action one :parameters ()
    :precondition (start) :effect (p1))
  (:action two :parameters ()
    :precondition (p1) :effect (p2))
  (:action three :parameters ()
    :precondition (and (p2) (not (p3))) :effect (and (p3) (not (start))))
  (:action side :parameters ()
    :precondition (start) :effect (q1))
  (:action pair-up :parameters ()
    :precondition (and (p1) (q1)) :effect (both))
  (:action join :parameters ()
    :precondition (and (p2) (q1)) :effect (joined))
  (:action dead :parameters ()
    :precondition (never) :effect (after-never))
  (:action connect :parameters (?a ?b - node)
    :precondition (and (ready ?a) (ready ?b)) :effect (and (link ?a ?b) (twin ?a ?b)))
  (:action use :parameters (?a ?b - node)
    :precondition (and (link ?a ?b) (twin ?a ?b)) :effect (used)))
)";

constexpr std::string_view kChainProblem = R"(
(define (problem chain-1) (:domain chain)
  (:objects n1 n2 n3 - node)
  (:init (start) (ready n1) (ready n2) (link n1 n2) (twin n3 n3))
  (:goal (and (p3) (joined))))
)";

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

// ---- relaxed plans -------------------------------------------------------

using heuristics::relaxed_plan_cost;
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
  EXPECT_EQ(
      std::vector<heuristics::AchieverId>(reused.achievers().begin(), reused.achievers().end()),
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

// ---- decomposition costs -----------------------------------------------

TEST(TaskDecompositionCosts, Transport) {
  const bb::PlanningTask task =
      read_example("transport/domain.hddl", "transport/two-packages.hddl");
  const RelaxedCosts relaxed(task);
  for (const TaskDecompositionCosts& costs :
       {TaskDecompositionCosts(task), TaskDecompositionCosts(task, &relaxed)}) {
    // get-to: m-already-there has no subtasks, so 0; m-drive is one drive
    // and m-drive-via one drive plus get-to (0).
    EXPECT_EQ(costs.min_primitive_steps(compound(task, "get-to")), 0.0);
    EXPECT_EQ(costs.method_min_primitive_steps(method(task, "m-already-there")), 0.0);
    EXPECT_EQ(costs.method_min_primitive_steps(method(task, "m-drive")), 1.0);
    EXPECT_EQ(costs.method_min_primitive_steps(method(task, "m-drive-via")), 1.0);
    // deliver: get-to + pick-up + get-to + drop = 0 + 1 + 0 + 1.
    EXPECT_EQ(costs.min_primitive_steps(compound(task, "deliver")), 2.0);
    EXPECT_EQ(costs.method_min_primitive_steps(method(task, "m-deliver")), 2.0);
    // The :htn: two deliveries and a get-to.
    EXPECT_EQ(costs.network_min_primitive_steps(task.problem.htn), 4.0);
    EXPECT_EQ(costs.primitive_steps(action(task, "drive")), 1.0);
    // Method preconditions are bookkeeping, not steps of the solution.
    const auto check = blackboard::method_precondition_action(task.domain, method(task, "m-drive"));
    ASSERT_TRUE(check.has_value());
    EXPECT_EQ(costs.primitive_steps(*check), 0.0);
  }
}

// climb terminates through m-climb-last and recurses through
// m-climb-step; loop only recurses; blocked needs break-seal, whose
// precondition nothing makes; wait's method has such a precondition.
constexpr std::string_view kStairsDomain = R"(
(define (domain stairs)
  (:requirements :typing :hierarchy)
  (:types spot)
  (:predicates (at ?s - spot) (next ?a ?b - spot) (sealed))
  (:task climb :parameters (?to - spot))
  (:task loop :parameters ())
  (:task blocked :parameters ())
  (:task wait :parameters (?s - spot))
  (:method m-climb-step :parameters (?from ?via ?to - spot) :task (climb ?to)
    :ordered-subtasks (and (step ?from ?via) (climb ?to)))
  (:method m-climb-last :parameters (?from ?to - spot) :task (climb ?to)
    :ordered-subtasks (and (step ?from ?to) (rest ?to)))
  (:method m-loop :parameters () :task (loop) :subtasks (loop))
  (:method m-blocked :parameters (?s - spot) :task (blocked)
    :ordered-subtasks (and (break-seal) (climb ?s)))
  (:method m-wait :parameters (?s - spot) :task (wait ?s) :precondition (sealed)
    :subtasks (rest ?s))
  (:action step :parameters (?from ?to - spot)
    :precondition (and (at ?from) (next ?from ?to)) :effect (and (at ?to) (not (at ?from))))
  (:action rest :parameters (?s - spot) :precondition (at ?s) :effect ())
  (:action break-seal :parameters () :precondition (sealed) :effect ()))
)";

constexpr std::string_view kStairsProblem = R"(
(define (problem three-steps) (:domain stairs)
  (:objects s1 s2 s3 - spot)
  (:htn :parameters () :subtasks (climb s3))
  (:init (at s1) (next s1 s2) (next s2 s3)))
)";

TEST(TaskDecompositionCosts, ARecursiveTaskGetsItsCheapestFiniteDecomposition) {
  const bb::PlanningTask task = read_text(kStairsDomain, kStairsProblem);
  const TaskDecompositionCosts costs(task);
  EXPECT_EQ(costs.method_min_primitive_steps(method(task, "m-climb-last")), 2.0);
  EXPECT_EQ(costs.min_primitive_steps(compound(task, "climb")), 2.0);
  EXPECT_EQ(costs.method_min_primitive_steps(method(task, "m-climb-step")), 3.0);
  EXPECT_EQ(costs.min_primitive_steps(compound(task, "loop")), kInfiniteCost);
  EXPECT_EQ(costs.method_min_primitive_steps(method(task, "m-loop")), kInfiniteCost);
  // Without reachability, preconditions do not count.
  EXPECT_EQ(costs.min_primitive_steps(compound(task, "blocked")), 3.0);
  EXPECT_EQ(costs.min_primitive_steps(compound(task, "wait")), 1.0);
  EXPECT_EQ(costs.network_min_primitive_steps(task.problem.htn), 2.0);
  EXPECT_EQ(costs.min_primitive_steps(static_cast<bb::CompoundTaskId>(task.domain.tasks.size())),
            kInfiniteCost);
}

TEST(TaskDecompositionCosts, UnreachableActionsAndPreconditionsMakeMethodsInfinite) {
  const bb::PlanningTask task = read_text(kStairsDomain, kStairsProblem);
  const RelaxedCosts relaxed(task);
  const TaskDecompositionCosts costs(task, &relaxed);
  EXPECT_EQ(costs.primitive_steps(action(task, "break-seal")), kInfiniteCost);
  EXPECT_EQ(costs.min_primitive_steps(compound(task, "blocked")), kInfiniteCost);
  EXPECT_EQ(costs.min_primitive_steps(compound(task, "wait")), kInfiniteCost);  // (sealed)
  EXPECT_EQ(costs.min_primitive_steps(compound(task, "climb")), 2.0);
}

TEST(TaskDecompositionCosts, SyntheticSubtasksCostNothing) {
  // A method of loop whose only subtask is a synthetic action: loop then has
  // a decomposition of no real step, unless that action is unreachable.
  bb::PlanningTask task = read_text(kStairsDomain, kStairsProblem);
  const auto check = blackboard::method_precondition_action(task.domain, method(task, "m-wait"));
  ASSERT_TRUE(check.has_value());
  bb::Method bookkeeping = task.domain.methods[method(task, "m-loop")];
  bookkeeping.name = task.domain.symbols.intern("m-loop-out");
  bookkeeping.network.subtasks = {
      bb::Subtask{0, bb::TaskCall{bb::TaskCall::Kind::kPrimitive, *check, {}}}};
  task.domain.methods.push_back(bookkeeping);
  task.domain.tasks[compound(task, "loop")].methods.push_back(
      static_cast<bb::MethodId>(task.domain.methods.size() - 1));
  EXPECT_EQ(TaskDecompositionCosts(task).min_primitive_steps(compound(task, "loop")), 0.0);
  const RelaxedCosts relaxed(task);
  EXPECT_EQ(TaskDecompositionCosts(task, &relaxed).min_primitive_steps(compound(task, "loop")),
            kInfiniteCost);
}

// ---- the per-task cache --------------------------------------------------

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

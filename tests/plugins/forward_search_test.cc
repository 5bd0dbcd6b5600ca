// The forward state-space search of plugins/common (forward_search.h): every
// plan found is replayed here on sets of ground atoms, independently of the
// search's own grounding, from the start state it was given.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "blackboard/method_preconditions.h"
#include "plugins/common/grounding.h"
#include "plugins/guides/forward_search.h"
#include "tests/plugins/ground_support.h"
#include "tests/plugins/plugin_test_support.h"

namespace ipem::plugins::testing {
namespace {

using guides::ForwardSearchLimits;
using guides::ForwardSearchResult;
using guides::GroundGoal;
using guides::GroundStep;
using Outcome = ForwardSearchResult::Outcome;
using State = std::set<bb::GroundAtom>;

GroundGoal holds(const bb::PlanningTask& task, const std::string& predicate_name,
                 const std::vector<std::string>& args) {
  return GroundGoal{atom(task, predicate_name, args), true};
}
GroundGoal fails(const bb::PlanningTask& task, const std::string& predicate_name,
                 const std::vector<std::string>& args) {
  return GroundGoal{atom(task, predicate_name, args), false};
}

// Replays `plan` from `start`: each step is a real action, its binding fits
// the parameters' types, its precondition holds (closed world) when it is
// applied, and every goal holds at the end.
void expect_valid(const bb::PlanningTask& task, const std::vector<bb::GroundAtom>& start,
                  const std::vector<GroundGoal>& goals, const std::vector<GroundStep>& plan) {
  State state(start.begin(), start.end());
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const GroundStep& step = plan[i];
    ASSERT_LT(step.action, task.domain.actions.size()) << "step " << i;
    EXPECT_FALSE(blackboard::is_synthetic_action(task.domain, step.action)) << "step " << i;
    const bb::ActionSchema& action = task.domain.actions[step.action];
    ASSERT_EQ(step.binding.size(), action.parameters.size()) << "step " << i;
    for (std::size_t p = 0; p < action.parameters.size(); ++p) {
      ASSERT_LT(step.binding[p], task.problem.objects.size());
      EXPECT_TRUE(
          task.domain.fits(task.problem.objects[step.binding[p]].types, action.parameters[p].type))
          << "step " << i << " parameter " << p;
    }
    for (const bb::Literal& literal : action.precondition.literals)
      EXPECT_EQ(state.contains(ground(literal.atom, step.binding)), literal.positive)
          << "step " << i << " precondition on "
          << task.domain.symbols.name(task.domain.predicates[literal.atom.predicate].name);
    for (const bb::Equality& e : action.precondition.equalities)
      EXPECT_EQ(value(e.lhs, step.binding) == value(e.rhs, step.binding), e.equal) << "step " << i;
    for (const bb::Literal& effect : action.effects)
      if (!effect.positive) state.erase(ground(effect.atom, step.binding));
    for (const bb::Literal& effect : action.effects)
      if (effect.positive) state.insert(ground(effect.atom, step.binding));
  }
  for (const GroundGoal& goal : goals) EXPECT_EQ(state.contains(goal.atom), goal.positive);
}

ForwardSearchResult search(const bb::PlanningTask& task, const std::vector<bb::GroundAtom>& start,
                           const std::vector<GroundGoal>& goals,
                           const ForwardSearchLimits& limits = {}) {
  return guides::forward_search(task, start, goals, limits);
}

// Searches and replays; the plan found.
std::vector<GroundStep> expect_solved(const bb::PlanningTask& task,
                                      const std::vector<bb::GroundAtom>& start,
                                      const std::vector<GroundGoal>& goals) {
  const ForwardSearchResult result = search(task, start, goals);
  EXPECT_EQ(result.outcome, Outcome::kFound);
  expect_valid(task, start, goals, result.plan);
  return result.plan;
}

bool uses(const bb::PlanningTask& task, const std::vector<GroundStep>& plan,
          const std::string& action_name) {
  for (const GroundStep& step : plan)
    if (step.action == action(task, action_name)) return true;
  return false;
}

// ---- plans found --------------------------------------------------------

TEST(ForwardSearch, SolvesTheSussmanAnomaly) {
  const bb::PlanningTask task = read_example("blocks/domain.pddl", "blocks/sussman.pddl");
  const std::vector<GroundStep> plan = expect_solved(task, task.problem.init, problem_goals(task));
  // c off a, b onto c, a onto b: no shorter plan exists.
  EXPECT_GE(plan.size(), 3U);
}

TEST(ForwardSearch, SolvesFigure1) {
  const bb::PlanningTask task = read_example("blocks/domain.pddl", "blocks/figure1.pddl");
  const std::vector<GroundStep> plan = expect_solved(task, task.problem.init, problem_goals(task));
  EXPECT_GE(plan.size(), 2U);
}

TEST(ForwardSearch, SolvesTransportWithGoalsOfItsOwn) {
  const bb::PlanningTask task =
      read_example("transport/domain.hddl", "transport/two-packages.hddl");
  expect_solved(task, task.problem.init,
                {holds(task, "at", {"crate", "harbour"}), holds(task, "at", {"barrel", "depot"}),
                 holds(task, "at", {"truck1", "depot"})});
}

// Dinner has method preconditions, hence synthetic actions, and negative
// preconditions; expect_valid checks that no synthetic action is used.
TEST(ForwardSearch, SkipsSyntheticActionsOfMethodPreconditions) {
  const bb::PlanningTask task = read_example("dinner/domain.hddl", "dinner/sandy.hddl");
  bool synthetic = false;
  for (bb::ActionId a = 0; a < task.domain.actions.size(); ++a)
    synthetic = synthetic || blackboard::is_synthetic_action(task.domain, a);
  ASSERT_TRUE(synthetic);
  const std::vector<GroundStep> plan = expect_solved(task, task.problem.init, problem_goals(task));
  EXPECT_TRUE(uses(task, plan, "dine"));
  expect_solved(task, task.problem.init,
                {holds(task, "reserved", {"chalet"}), holds(task, "dressed-up", {})});
}

TEST(ForwardSearch, AStartStateThatIsAGoalNeedsNoStep) {
  const bb::PlanningTask task = read_example("blocks/domain.pddl", "blocks/sussman.pddl");
  const ForwardSearchResult result =
      search(task, task.problem.init, {holds(task, "on", {"c", "a"})});
  EXPECT_EQ(result.outcome, Outcome::kFound);
  EXPECT_TRUE(result.plan.empty());
  EXPECT_EQ(result.expansions, 0U);
}

// ---- the start state ----------------------------------------------------

TEST(ForwardSearch, SearchesFromTheStartStateGiven) {
  const bb::PlanningTask task = read_example("blocks/domain.pddl", "blocks/sussman.pddl");
  // All three blocks on the table, no place free: only blocks can be
  // moved onto, and the init's first move (c from a to t3) is impossible.
  const std::vector<bb::GroundAtom> start = {
      atom(task, "on", {"a", "t1"}), atom(task, "on", {"b", "t2"}), atom(task, "on", {"c", "t3"}),
      atom(task, "clear", {"a"}),    atom(task, "clear", {"b"}),    atom(task, "clear", {"c"})};
  const std::vector<GroundStep> plan = expect_solved(task, start, problem_goals(task));
  EXPECT_EQ(plan.size(), 2U);  // b onto c, then a onto b
}

// The key is in no init and added by no action: from init the vault is out
// of reach even relaxed, from a state holding the key it is one door away.
TEST(ForwardSearch, GroundsFromTheStartStateNotFromInit) {
  const bb::PlanningTask task =
      read_example("unsolvable/domain.pddl", "unsolvable/locked-vault.pddl");
  const std::vector<GroundGoal> goals = problem_goals(task);
  EXPECT_EQ(search(task, task.problem.init, goals).outcome, Outcome::kExhausted);
  std::vector<bb::GroundAtom> start = task.problem.init;
  start.push_back(atom(task, "have-key", {}));
  const std::vector<GroundStep> plan = expect_solved(task, start, goals);
  EXPECT_TRUE(uses(task, plan, "unlock-and-walk"));
}

// ---- no plan ------------------------------------------------------------

TEST(ForwardSearch, AnUnreachableGoalIsExhaustedWithoutSearching) {
  for (const char* problem : {"unsolvable/unpainted.pddl", "unsolvable/locked-vault.pddl"}) {
    const bb::PlanningTask task = read_example("unsolvable/domain.pddl", problem);
    const ForwardSearchResult result = search(task, task.problem.init, problem_goals(task));
    EXPECT_EQ(result.outcome, Outcome::kExhausted) << problem;
    EXPECT_EQ(result.expansions, 0U) << problem;
    EXPECT_TRUE(result.plan.empty()) << problem;
  }
}

void expect_relaxed_reachable(const bb::PlanningTask& task, const std::vector<GroundGoal>& goals) {
  const common::RelaxedExploration exploration = common::explore_relaxed(task);
  for (const GroundGoal& goal : goals) ASSERT_TRUE(exploration.atoms.contains(goal.atom));
}

// Both problems' goals are reachable once deletes are ignored, so only a
// search through the whole (small) state space tells there is no plan.
TEST(ForwardSearch, ExhaustsTheStatesWhenOnlyTheRelaxationHasAPlan) {
  {
    const bb::PlanningTask task =
        read_example("unsolvable/domain.pddl", "unsolvable/locked-vault.pddl");
    const std::vector<GroundGoal> goals = {holds(task, "at", {"hall"}),
                                           holds(task, "at", {"kitchen"})};
    expect_relaxed_reachable(task, goals);
    const ForwardSearchResult result = search(task, task.problem.init, goals);
    EXPECT_EQ(result.outcome, Outcome::kExhausted);
    EXPECT_EQ(result.expansions, 3U);  // hall, kitchen, cellar
  }
  {
    const bb::PlanningTask task = read_example("blocks/domain.pddl", "blocks/sussman.pddl");
    const std::vector<GroundGoal> goals = {holds(task, "on", {"a", "b"}),
                                           holds(task, "on", {"b", "a"})};
    expect_relaxed_reachable(task, goals);
    const ForwardSearchResult result = search(task, task.problem.init, goals);
    EXPECT_EQ(result.outcome, Outcome::kExhausted);
    EXPECT_GT(result.expansions, 10U);
  }
}

// ---- negative goals -----------------------------------------------------

TEST(ForwardSearch, NegativeGoalsHoldWhenTheAtomIsFalse) {
  const bb::PlanningTask task =
      read_example("unsolvable/domain.pddl", "unsolvable/locked-vault.pddl");
  const std::vector<GroundStep> away =
      expect_solved(task, task.problem.init, {fails(task, "at", {"hall"})});
  EXPECT_EQ(away.size(), 1U);
  // (painted kitchen) is reachable by nothing: its negation holds throughout.
  const ForwardSearchResult unpainted =
      search(task, task.problem.init, {fails(task, "painted", {"kitchen"})});
  EXPECT_EQ(unpainted.outcome, Outcome::kFound);
  EXPECT_TRUE(unpainted.plan.empty());
  // No action deletes a door.
  EXPECT_EQ(search(task, task.problem.init, {fails(task, "door", {"hall", "kitchen"})}).outcome,
            Outcome::kExhausted);
}

TEST(ForwardSearch, MixesPositiveAndNegativeGoals) {
  const bb::PlanningTask task = read_example("blocks/domain.pddl", "blocks/sussman.pddl");
  expect_solved(task, task.problem.init,
                {holds(task, "on", {"a", "b"}), fails(task, "clear", {"t3"}),
                 fails(task, "on", {"b", "t2"})});
}

// ---- limits and determinism ---------------------------------------------

TEST(ForwardSearch, StopsAtTheExpansionLimit) {
  const bb::PlanningTask task = read_example("blocks/domain.pddl", "blocks/sussman.pddl");
  const ForwardSearchResult one =
      search(task, task.problem.init, problem_goals(task), ForwardSearchLimits::at_most(1));
  EXPECT_EQ(one.outcome, Outcome::kLimit);
  EXPECT_EQ(one.expansions, 1U);
  EXPECT_TRUE(one.plan.empty());
  const ForwardSearchResult none =
      search(task, task.problem.init, problem_goals(task), ForwardSearchLimits::at_most(0));
  EXPECT_EQ(none.outcome, Outcome::kLimit);
  EXPECT_EQ(none.expansions, 0U);
}

TEST(ForwardSearch, IsDeterministic) {
  for (const char* problem : {"blocks/sussman.pddl", "blocks/figure1.pddl"}) {
    const bb::PlanningTask task = read_example("blocks/domain.pddl", problem);
    const ForwardSearchResult first = search(task, task.problem.init, problem_goals(task));
    const ForwardSearchResult second = search(task, task.problem.init, problem_goals(task));
    // A second reading of the same files, too.
    const bb::PlanningTask again = read_example("blocks/domain.pddl", problem);
    const ForwardSearchResult third = search(again, again.problem.init, problem_goals(again));
    ASSERT_EQ(first.outcome, Outcome::kFound) << problem;
    EXPECT_EQ(first.plan, second.plan) << problem;
    EXPECT_EQ(first.plan, third.plan) << problem;
    EXPECT_EQ(first.expansions, second.expansions) << problem;
  }
}

// ---- the shared IPC benchmarks -------------------------------------------

const std::filesystem::path kBenchmarks = IPEM_SHARED_BENCHMARKS;

TEST(SharedBenchmarks, ForwardSearchSolvesMidSizedStripsProblems) {
  if (!std::filesystem::is_directory(kBenchmarks))
    GTEST_SKIP() << "shared benchmarks not found at " << kBenchmarks;
  const std::pair<const char*, const char*> problems[] = {
      {"pddl/blocks/domain.pddl", "pddl/blocks/probBLOCKS-8-0.pddl"},
      {"pddl/blocks/domain.pddl", "pddl/blocks/probBLOCKS-8-1.pddl"},
      {"pddl/blocks/domain.pddl", "pddl/blocks/probBLOCKS-8-2.pddl"},
      {"pddl/gripper/domain.pddl", "pddl/gripper/prob10.pddl"},
      {"pddl/logistics00/domain.pddl", "pddl/logistics00/probLOGISTICS-6-0.pddl"},
      {"pddl/logistics00/domain.pddl", "pddl/logistics00/probLOGISTICS-6-1.pddl"},
      {"pddl/rovers/domain.pddl", "pddl/rovers/p01.pddl"},
      {"pddl/rovers/domain.pddl", "pddl/rovers/p02.pddl"},
      {"pddl/rovers/domain.pddl", "pddl/rovers/p03.pddl"},
      {"pddl/rovers/domain.pddl", "pddl/rovers/p04.pddl"},
      {"pddl/rovers/domain.pddl", "pddl/rovers/p05.pddl"},
  };
  for (const auto& [domain, problem] : problems) {
    bb::PlanningTask task = pddl::read_files(kBenchmarks / domain, kBenchmarks / problem);
    blackboard::prepare_hierarchical_task(task);
    const std::vector<GroundGoal> goals = problem_goals(task);
    const auto begin = std::chrono::steady_clock::now();
    const ForwardSearchResult result = search(task, task.problem.init, goals);
    const std::chrono::duration<double, std::milli> took = std::chrono::steady_clock::now() - begin;
    EXPECT_EQ(result.outcome, Outcome::kFound) << problem;
    expect_valid(task, task.problem.init, goals, result.plan);
    std::cout << problem << ": " << result.plan.size() << " steps, " << result.expansions
              << " expansions, " << took.count() << " ms\n";
  }
}

}  // namespace
}  // namespace ipem::plugins::testing

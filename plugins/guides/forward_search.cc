#include "plugins/guides/forward_search.h"

#include <algorithm>
#include <deque>
#include <functional>
#include <limits>
#include <unordered_set>
#include <utility>

#include "plugins/guides/ground_search.h"
#include "plugins/guides/ground_task.h"

namespace ipem::plugins::guides {

namespace bb = ipem::blackboard;

namespace {

using ground::GroundTask;
using ground::kGoalAction;

// The plan's steps, the lifted goal's action (the last, if any) left out.
std::vector<GroundStep> to_steps(const GroundTask& task, std::span<const std::uint32_t> actions) {
  std::vector<GroundStep> plan;
  for (const std::uint32_t a : actions) {
    if (task.schema[a] == kGoalAction) continue;
    const std::span<const std::uint32_t> binding = task.bindings[a];
    plan.push_back(GroundStep{task.schema[a], {binding.begin(), binding.end()}});
  }
  return plan;
}

// Both forward_search entries: ground goals, or a lifted one when not null.
ForwardSearchResult search(const bb::PlanningTask& task, std::span<const bb::GroundAtom> state,
                           std::span<const GroundGoal> goals, const LiftedGoal* lifted,
                           const ForwardSearchLimits& limits) {
  ForwardSearchResult result;
  GroundTask ground_task;
  std::vector<std::uint32_t> start;
  if (!ground::ground_task(task, state, goals, lifted, ground_task, start)) {
    result.outcome = ForwardSearchResult::Outcome::kExhausted;
    return result;
  }
  ground::FfHeuristic heuristic(ground_task);
  ground::Pass found =
      ground::plan_with_improvements(ground_task, heuristic, ground::make_state(ground_task, start),
                                     ground::task_goals(ground_task), limits);
  result.expansions = found.expansions;
  result.outcome = found.outcome;
  if (found.outcome != ForwardSearchResult::Outcome::kFound) return result;
  const std::vector<std::uint32_t>& best = found.actions;
  result.plan = to_steps(ground_task, best);
  if (lifted != nullptr) {
    // The goal action ends every plan: applying it reaches a goal state.
    const auto goal_action = std::find_if(best.rbegin(), best.rend(), [&](std::uint32_t a) {
      return ground_task.schema[a] == kGoalAction;
    });
    if (goal_action != best.rend()) {
      const std::span<const std::uint32_t> binding = ground_task.bindings[*goal_action];
      result.goal_binding.assign(binding.begin(), binding.end());
    }
  }
  return result;
}

}  // namespace

ForwardSearchResult forward_search(const bb::PlanningTask& task,
                                   std::span<const bb::GroundAtom> state,
                                   std::span<const GroundGoal> goals,
                                   const ForwardSearchLimits& limits) {
  return search(task, state, goals, nullptr, limits);
}

ForwardSearchResult forward_search(const bb::PlanningTask& task,
                                   std::span<const bb::GroundAtom> state, const LiftedGoal& goal,
                                   const ForwardSearchLimits& limits) {
  return search(task, state, {}, &goal, limits);
}

}  // namespace ipem::plugins::guides

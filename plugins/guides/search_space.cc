#include "plugins/guides/search_space.h"

#include <algorithm>
#include <utility>

namespace ipem::plugins::guides {

namespace bb = ipem::blackboard;

std::size_t SearchSpace::BindingHash::operator()(
    const std::vector<std::uint32_t>& key) const noexcept {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const std::uint32_t v : key) {
    h ^= v;
    h *= 0x100000001b3ULL;
  }
  return static_cast<std::size_t>(h ^ (h >> 32));
}

std::unique_ptr<SearchSpace> SearchSpace::build(const bb::PlanningTask& task,
                                                std::span<const bb::GroundAtom> states,
                                                std::span<const GroundGoal> goals,
                                                const LiftedGoal* goal) {
  ground::GroundTask ground;
  std::vector<std::uint32_t> start;
  if (!ground::ground_task(task, states, goals, goal, ground, start)) return nullptr;
  std::vector<bb::GroundAtom> built_from(states.begin(), states.end());
  std::sort(built_from.begin(), built_from.end());
  built_from.erase(std::unique(built_from.begin(), built_from.end()), built_from.end());
  return std::unique_ptr<SearchSpace>(new SearchSpace(
      task, std::move(ground), std::move(built_from), {goals.begin(), goals.end()}, goal));
}

SearchSpace::SearchSpace(const bb::PlanningTask& task, ground::GroundTask ground,
                         std::vector<bb::GroundAtom> built_from, std::vector<GroundGoal> goals,
                         const LiftedGoal* lifted)
    : task_(&task),
      ground_(std::move(ground)),
      built_from_(std::move(built_from)),
      ground_goals_(std::move(goals)),
      heuristic_(ground_) {
  if (lifted != nullptr) lifted_ = *lifted;
  goals_ = ground::task_goals(ground_);
  std::vector<std::uint32_t> key;
  for (std::uint32_t a = 0; a < ground_.action_count(); ++a) {
    if (ground_.schema[a] == ground::kGoalAction) continue;
    key.assign(1, ground_.schema[a]);
    const std::span<const std::uint32_t> binding = ground_.bindings[a];
    key.insert(key.end(), binding.begin(), binding.end());
    actions_.emplace(key, a);
  }
}

std::unique_ptr<SearchSpace> SearchSpace::extended_by(std::span<const bb::GroundAtom> state) const {
  std::vector<bb::GroundAtom> states = built_from_;
  states.insert(states.end(), state.begin(), state.end());
  return build(*task_, states, ground_goals_, lifted_ ? &*lifted_ : nullptr);
}

bool SearchSpace::covers(std::span<const bb::GroundAtom> state) const {
  return std::all_of(state.begin(), state.end(),
                     [&](const bb::GroundAtom& atom) { return ground_.atoms->contains(atom); });
}

std::optional<std::uint32_t> SearchSpace::atom(const bb::GroundAtom& atom) const {
  return ground_.atoms->find(atom);
}

std::optional<std::uint32_t> SearchSpace::action(bb::ActionId schema,
                                                 std::span<const bb::ObjectId> binding) const {
  std::vector<std::uint32_t> key{schema};
  key.insert(key.end(), binding.begin(), binding.end());
  const auto it = actions_.find(key);
  if (it == actions_.end()) return std::nullopt;
  return it->second;
}

GroundStep SearchSpace::step(std::uint32_t action) const {
  const std::span<const std::uint32_t> binding = ground_.bindings[action];
  return GroundStep{ground_.schema[action], {binding.begin(), binding.end()}};
}

ground::State SearchSpace::state(std::span<const bb::GroundAtom> atoms) const {
  ground::State out(ground::state_words(ground_), 0);
  for (const bb::GroundAtom& atom : atoms)
    if (const std::optional<common::AtomId> id = ground_.atoms->find(atom))
      ground::set_atom(out.data(), *id);
  return out;
}

ForwardSearchResult SearchSpace::plan(const ground::State& start,
                                      const ForwardSearchLimits& limits) {
  ForwardSearchResult result;
  ground::Pass found = ground::plan_with_improvements(ground_, heuristic_, start, goals_, limits);
  result.expansions = found.expansions;
  result.outcome = found.outcome;
  if (found.outcome != ForwardSearchResult::Outcome::kFound) return result;
  for (const std::uint32_t a : found.actions) {
    if (ground_.schema[a] == ground::kGoalAction) {
      const std::span<const std::uint32_t> binding = ground_.bindings[a];
      result.goal_binding.assign(binding.begin(), binding.end());
      continue;
    }
    result.plan.push_back(step(a));
  }
  return result;
}

SearchSpace::Bridge SearchSpace::bridge(const ground::State& start, const ground::Goals& goals,
                                        const ForwardSearchLimits& limits) {
  ground::Pass found = ground::plan_with_improvements(ground_, heuristic_, start, goals, limits);
  if (found.outcome != ForwardSearchResult::Outcome::kFound)
    return {std::nullopt, found.outcome == ForwardSearchResult::Outcome::kExhausted};
  return {std::move(found.actions), false};
}

SearchSpace::Estimate SearchSpace::estimate(const ground::State& state,
                                            const ground::Goals& goals) {
  return estimates(state, std::span<const ground::Goals>(&goals, 1)).front();
}

std::vector<SearchSpace::Estimate> SearchSpace::estimates(const ground::State& state,
                                                          std::span<const ground::Goals> goals) {
  std::vector<Estimate> out(goals.size());
  std::vector<std::uint32_t> all;
  for (std::size_t g = 0; g < goals.size(); ++g) {
    if (ground::is_goal(goals[g], state.data())) {
      out[g].h = 0;
      out[g].bridge.emplace();
    } else {
      all.insert(all.end(), goals[g].facts.begin(), goals[g].facts.end());
    }
  }
  if (all.empty()) return out;
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  heuristic_.set_goals(all);
  heuristic_.evaluate(state.data(), applicable_, preferred_);
  for (std::size_t g = 0; g < goals.size(); ++g) {
    if (out[g].h == 0) continue;
    out[g].h = heuristic_.relaxed_plan_towards(goals[g].facts);
    if (out[g].h != ground::FfHeuristic::kInfinite)
      out[g].bridge = apply_relaxed_plan(state, goals[g]);
  }
  return out;
}

std::optional<std::vector<std::uint32_t>> SearchSpace::apply_relaxed_plan(
    const ground::State& state, const ground::Goals& goals) {
  const std::span<const std::uint32_t> relaxed = heuristic_.relaxed_plan_actions();
  std::vector<std::uint32_t> pending(relaxed.begin(), relaxed.end());
  std::vector<std::uint32_t> actions;
  ground::State reached = state;
  for (bool progress = true; progress && !pending.empty();) {
    progress = false;
    for (auto it = pending.begin(); it != pending.end();) {
      if (!ground::applicable(ground_, *it, reached.data())) {
        ++it;
        continue;
      }
      ground::apply(ground_, *it, reached.data());
      actions.push_back(*it);
      it = pending.erase(it);
      progress = true;
    }
  }
  if (!ground::is_goal(goals, reached.data())) return std::nullopt;
  return ground::eliminate_actions(ground_, state, goals, std::move(actions));
}

}  // namespace ipem::plugins::guides

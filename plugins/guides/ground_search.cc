#include "plugins/guides/ground_search.h"

#include <algorithm>
#include <optional>
#include <utility>

#include "plugins/guides/landmark_count.h"
#include "plugins/guides/landmarks.h"
#include "plugins/guides/search_queues.h"

namespace ipem::plugins::guides::ground {

namespace {

void sort_unique(std::vector<std::uint32_t>& ids) {
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
}

// The ground actions on the way to `goal_state`, first to last.
std::vector<std::uint32_t> extract_actions(const StateRegistry& registry,
                                           std::uint32_t goal_state) {
  std::vector<std::uint32_t> actions;
  for (std::uint32_t s = goal_state; registry.parent(s) != kNone; s = registry.parent(s))
    actions.push_back(registry.action(s));
  std::reverse(actions.begin(), actions.end());
  return actions;
}

// Whether `actions` applied in turn from `start` are each applicable and
// reach the goals; `skip[i]` leaves action i out, and an action that is
// not applicable is left out too (and marked in `skip`) when `cascade`.
bool replay(const GroundTask& task, const State& start, const Goals& goals,
            std::span<const std::uint32_t> actions, std::vector<bool>& skip, bool cascade) {
  State state = start;
  for (std::size_t i = 0; i < actions.size(); ++i) {
    if (skip[i]) continue;
    if (!applicable(task, actions[i], state.data())) {
      if (!cascade) return false;
      skip[i] = true;
      continue;
    }
    apply(task, actions[i], state.data());
  }
  return is_goal(goals, state.data());
}

}  // namespace

State make_state(const GroundTask& task, std::span<const std::uint32_t> atoms) {
  State state(state_words(task), 0);
  for (const std::uint32_t atom : atoms) set_atom(state.data(), atom);
  return state;
}

Goals make_goals(const GroundTask& task, std::vector<std::uint32_t> positive,
                 std::vector<std::uint32_t> negative) {
  Goals goals;
  sort_unique(positive);
  sort_unique(negative);
  goals.positive = std::move(positive);
  goals.negative = std::move(negative);
  goals.facts = goals.positive;
  // An atom no negative condition mentions has no "false" fact: the
  // heuristic cannot aim at it, the goal test still checks it.
  for (const std::uint32_t atom : goals.negative)
    if (task.negation[atom] != kNone) goals.facts.push_back(task.negation[atom]);
  sort_unique(goals.facts);
  return goals;
}

Goals task_goals(const GroundTask& task) {
  return make_goals(task, task.positive_goals, task.negative_goals);
}

bool is_goal(const Goals& goals, const std::uint64_t* state) {
  for (const std::uint32_t atom : goals.positive)
    if (!holds(state, atom)) return false;
  for (const std::uint32_t atom : goals.negative)
    if (holds(state, atom)) return false;
  return true;
}

bool applicable(const GroundTask& task, std::uint32_t action, const std::uint64_t* state) {
  for (const std::uint32_t atom : task.positive[action])
    if (!holds(state, atom)) return false;
  for (const std::uint32_t atom : task.negative[action])
    if (holds(state, atom)) return false;
  return true;
}

void apply(const GroundTask& task, std::uint32_t action, std::uint64_t* state) {
  for (const std::uint32_t atom : task.deletes[action]) clear_atom(state, atom);
  for (const std::uint32_t atom : task.adds[action]) set_atom(state, atom);
}

// ---- search ----

Pass search_pass(const GroundTask& task, FfHeuristic& heuristic, const State& start,
                 const Goals& goals, std::uint64_t weight, std::size_t max_expansions,
                 std::uint32_t bound, const ForwardSearchLimits& limits,
                 const LandmarkGraph* landmarks) {
  Pass result;
  heuristic.set_goals(goals.facts);
  const std::size_t words = state_words(task);
  StateRegistry registry(words);
  {
    std::uint64_t* s = registry.scratch();
    std::copy(start.begin(), start.end(), s);
    registry.insert_scratch(kNone, kNone, 0);
  }
  std::optional<LandmarkCount> landmark_count;
  if (landmarks != nullptr) {
    landmark_count.emplace(task, *landmarks);
    landmark_count->progress(0, kNone, registry.state(0));
  }
  // h_FF's queues, all successors and the preferred ones, then LM-count's;
  // in a greedy pass one expansion in kTypeTurn comes from the type-based
  // queue.
  const int heuristics = landmark_count ? 2 : 1;
  BucketQueue queues[4];
  int priority[4] = {0, 0, 0, 0};
  TypeQueue type_queue;
  constexpr int kBoost = 1000;
  constexpr std::size_t kTypeTurn = 4;
  std::size_t turn = 0;
  std::uint64_t best[2] = {FfHeuristic::kInfinite, FfHeuristic::kInfinite};
  std::vector<std::uint32_t> applicable_actions, preferred;

  // Evaluates state `id` and queues its successors unless it is a dead end.
  auto expand = [&](std::uint32_t id) {
    const std::uint64_t h = heuristic.evaluate(registry.state(id), applicable_actions, preferred);
    if (h == FfHeuristic::kInfinite) return;
    ++result.expansions;
    std::uint64_t values[2] = {h, 0};
    if (landmark_count) {
      values[1] = landmark_count->value(id);
      const auto helpful = static_cast<std::ptrdiff_t>(preferred.size());
      landmark_count->preferred(id, applicable_actions, preferred);
      std::inplace_merge(preferred.begin(), preferred.begin() + helpful, preferred.end());
      preferred.erase(std::unique(preferred.begin(), preferred.end()), preferred.end());
    }
    bool progress = false;
    for (int i = 0; i < heuristics; ++i)
      if (values[i] < best[i]) {
        best[i] = values[i];
        progress = true;
      }
    if (progress)
      for (int i = 0; i < heuristics; ++i) priority[2 * i + 1] -= kBoost;
    const std::uint32_t g = registry.depth(id);
    if (weight != 0 && g + 1 >= bound) return;
    for (int i = 0; i < heuristics; ++i) {
      const auto key =
          static_cast<std::size_t>(weight == 0 ? values[i] : g + 1 + weight * values[i]);
      for (const std::uint32_t a : preferred) queues[2 * i + 1].push(key, {id, a});
      for (const std::uint32_t a : applicable_actions) queues[2 * i].push(key, {id, a});
    }
    if (weight != 0) return;
    const std::uint64_t type = (values[0] << 32) ^ values[1];
    for (const std::uint32_t a : applicable_actions) type_queue.push(type, {id, a});
  };
  auto finish = [&](ForwardSearchResult::Outcome outcome, std::uint32_t goal_state) {
    result.outcome = outcome;
    if (outcome == ForwardSearchResult::Outcome::kFound)
      result.actions = extract_actions(registry, goal_state);
    return result;
  };

  if (is_goal(goals, registry.state(0))) return finish(ForwardSearchResult::Outcome::kFound, 0);
  if (max_expansions == 0) return finish(ForwardSearchResult::Outcome::kLimit, 0);
  expand(0);
  while (true) {
    // The type-based queue on its turn, else the non-empty queue with the
    // fewest turns (the first on ties).
    int q = -1;
    for (int i = 0; i < 2 * heuristics; ++i)
      if (!queues[i].empty() && (q < 0 || priority[i] < priority[q])) q = i;
    const bool typed = !type_queue.empty() && (q < 0 || ++turn % kTypeTurn == 0);
    if (q < 0 && !typed) break;
    if (!typed) ++priority[q];
    const BucketQueue::Entry entry = typed ? type_queue.pop() : queues[q].pop();

    std::uint64_t* s = registry.scratch();
    const std::uint64_t* parent = registry.state(entry.parent);
    std::copy(parent, parent + words, s);
    apply(task, entry.action, s);
    const std::uint32_t depth = registry.depth(entry.parent) + 1;
    const auto [id, is_new] = registry.insert_scratch(entry.parent, entry.action, depth);
    if (!is_new) {
      if (weight == 0 || depth >= registry.depth(id)) continue;
      registry.reparent(id, entry.parent, entry.action, depth);
    }
    if (landmark_count) landmark_count->progress(id, entry.parent, registry.state(id));
    if (is_goal(goals, registry.state(id))) return finish(ForwardSearchResult::Outcome::kFound, id);
    if (result.expansions >= max_expansions || limits.past_deadline(result.expansions))
      return finish(ForwardSearchResult::Outcome::kLimit, 0);
    expand(id);
  }
  return finish(ForwardSearchResult::Outcome::kExhausted, 0);
}

std::vector<std::uint32_t> eliminate_actions(const GroundTask& task, const State& start,
                                             const Goals& goals,
                                             std::vector<std::uint32_t> actions) {
  for (std::size_t i = 0; i < actions.size();) {
    std::vector<bool> skip(actions.size(), false);
    skip[i] = true;
    if (!replay(task, start, goals, actions, skip, true)) {
      ++i;
      continue;
    }
    std::vector<std::uint32_t> kept;
    for (std::size_t k = 0; k < actions.size(); ++k)
      if (!skip[k]) kept.push_back(actions[k]);
    actions = std::move(kept);
  }
  return actions;
}

std::vector<std::vector<std::uint32_t>> goal_agenda(const LandmarkGraph& graph) {
  // A goal's level: the longest chain of reasonable orderings between
  // goals that ends in it (the orderings are acyclic).
  std::vector<std::uint32_t> level(graph.size(), 0);
  for (bool changed = true; changed;) {
    changed = false;
    for (const auto& [first, then] : graph.reasonable)
      if (graph.goal[first] != 0 && graph.goal[then] != 0 && level[then] < level[first] + 1) {
        level[then] = level[first] + 1;
        changed = true;
      }
  }
  std::vector<std::vector<std::uint32_t>> agenda;
  for (std::uint32_t l = 0; l < graph.size(); ++l) {
    if (graph.goal[l] == 0) continue;
    if (agenda.size() <= level[l]) agenda.resize(level[l] + 1);
    agenda[level[l]].push_back(graph.facts[l]);
  }
  return agenda;
}

namespace {

// The first plan by the goal agenda: from the start, a search to the
// agenda's first entry, from where it ends a search to the first two, and
// so on; the last search is to all goals. Each search counts the landmarks
// of its own goals from its own start. kLimit or kExhausted when one of
// them fails (the agenda does not say there is no plan).
Pass plan_by_agenda(const GroundTask& task, FfHeuristic& heuristic, const State& start,
                    const Goals& goals, const std::vector<std::vector<std::uint32_t>>& agenda,
                    std::size_t max_expansions, const ForwardSearchLimits& limits) {
  Pass result;
  State state = start;
  std::vector<std::uint32_t> positive, negative;
  for (std::size_t k = 0; k < agenda.size(); ++k) {
    Goals entry = goals;
    if (k + 1 < agenda.size()) {
      for (const std::uint32_t fact : agenda[k])
        (fact < task.atom_count ? positive : negative)
            .push_back(fact < task.atom_count ? fact : task.negated[fact - task.atom_count]);
      entry = make_goals(task, positive, negative);
    }
    const LandmarkGraph landmarks = find_landmarks(task, state.data(), entry);
    Pass pass = search_pass(task, heuristic, state, entry, 0,
                            max_expansions - std::min(max_expansions, result.expansions), 0, limits,
                            &landmarks);
    result.expansions += pass.expansions;
    result.outcome = pass.outcome;
    if (pass.outcome != ForwardSearchResult::Outcome::kFound) return result;
    for (const std::uint32_t a : pass.actions) {
      apply(task, a, state.data());
      result.actions.push_back(a);
    }
  }
  return result;
}

}  // namespace

Pass plan_with_improvements(const GroundTask& task, FfHeuristic& heuristic, const State& start,
                            const Goals& goals, const ForwardSearchLimits& limits) {
  const LandmarkGraph landmarks = find_landmarks(task, start.data(), goals);
  const std::vector<std::vector<std::uint32_t>> agenda = goal_agenda(landmarks);
  Pass first;
  if (agenda.size() > 1) {
    // Half the budget for the agenda; a search of the whole task after it
    // when it fails.
    first =
        plan_by_agenda(task, heuristic, start, goals, agenda, limits.max_expansions / 2, limits);
    if (first.outcome != ForwardSearchResult::Outcome::kFound) {
      const std::size_t spent = first.expansions;
      first = search_pass(task, heuristic, start, goals, 0, limits.max_expansions - spent, 0,
                          limits, &landmarks);
      first.expansions += spent;
    }
  } else {
    first =
        search_pass(task, heuristic, start, goals, 0, limits.max_expansions, 0, limits, &landmarks);
  }
  if (first.outcome != ForwardSearchResult::Outcome::kFound) return first;
  Pass result;
  result.outcome = first.outcome;
  result.expansions = first.expansions;
  result.actions = eliminate_actions(task, start, goals, std::move(first.actions));
  std::size_t improvement_left = limits.improvement_expansions;
  if (limits.improvement_ratio)
    improvement_left =
        std::min(improvement_left, static_cast<std::size_t>(*limits.improvement_ratio *
                                                            static_cast<double>(first.expansions)));
  if (limits.improvement_work)
    improvement_left = std::min<std::size_t>(
        improvement_left, *limits.improvement_work / std::max<std::size_t>(1, task.action_count()));
  for (const std::uint64_t weight : {5, 3, 2, 1}) {
    if (improvement_left == 0 || result.actions.empty()) break;
    Pass pass = search_pass(task, heuristic, start, goals, weight, improvement_left,
                            static_cast<std::uint32_t>(result.actions.size()), limits);
    improvement_left -= std::min(improvement_left, pass.expansions);
    result.expansions += pass.expansions;
    if (pass.outcome != ForwardSearchResult::Outcome::kFound)
      break;  // out of budget, or no plan shorter than the best exists
    std::vector<std::uint32_t> shorter =
        eliminate_actions(task, start, goals, std::move(pass.actions));
    if (shorter.size() < result.actions.size()) result.actions = std::move(shorter);
  }
  return result;
}

}  // namespace ipem::plugins::guides::ground

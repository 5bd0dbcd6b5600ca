#include "plugins/guides/ff_heuristic.h"

#include <algorithm>
#include <functional>

#include "plugins/guides/ground_search.h"

namespace ipem::plugins::guides::ground {

FfHeuristic::FfHeuristic(const GroundTask& task)
    : task_(task),
      cost_(task.fact_count),
      supporter_(task.fact_count),
      fact_stamp_(task.fact_count, 0),
      action_stamp_(task.action_count(), 0),
      fact_mark_(task.fact_count, 0),
      action_mark_(task.action_count(), 0),
      unmet_(task.action_count()),
      pre_sum_(task.action_count()),
      goal_mark_(task.fact_count, 0) {
  set_goals(task.goal_facts);
}

void FfHeuristic::set_goals(std::span<const std::uint32_t> goal_facts) {
  goal_facts_.assign(goal_facts.begin(), goal_facts.end());
  ++goal_stamp_;
  for (const std::uint32_t f : goal_facts_) goal_mark_[f] = goal_stamp_;
}

void FfHeuristic::touch_action(std::uint32_t a) {
  if (action_stamp_[a] == stamp_) return;
  action_stamp_[a] = stamp_;
  unmet_[a] = static_cast<std::uint32_t>(task_.pre_facts[a].size());
  pre_sum_[a] = 0;
}

void FfHeuristic::reach(std::uint32_t fact, std::uint64_t cost, std::uint32_t action) {
  if (cost >= this->cost(fact)) return;
  fact_stamp_[fact] = stamp_;
  cost_[fact] = cost;
  supporter_[fact] = action;
  heap_.emplace_back(cost, fact);
  std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
}

void FfHeuristic::fire(std::uint32_t a, std::vector<std::uint32_t>& applicable) {
  if (pre_sum_[a] == 0) applicable.push_back(a);
  for (const std::uint32_t f : task_.add_facts[a]) reach(f, pre_sum_[a] + 1, a);
}

std::uint64_t FfHeuristic::evaluate(const std::uint64_t* state,
                                    std::vector<std::uint32_t>& applicable,
                                    std::vector<std::uint32_t>& preferred) {
  applicable.clear();
  preferred.clear();
  relaxed_actions_.clear();
  if (++stamp_ == 0) {  // the stamps wrapped: start them afresh
    std::fill(fact_stamp_.begin(), fact_stamp_.end(), 0);
    std::fill(action_stamp_.begin(), action_stamp_.end(), 0);
    stamp_ = 1;
  }
  heap_.clear();
  for (std::uint32_t atom = 0; atom < task_.atom_count; ++atom)
    if (holds(state, atom)) reach(atom, 0, kNone);
  for (std::size_t i = 0; i < task_.negated.size(); ++i)
    if (!holds(state, task_.negated[i]))
      reach(static_cast<std::uint32_t>(task_.atom_count + i), 0, kNone);
  for (const std::uint32_t a : task_.no_pre) {
    touch_action(a);
    fire(a, applicable);
  }
  std::size_t goals_left = goal_facts_.size();
  // Goals that hold already are reached at cost 0 and popped like others.
  while (goals_left > 0 && !heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
    const auto [c, f] = heap_.back();
    heap_.pop_back();
    if (c > cost_[f]) continue;
    if (goal_mark_[f] == goal_stamp_ && --goals_left == 0) break;
    for (const std::uint32_t a : task_.consumers[f]) {
      touch_action(a);
      pre_sum_[a] = std::min(pre_sum_[a] + c, kCap);
      if (--unmet_[a] == 0) fire(a, applicable);
    }
  }
  if (goals_left > 0) return kInfinite;
  // The exploration stopped at the last goal: actions applicable in the
  // state whose last precondition came later in the heap were not fired.
  // Finish cost-0 facts so that every applicable action is listed.
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
    const auto [c, f] = heap_.back();
    heap_.pop_back();
    if (c > 0) break;
    if (c > cost_[f]) continue;
    for (const std::uint32_t a : task_.consumers[f]) {
      touch_action(a);
      pre_sum_[a] = std::min(pre_sum_[a] + c, kCap);
      if (--unmet_[a] == 0 && pre_sum_[a] == 0) applicable.push_back(a);
    }
  }
  std::sort(applicable.begin(), applicable.end());
  applicable.erase(std::unique(applicable.begin(), applicable.end()), applicable.end());
  return relaxed_plan(goal_facts_, &preferred);
}

std::uint64_t FfHeuristic::relaxed_plan_towards(std::span<const std::uint32_t> goal_facts) {
  for (const std::uint32_t f : goal_facts)
    if (cost(f) == kInfinite) {
      relaxed_actions_.clear();
      return kInfinite;
    }
  return relaxed_plan(goal_facts, nullptr);
}

std::uint64_t FfHeuristic::relaxed_plan(std::span<const std::uint32_t> goal_facts,
                                        std::vector<std::uint32_t>* preferred) {
  ++plan_stamp_;
  std::uint64_t length = 0;
  stack_.clear();
  relaxed_actions_.clear();
  for (const std::uint32_t f : goal_facts)
    if (cost(f) > 0) stack_.push_back(f);
  while (!stack_.empty()) {
    const std::uint32_t f = stack_.back();
    stack_.pop_back();
    if (fact_mark_[f] == plan_stamp_) continue;
    fact_mark_[f] = plan_stamp_;
    const std::uint32_t a = supporter_[f];
    if (action_mark_[a] == plan_stamp_) continue;
    action_mark_[a] = plan_stamp_;
    ++length;
    relaxed_actions_.push_back(a);
    if (preferred && pre_sum_[a] == 0) preferred->push_back(a);
    for (const std::uint32_t p : task_.pre_facts[a])
      if (cost(p) > 0 && fact_mark_[p] != plan_stamp_) stack_.push_back(p);
  }
  if (preferred) std::sort(preferred->begin(), preferred->end());
  relaxed_actions_sorted_ = false;
  return length;
}

std::span<const std::uint32_t> FfHeuristic::relaxed_plan_actions() {
  if (!relaxed_actions_sorted_) {
    // A supporter of an action's precondition costs less than the action
    // (unit costs: its precondition's cost is the supporter's plus one).
    std::stable_sort(relaxed_actions_.begin(), relaxed_actions_.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return pre_sum_[a] < pre_sum_[b]; });
    relaxed_actions_sorted_ = true;
  }
  return relaxed_actions_;
}

}  // namespace ipem::plugins::guides::ground

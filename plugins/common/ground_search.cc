#include "plugins/common/ground_search.h"

#include <algorithm>
#include <deque>
#include <functional>
#include <unordered_set>
#include <utility>

namespace ipem::plugins::common::ground {

namespace {

void sort_unique(std::vector<std::uint32_t>& ids) {
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
}

// States as bitsets of `words` words, stored back to back; each distinct
// state once, with the state and action it was first reached by.
class StateRegistry {
 public:
  explicit StateRegistry(std::size_t words) : words_(words), ids_(1024, Hash{this}, Equal{this}) {}
  // The hash set refers back to the registry.
  StateRegistry(const StateRegistry&) = delete;
  StateRegistry& operator=(const StateRegistry&) = delete;

  std::size_t words() const { return words_; }
  const std::uint64_t* state(std::uint32_t id) const { return &pool_[id * words_]; }
  std::uint64_t* scratch() {
    pool_.resize((parent_.size() + 1) * words_);
    return &pool_[parent_.size() * words_];
  }
  // Registers the state in scratch(), reached by `action` from `parent`
  // after `depth` steps; for a state already known, its id and false.
  std::pair<std::uint32_t, bool> insert_scratch(std::uint32_t parent, std::uint32_t action,
                                                std::uint32_t depth) {
    const auto id = static_cast<std::uint32_t>(parent_.size());
    parent_.push_back(parent);
    action_.push_back(action);
    depth_.push_back(depth);
    const auto [it, inserted] = ids_.insert(id);
    if (inserted) return {id, true};
    parent_.pop_back();
    action_.pop_back();
    depth_.pop_back();
    pool_.resize(parent_.size() * words_);
    return {*it, false};
  }
  // A shorter way to a known state.
  void reparent(std::uint32_t id, std::uint32_t parent, std::uint32_t action, std::uint32_t depth) {
    parent_[id] = parent;
    action_[id] = action;
    depth_[id] = depth;
  }
  std::uint32_t parent(std::uint32_t id) const { return parent_[id]; }
  std::uint32_t action(std::uint32_t id) const { return action_[id]; }
  std::uint32_t depth(std::uint32_t id) const { return depth_[id]; }

 private:
  struct Hash {
    const StateRegistry* registry;
    std::size_t operator()(std::uint32_t id) const {
      std::uint64_t h = 0x9e3779b97f4a7c15ULL;
      const std::uint64_t* s = registry->state(id);
      for (std::size_t w = 0; w < registry->words_; ++w) {
        h ^= s[w] + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
        h *= 0xff51afd7ed558ccdULL;
      }
      return static_cast<std::size_t>(h ^ (h >> 33));
    }
  };
  struct Equal {
    const StateRegistry* registry;
    bool operator()(std::uint32_t a, std::uint32_t b) const {
      return std::equal(registry->state(a), registry->state(a) + registry->words_,
                        registry->state(b));
    }
  };

  std::size_t words_;
  std::vector<std::uint64_t> pool_;
  std::vector<std::uint32_t> parent_, action_, depth_;
  std::unordered_set<std::uint32_t, Hash, Equal> ids_;
};

// A FIFO per heuristic value: ties go by insertion order.
class BucketQueue {
 public:
  struct Entry {
    std::uint32_t parent;
    std::uint32_t action;
  };
  bool empty() const { return size_ == 0; }
  void push(std::size_t key, Entry entry) {
    if (key >= buckets_.size()) buckets_.resize(key + 1);
    buckets_[key].push_back(entry);
    min_ = std::min(min_, key);
    ++size_;
  }
  Entry pop() {
    while (buckets_[min_].empty()) ++min_;
    const Entry entry = buckets_[min_].front();
    buckets_[min_].pop_front();
    --size_;
    return entry;
  }

 private:
  std::vector<std::deque<Entry>> buckets_;
  std::size_t min_ = 0;
  std::size_t size_ = 0;
};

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

// ---- h_FF ----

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
  return relaxed_plan(preferred);
}

std::uint64_t FfHeuristic::relaxed_plan(std::vector<std::uint32_t>& preferred) {
  ++plan_stamp_;
  std::uint64_t length = 0;
  stack_.clear();
  for (const std::uint32_t f : goal_facts_)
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
    if (pre_sum_[a] == 0) preferred.push_back(a);
    for (const std::uint32_t p : task_.pre_facts[a])
      if (cost(p) > 0 && fact_mark_[p] != plan_stamp_) stack_.push_back(p);
  }
  std::sort(preferred.begin(), preferred.end());
  return length;
}

// ---- search ----

Pass search_pass(const GroundTask& task, FfHeuristic& heuristic, const State& start,
                 const Goals& goals, std::uint64_t weight, std::size_t max_expansions,
                 std::uint32_t bound, const ForwardSearchLimits& limits) {
  Pass result;
  heuristic.set_goals(goals.facts);
  const std::size_t words = state_words(task);
  StateRegistry registry(words);
  {
    std::uint64_t* s = registry.scratch();
    std::copy(start.begin(), start.end(), s);
    registry.insert_scratch(kNone, kNone, 0);
  }
  BucketQueue queues[2];
  int priority[2] = {0, 0};
  constexpr int kBoost = 1000;
  std::uint64_t best = FfHeuristic::kInfinite;
  std::vector<std::uint32_t> applicable_actions, preferred;

  // Evaluates state `id` and queues its successors unless it is a dead end.
  auto expand = [&](std::uint32_t id) {
    const std::uint64_t h = heuristic.evaluate(registry.state(id), applicable_actions, preferred);
    if (h == FfHeuristic::kInfinite) return;
    ++result.expansions;
    if (h < best) {
      best = h;
      priority[1] -= kBoost;
    }
    const std::uint32_t g = registry.depth(id);
    if (weight != 0 && g + 1 >= bound) return;
    const auto key = static_cast<std::size_t>(weight == 0 ? h : g + 1 + weight * h);
    for (const std::uint32_t a : preferred) queues[1].push(key, {id, a});
    for (const std::uint32_t a : applicable_actions) queues[0].push(key, {id, a});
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
  while (!queues[0].empty() || !queues[1].empty()) {
    int q = queues[0].empty() ? 1 : 0;
    if (!queues[1].empty() && priority[1] < priority[0]) q = 1;
    ++priority[q];
    const BucketQueue::Entry entry = queues[q].pop();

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

Pass plan_with_improvements(const GroundTask& task, FfHeuristic& heuristic, const State& start,
                            const Goals& goals, const ForwardSearchLimits& limits) {
  Pass first = search_pass(task, heuristic, start, goals, 0, limits.max_expansions, 0, limits);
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

}  // namespace ipem::plugins::common::ground

#include "plugins/common/forward_search.h"

#include <algorithm>
#include <deque>
#include <functional>
#include <limits>
#include <unordered_set>
#include <utility>

#include "plugins/common/ground_task.h"

namespace ipem::plugins::common {

namespace bb = ipem::blackboard;

namespace {

using ground::FlatLists;
using ground::GroundTask;
using ground::kGoalAction;
using ground::kNone;

// States as bitsets of `words` words, stored back to back; each distinct
// state once, with the state and action it was first reached by.
class StateRegistry {
 public:
  explicit StateRegistry(std::size_t atom_count)
      : words_(std::max<std::size_t>(1, (atom_count + 63) / 64)),
        ids_(1024, Hash{this}, Equal{this}) {}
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

bool holds(const std::uint64_t* state, std::uint32_t atom) {
  return (state[atom >> 6] >> (atom & 63)) & 1U;
}

bool is_goal(const GroundTask& task, const std::uint64_t* state) {
  for (std::uint32_t atom : task.positive_goals)
    if (!holds(state, atom)) return false;
  for (std::uint32_t atom : task.negative_goals)
    if (holds(state, atom)) return false;
  return true;
}

// h_FF: h_add over the facts, a Dijkstra exploration with a counter per
// action, stopped once every goal fact is reached; then the relaxed plan of
// the best supporters. The actions applicable in the state come out of the
// same exploration: those whose preconditions all cost 0.
class FfHeuristic {
 public:
  static constexpr std::uint64_t kInfinite = std::numeric_limits<std::uint64_t>::max();

  explicit FfHeuristic(const GroundTask& task)
      : task_(task),
        cost_(task.fact_count),
        supporter_(task.fact_count),
        fact_mark_(task.fact_count, 0),
        action_mark_(task.action_count(), 0),
        unmet_(task.action_count()),
        pre_sum_(task.action_count()),
        goal_fact_(task.fact_count, false) {
    for (std::uint32_t a = 0; a < task.action_count(); ++a)
      initial_unmet_.push_back(static_cast<std::uint32_t>(task.pre_facts[a].size()));
    for (std::uint32_t f : task.goal_facts) goal_fact_[f] = true;
  }

  // The relaxed plan length (kInfinite for a dead end); fills the
  // applicable actions (ascending) and the preferred ones among them.
  std::uint64_t evaluate(const std::uint64_t* state, std::vector<std::uint32_t>& applicable,
                         std::vector<std::uint32_t>& preferred) {
    applicable.clear();
    preferred.clear();
    std::fill(cost_.begin(), cost_.end(), kInfinite);
    unmet_ = initial_unmet_;
    std::fill(pre_sum_.begin(), pre_sum_.end(), 0);
    heap_.clear();
    for (std::uint32_t atom = 0; atom < task_.atom_count; ++atom)
      if (holds(state, atom)) reach(atom, 0, kNone);
    for (std::size_t i = 0; i < task_.negated.size(); ++i)
      if (!holds(state, task_.negated[i]))
        reach(static_cast<std::uint32_t>(task_.atom_count + i), 0, kNone);
    for (std::uint32_t a : task_.no_pre) fire(a, applicable);
    std::size_t goals_left = task_.goal_facts.size();
    while (goals_left > 0 && !heap_.empty()) {
      std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
      const auto [c, f] = heap_.back();
      heap_.pop_back();
      if (c > cost_[f]) continue;
      if (goal_fact_[f] && --goals_left == 0) break;
      for (std::uint32_t a : task_.consumers[f]) {
        pre_sum_[a] = std::min(pre_sum_[a] + c, kCap);
        if (--unmet_[a] == 0) fire(a, applicable);
      }
    }
    if (goals_left > 0) return kInfinite;
    std::sort(applicable.begin(), applicable.end());
    return relaxed_plan(preferred);
  }

 private:
  static constexpr std::uint64_t kCap = std::uint64_t{1} << 48;

  void reach(std::uint32_t fact, std::uint64_t cost, std::uint32_t action) {
    if (cost >= cost_[fact]) return;
    cost_[fact] = cost;
    supporter_[fact] = action;
    heap_.emplace_back(cost, fact);
    std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
  }
  void fire(std::uint32_t a, std::vector<std::uint32_t>& applicable) {
    if (pre_sum_[a] == 0) applicable.push_back(a);
    for (std::uint32_t f : task_.add_facts[a]) reach(f, pre_sum_[a] + 1, a);
  }

  std::uint64_t relaxed_plan(std::vector<std::uint32_t>& preferred) {
    ++stamp_;
    std::uint64_t length = 0;
    stack_.clear();
    for (std::uint32_t f : task_.goal_facts)
      if (cost_[f] > 0) stack_.push_back(f);
    while (!stack_.empty()) {
      const std::uint32_t f = stack_.back();
      stack_.pop_back();
      if (fact_mark_[f] == stamp_) continue;
      fact_mark_[f] = stamp_;
      const std::uint32_t a = supporter_[f];
      if (action_mark_[a] == stamp_) continue;
      action_mark_[a] = stamp_;
      ++length;
      if (pre_sum_[a] == 0) preferred.push_back(a);
      for (std::uint32_t p : task_.pre_facts[a])
        if (cost_[p] > 0 && fact_mark_[p] != stamp_) stack_.push_back(p);
    }
    std::sort(preferred.begin(), preferred.end());
    return length;
  }

  using Entry = std::pair<std::uint64_t, std::uint32_t>;
  const GroundTask& task_;
  std::vector<std::uint64_t> cost_;
  std::vector<std::uint32_t> supporter_;
  std::vector<std::uint32_t> fact_mark_, action_mark_;
  std::uint32_t stamp_ = 0;
  std::vector<std::uint32_t> initial_unmet_, unmet_;
  std::vector<std::uint64_t> pre_sum_;
  std::vector<bool> goal_fact_;
  std::vector<Entry> heap_;  // a min-heap of (cost, fact), stale entries skipped
  std::vector<std::uint32_t> stack_;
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

struct Pass {
  ForwardSearchResult::Outcome outcome = ForwardSearchResult::Outcome::kLimit;
  std::vector<std::uint32_t> actions;  // when found
  std::size_t expansions = 0;
};

// One lazy best-first search from `start`. Successors are queued under
// their parent's value and evaluated when dequeued. weight 0: greedy, the
// value is h; otherwise the value is g + weight * h, states reached again
// on a shorter path are reopened, and paths of `bound` steps or more are
// cut. Two queues, all successors and the preferred ones, alternate by
// priority; the preferred one gets 1000 turns whenever the best h improves
// (LAMA's boosting).
Pass search_pass(const GroundTask& ground_task, std::span<const std::uint32_t> start,
                 std::uint64_t weight, std::size_t max_expansions, std::uint32_t bound,
                 const ForwardSearchLimits& limits) {
  Pass result;
  StateRegistry registry(ground_task.atom_count);
  {
    std::uint64_t* s = registry.scratch();
    std::fill(s, s + registry.words(), 0);
    for (std::uint32_t atom : start) s[atom >> 6] |= std::uint64_t{1} << (atom & 63);
    registry.insert_scratch(kNone, kNone, 0);
  }
  FfHeuristic heuristic(ground_task);
  BucketQueue queues[2];
  int priority[2] = {0, 0};
  constexpr int kBoost = 1000;
  std::uint64_t best = FfHeuristic::kInfinite;
  std::vector<std::uint32_t> applicable, preferred;
  const std::size_t words = registry.words();

  // Evaluates state `id` and queues its successors unless it is a dead end.
  auto expand = [&](std::uint32_t id) {
    const std::uint64_t h = heuristic.evaluate(registry.state(id), applicable, preferred);
    if (h == FfHeuristic::kInfinite) return;
    ++result.expansions;
    if (h < best) {
      best = h;
      priority[1] -= kBoost;
    }
    const std::uint32_t g = registry.depth(id);
    if (weight != 0 && g + 1 >= bound) return;
    const auto key = static_cast<std::size_t>(weight == 0 ? h : g + 1 + weight * h);
    for (std::uint32_t a : preferred) queues[1].push(key, {id, a});
    for (std::uint32_t a : applicable) queues[0].push(key, {id, a});
  };
  auto finish = [&](ForwardSearchResult::Outcome outcome, std::uint32_t goal_state) {
    result.outcome = outcome;
    if (outcome == ForwardSearchResult::Outcome::kFound)
      result.actions = extract_actions(registry, goal_state);
    return result;
  };

  if (is_goal(ground_task, registry.state(0)))
    return finish(ForwardSearchResult::Outcome::kFound, 0);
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
    for (std::uint32_t atom : ground_task.deletes[entry.action])
      s[atom >> 6] &= ~(std::uint64_t{1} << (atom & 63));
    for (std::uint32_t atom : ground_task.adds[entry.action])
      s[atom >> 6] |= std::uint64_t{1} << (atom & 63);
    const std::uint32_t depth = registry.depth(entry.parent) + 1;
    const auto [id, is_new] = registry.insert_scratch(entry.parent, entry.action, depth);
    if (!is_new) {
      if (weight == 0 || depth >= registry.depth(id)) continue;
      registry.reparent(id, entry.parent, entry.action, depth);
    }
    if (is_goal(ground_task, registry.state(id)))
      return finish(ForwardSearchResult::Outcome::kFound, id);
    if (result.expansions >= max_expansions || limits.past_deadline(result.expansions))
      return finish(ForwardSearchResult::Outcome::kLimit, 0);
    expand(id);
  }
  return finish(ForwardSearchResult::Outcome::kExhausted, 0);
}

// Whether `actions` applied in turn from `start` are each applicable and
// reach the goals; `skip[i]` leaves action i out, and an action that is
// not applicable is left out too (and marked in `skip`) when `cascade`.
bool replay(const GroundTask& task, std::span<const std::uint32_t> start,
            std::span<const std::uint32_t> actions, std::vector<bool>& skip, bool cascade) {
  std::vector<std::uint64_t> state(std::max<std::size_t>(1, (task.atom_count + 63) / 64), 0);
  for (std::uint32_t atom : start) state[atom >> 6] |= std::uint64_t{1} << (atom & 63);
  for (std::size_t i = 0; i < actions.size(); ++i) {
    if (skip[i]) continue;
    const std::uint32_t a = actions[i];
    bool applicable = true;
    for (std::uint32_t atom : task.positive[a])
      applicable = applicable && holds(state.data(), atom);
    for (std::uint32_t atom : task.negative[a])
      applicable = applicable && !holds(state.data(), atom);
    if (!applicable) {
      if (!cascade) return false;
      skip[i] = true;
      continue;
    }
    for (std::uint32_t atom : task.deletes[a])
      state[atom >> 6] &= ~(std::uint64_t{1} << (atom & 63));
    for (std::uint32_t atom : task.adds[a]) state[atom >> 6] |= std::uint64_t{1} << (atom & 63);
  }
  return is_goal(task, state.data());
}

// Greedy action elimination (Fink & Yang 1992; Nakhost & Mueller 2010):
// leave out one action and every later one that is then no longer
// applicable; keep the shorter plan when it still reaches the goals.
std::vector<std::uint32_t> eliminate_actions(const GroundTask& task,
                                             std::span<const std::uint32_t> start,
                                             std::vector<std::uint32_t> actions) {
  for (std::size_t i = 0; i < actions.size();) {
    std::vector<bool> skip(actions.size(), false);
    skip[i] = true;
    if (!replay(task, start, actions, skip, true)) {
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
  // A first plan greedily, then shorter ones by weighted passes with
  // falling weights (LAMA's restarts), each cut at the best length so far
  // and all within the improvement budget; then action elimination.
  Pass first = search_pass(ground_task, start, 0, limits.max_expansions, 0, limits);
  result.expansions = first.expansions;
  result.outcome = first.outcome;
  if (first.outcome != ForwardSearchResult::Outcome::kFound) return result;
  std::vector<std::uint32_t> best = eliminate_actions(ground_task, start, std::move(first.actions));
  std::size_t improvement_left = limits.improvement_expansions;
  for (const std::uint64_t weight : {5, 3, 2, 1}) {
    if (improvement_left == 0 || best.empty()) break;
    Pass pass = search_pass(ground_task, start, weight, improvement_left,
                            static_cast<std::uint32_t>(best.size()), limits);
    improvement_left -= std::min(improvement_left, pass.expansions);
    result.expansions += pass.expansions;
    if (pass.outcome == ForwardSearchResult::Outcome::kFound) {
      std::vector<std::uint32_t> shorter =
          eliminate_actions(ground_task, start, std::move(pass.actions));
      if (shorter.size() < best.size()) best = std::move(shorter);
    } else {
      break;  // out of budget, or no plan shorter than the best exists
    }
  }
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

}  // namespace ipem::plugins::common

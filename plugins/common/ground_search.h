#pragma once
// The search engine behind forward_search.h and search_space.h: states as
// bitsets over a ground task's atoms, the FF heuristic towards any set of
// goal atoms, and lazy best-first search with helpful actions. Internal to
// plugins/common.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "plugins/common/forward_search.h"
#include "plugins/common/ground_task.h"

namespace ipem::plugins::common::ground {

// A state: one bit per atom of the ground task.
using State = std::vector<std::uint64_t>;

inline std::size_t state_words(const GroundTask& task) {
  return std::max<std::size_t>(1, (task.atom_count + 63) / 64);
}
inline bool holds(const std::uint64_t* state, std::uint32_t atom) {
  return (state[atom >> 6] >> (atom & 63)) & 1U;
}
inline void set_atom(std::uint64_t* state, std::uint32_t atom) {
  state[atom >> 6] |= std::uint64_t{1} << (atom & 63);
}
inline void clear_atom(std::uint64_t* state, std::uint32_t atom) {
  state[atom >> 6] &= ~(std::uint64_t{1} << (atom & 63));
}
State make_state(const GroundTask& task, std::span<const std::uint32_t> atoms);

// What a search must reach: atoms that must hold and atoms that must not,
// and the heuristic's facts for them (a negative goal is the atom's
// "false" fact).
struct Goals {
  std::vector<std::uint32_t> positive, negative;
  std::vector<std::uint32_t> facts;
};
// Sorted, duplicates removed, facts filled in.
Goals make_goals(const GroundTask& task, std::vector<std::uint32_t> positive,
                 std::vector<std::uint32_t> negative);
// The task's own goals (GroundTask::positive_goals and negative_goals).
Goals task_goals(const GroundTask& task);
bool is_goal(const Goals& goals, const std::uint64_t* state);

bool applicable(const GroundTask& task, std::uint32_t action, const std::uint64_t* state);
// PDDL's semantics: deletes first (ground_task leaves out of the deletes
// what an action also adds).
void apply(const GroundTask& task, std::uint32_t action, std::uint64_t* state);

// h_FF: h_add over the facts, a Dijkstra exploration with a counter per
// action, stopped once every goal fact is reached; then the relaxed plan of
// the best supporters. The actions applicable in the state come out of the
// same exploration: those whose preconditions all cost 0. Per-action and
// per-fact working memory is reset lazily (stamps), so one evaluation costs
// what it explores, not the size of the task.
class FfHeuristic {
 public:
  static constexpr std::uint64_t kInfinite = std::numeric_limits<std::uint64_t>::max();

  explicit FfHeuristic(const GroundTask& task);

  // The goal facts the next evaluations aim at.
  void set_goals(std::span<const std::uint32_t> goal_facts);

  // The relaxed plan length (kInfinite for a dead end); fills the
  // applicable actions (ascending) and the preferred ones among them.
  std::uint64_t evaluate(const std::uint64_t* state, std::vector<std::uint32_t>& applicable,
                         std::vector<std::uint32_t>& preferred);

 private:
  static constexpr std::uint64_t kCap = std::uint64_t{1} << 48;

  std::uint64_t cost(std::uint32_t fact) const {
    return fact_stamp_[fact] == stamp_ ? cost_[fact] : kInfinite;
  }
  void touch_action(std::uint32_t a);
  void reach(std::uint32_t fact, std::uint64_t cost, std::uint32_t action);
  void fire(std::uint32_t a, std::vector<std::uint32_t>& applicable);
  std::uint64_t relaxed_plan(std::vector<std::uint32_t>& preferred);

  using Entry = std::pair<std::uint64_t, std::uint32_t>;
  const GroundTask& task_;
  std::vector<std::uint64_t> cost_;
  std::vector<std::uint32_t> supporter_;
  std::vector<std::uint32_t> fact_stamp_, action_stamp_;  // exploration stamps
  std::vector<std::uint32_t> fact_mark_, action_mark_;    // relaxed-plan stamps
  std::uint32_t stamp_ = 0;
  std::uint32_t plan_stamp_ = 0;
  std::vector<std::uint32_t> unmet_;
  std::vector<std::uint64_t> pre_sum_;
  std::vector<std::uint32_t> goal_facts_;
  std::vector<std::uint32_t> goal_mark_;  // == goal_stamp_: a goal fact
  std::uint32_t goal_stamp_ = 0;
  std::vector<Entry> heap_;  // a min-heap of (cost, fact), stale entries skipped
  std::vector<std::uint32_t> stack_;
};

struct Pass {
  ForwardSearchResult::Outcome outcome = ForwardSearchResult::Outcome::kLimit;
  std::vector<std::uint32_t> actions;  // when found
  std::size_t expansions = 0;
};

// One lazy best-first search from `start` to `goals`. Successors are queued
// under their parent's value and evaluated when dequeued. weight 0: greedy,
// the value is h; otherwise the value is g + weight * h, states reached
// again on a shorter path are reopened, and paths of `bound` steps or more
// are cut. Two queues, all successors and the preferred ones, alternate by
// priority; the preferred one gets 1000 turns whenever the best h improves
// (LAMA's boosting). `heuristic` must be over `task`; its goals are set here.
Pass search_pass(const GroundTask& task, FfHeuristic& heuristic, const State& start,
                 const Goals& goals, std::uint64_t weight, std::size_t max_expansions,
                 std::uint32_t bound, const ForwardSearchLimits& limits);

// Greedy action elimination (Fink & Yang 1992; Nakhost & Mueller 2010):
// leave out one action and every later one that is then no longer
// applicable; keep the shorter plan when it still reaches the goals.
std::vector<std::uint32_t> eliminate_actions(const GroundTask& task, const State& start,
                                             const Goals& goals,
                                             std::vector<std::uint32_t> actions);

// A first plan greedily, then shorter ones by weighted passes with falling
// weights (LAMA's restarts) within the improvement budget, each shortened by
// action elimination. `improvement_cap`, when set, bounds the improvement
// budget to that many times the first pass's expansions, so that a large
// task whose first plan came cheap is not held up by passes that cost
// more than the plan did.
Pass plan_with_improvements(const GroundTask& task, FfHeuristic& heuristic, const State& start,
                            const Goals& goals, const ForwardSearchLimits& limits);

}  // namespace ipem::plugins::common::ground

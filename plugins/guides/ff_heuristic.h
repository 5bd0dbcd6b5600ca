#pragma once
// The FF heuristic of the ground search (ground_search.h). Internal to
// plugins/common.

#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "plugins/guides/ground_task.h"

namespace ipem::plugins::guides::ground {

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

  // The relaxed plan length from the last evaluation's state towards
  // `goal_facts` (kInfinite when one is out of reach), which that
  // evaluation's goals must include: the exploration stopped at the last of
  // its goals, by which every fact these need had its final cost and
  // supporter. Several goal sets from one state, for one exploration
  // towards their union. Sets relaxed_plan_actions().
  std::uint64_t relaxed_plan_towards(std::span<const std::uint32_t> goal_facts);

  // The actions of the last relaxed plan (evaluate, relaxed_plan_towards), in an order in which
  // each one's relaxed preconditions come from the state or from actions
  // before it (ascending h_add of their preconditions). Empty after a dead
  // end or when the goals held.
  // Sorted on first request, so that the searches, which never ask, pay
  // nothing for it.
  std::span<const std::uint32_t> relaxed_plan_actions();

 private:
  static constexpr std::uint64_t kCap = std::uint64_t{1} << 48;

  std::uint64_t cost(std::uint32_t fact) const {
    return fact_stamp_[fact] == stamp_ ? cost_[fact] : kInfinite;
  }
  void touch_action(std::uint32_t a);
  void reach(std::uint32_t fact, std::uint64_t cost, std::uint32_t action);
  void fire(std::uint32_t a, std::vector<std::uint32_t>& applicable);
  std::uint64_t relaxed_plan(std::span<const std::uint32_t> goal_facts,
                             std::vector<std::uint32_t>* preferred);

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
  std::vector<std::uint32_t> relaxed_actions_;
  bool relaxed_actions_sorted_ = false;
};

}  // namespace ipem::plugins::guides::ground

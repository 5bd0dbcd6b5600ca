#pragma once
// A task's ground search space, built once and kept for every search the
// task needs while it is planned, executed and repaired: the ground actions
// (ground_task.h), the atom and action lookups that map the blackboard's
// atoms and steps onto them, and the heuristic's working memory. Replanning
// after the world moved then costs the search, not the grounding again
// (forward_search.h grounds anew on every call; this is what a strategy
// keeps instead).
//
// Built from the states it is asked about: every action instance reachable
// from them under the delete relaxation. A state whose atoms are all known
// reaches nothing new (relaxed reachability is monotone and the known atoms
// are closed under it), so covers() is an exact test; for a state that is
// not covered the owner builds again from both (extended_by).
//
// Single-threaded: the searches reuse the object's scratch memory.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

#include "blackboard/plan_types.h"
#include "blackboard/schema.h"
#include "plugins/guides/forward_search.h"
#include "plugins/guides/ground_search.h"
#include "plugins/guides/ground_task.h"

namespace ipem::plugins::guides {

class SearchSpace {
 public:
  // Grounds `task` from `states` (one state's atoms, or several states'
  // together) with its goals: ground `goals`, or the lifted `goal` when not
  // null. Nullptr when a positive goal is unreachable from them.
  static std::unique_ptr<SearchSpace> build(const blackboard::PlanningTask& task,
                                            std::span<const blackboard::GroundAtom> states,
                                            std::span<const GroundGoal> goals,
                                            const LiftedGoal* goal = nullptr);
  // The same task and goals grounded from what this one was built from and
  // `state` too.
  std::unique_ptr<SearchSpace> extended_by(std::span<const blackboard::GroundAtom> state) const;

  SearchSpace(const SearchSpace&) = delete;
  SearchSpace& operator=(const SearchSpace&) = delete;

  const blackboard::PlanningTask& task() const { return *task_; }
  const ground::GroundTask& ground() const { return ground_; }
  // Whether every atom of `state` is known, so that searches from it see
  // every action that could apply.
  bool covers(std::span<const blackboard::GroundAtom> state) const;
  std::optional<std::uint32_t> atom(const blackboard::GroundAtom& atom) const;
  // The ground action for an action schema and one object per parameter;
  // nullopt for an instance that was not grounded (unreachable, or its
  // equalities fail).
  std::optional<std::uint32_t> action(blackboard::ActionId schema,
                                      std::span<const blackboard::ObjectId> binding) const;
  GroundStep step(std::uint32_t action) const;
  // The state whose true atoms are `atoms` (unknown ones left out: they
  // can matter to no action).
  ground::State state(std::span<const blackboard::GroundAtom> atoms) const;
  // The task's goals (the problem's, or the lifted goal's atom).
  const ground::Goals& goals() const { return goals_; }

  // A plan from `start` to the task's goals, as forward_search finds it.
  ForwardSearchResult plan(const ground::State& start, const ForwardSearchLimits& limits);
  // A short sequence from `start` to `goals` (greedy search on h_FF with
  // helpful actions, then improvement passes within
  // limits.improvement_expansions), or none within `limits`; `exhausted`
  // when the search saw every state it could reach (a larger budget would
  // find none either).
  struct Bridge {
    std::optional<std::vector<std::uint32_t>> actions;
    bool exhausted = false;
  };
  Bridge bridge(const ground::State& start, const ground::Goals& goals,
                const ForwardSearchLimits& limits);
  // h_FF of `state` towards `goals` (FfHeuristic::kInfinite when
  // unreachable) and, when finite, its relaxed plan applied as it is
  // (YAHSP's lookahead, Vidal 2004): the actions in their relaxed order,
  // each as soon as it applies, over passes until none does; `bridge` is
  // that sequence, shortened by action elimination, when the goals then
  // hold. No search: where the world made a short detour necessary, the
  // relaxed plan usually is that detour, found for the price of the
  // estimate.
  struct Estimate {
    std::uint64_t h = ground::FfHeuristic::kInfinite;
    std::optional<std::vector<std::uint32_t>> bridge;
  };
  Estimate estimate(const ground::State& state, const ground::Goals& goals);
  // The same for several goal sets from one state, for one exploration
  // towards their union (FfHeuristic::relaxed_plan_towards).
  std::vector<Estimate> estimates(const ground::State& state, std::span<const ground::Goals> goals);

 private:
  // The last relaxed plan applied from `state` (estimates).
  std::optional<std::vector<std::uint32_t>> apply_relaxed_plan(const ground::State& state,
                                                               const ground::Goals& goals);
  SearchSpace(const blackboard::PlanningTask& task, ground::GroundTask ground,
              std::vector<blackboard::GroundAtom> built_from, std::vector<GroundGoal> goals,
              const LiftedGoal* lifted);

  struct BindingHash {
    std::size_t operator()(const std::vector<std::uint32_t>& key) const noexcept;
  };

  const blackboard::PlanningTask* task_;
  ground::GroundTask ground_;
  std::vector<blackboard::GroundAtom> built_from_;
  std::vector<GroundGoal> ground_goals_;
  std::optional<LiftedGoal> lifted_;
  ground::Goals goals_;
  // (schema, objects...) -> ground action
  std::unordered_map<std::vector<std::uint32_t>, std::uint32_t, BindingHash> actions_;
  ground::FfHeuristic heuristic_;
  std::vector<std::uint32_t> applicable_, preferred_;
};

}  // namespace ipem::plugins::guides

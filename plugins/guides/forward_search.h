#pragma once
// A state-space planner the plan-space strategies use as a guide: greedy
// best-first search over ground states in the manner of LAMA (Richter &
// Westphal 2010): the FF heuristic (Hoffmann & Nebel 2001) and the
// landmark count in alternation, each with its preferred operators (h_FF's
// helpful actions, the actions reaching LM-count's next landmarks) in lazy
// queues that are boosted on progress, and a type-based queue besides;
// returning one sequential plan. Landmarks, their orderings and the mutex
// invariants those need are found per search (landmarks.h, invariants.h).
// When the landmarks order goals (one reasonably before another), the
// first plan follows that goal agenda: searches to ever more of the goals,
// level by level (ground_search.h). The best-first strategy then follows
// the plan's causal structure through the plan space (best_first.h), so
// the partial plan it builds on the blackboard is a deordering of this
// sequence wherever the two agree.
//
// Grounding: every instance of a non-synthetic action whose positive
// preconditions are reachable under the delete relaxation from the given
// state (grounding.h), with its positive and negative preconditions, adds
// and deletes as atom ids; equalities are checked while grounding.
// Negative preconditions and goals follow the closed world: an atom not in
// the state is false.
//
// Plan quality: the first plan comes from greedy search; weighted passes
// (g + w * h_FF for w = 5, 3, 2, 1, lazy, reopening
// states reached on a shorter path, cut at the best length so far) then
// look for shorter ones within their own budget, as LAMA's restarts do,
// and every plan found is shortened by greedy action elimination (leave
// out an action and what then no longer applies, keep it if the goals
// still hold).
//
// Determinism: the same task, state and goals give the same plan and
// expansions (the type-based queue draws from a generator with a fixed
// seed); only the deadline depends on the clock.
//
// Cost: one call grounds once and searches until a plan is found, the
// state space is exhausted (kExhausted) or the expansion limit is reached
// (kLimit). Single-threaded; it reads only the task and its arguments.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "blackboard/plan_types.h"
#include "blackboard/schema.h"

namespace ipem::plugins::guides {

// One step of a sequential ground plan: an action and one object per
// parameter.
struct GroundStep {
  blackboard::ActionId action = 0;
  std::vector<blackboard::ObjectId> binding;
  friend bool operator==(const GroundStep&, const GroundStep&) = default;
};

// A ground goal literal: the atom holds (positive) or does not.
struct GroundGoal {
  blackboard::GroundAtom atom;
  bool positive = true;
};

// A goal with variables (Problem::goal_parameters): it holds in a state
// when some instance of the variables (objects fitting their types) meets
// the condition's equalities and makes every literal true. The search
// grounds it into one extra ground action per instance whose positive
// literals are relaxed-reachable, each adding a fresh goal atom, and then
// looks for that atom: the goal test tries the instances as actions, and
// h_FF, through h_add's best supporter, prices the cheapest instance.
struct LiftedGoal {
  std::span<const blackboard::Parameter> parameters;
  const blackboard::Condition* condition = nullptr;  // terms index `parameters`
};

struct ForwardSearchLimits {
  std::size_t max_expansions = 200000;  // states the first, greedy search may expand
  // States the passes after the first plan may expand, together, looking
  // for a shorter one (0: keep the first plan, after action elimination).
  std::size_t improvement_expansions = 20000;
  // Wall-clock time by which to stop (kLimit, or the best plan so far);
  // checked every few hundred expansions.
  std::optional<std::chrono::steady_clock::time_point> deadline;
  // When set, the improvement passes may also expand at most this many
  // times what the first search expanded: on a task whose first plan came
  // cheap but whose states are costly to evaluate (many ground actions),
  // the passes then cost about what the plan did, not a fixed budget.
  std::optional<double> improvement_ratio;
  // When set, the improvement passes may also expand at most this many
  // states times the task's ground actions, together: every state costs
  // about that much to evaluate, so on a task with many ground actions the
  // passes get fewer states and cost about as much time as on a small one,
  // while small tasks keep their whole improvement_expansions.
  std::optional<std::uint64_t> improvement_work;

  // Limits on expansions alone.
  static ForwardSearchLimits at_most(std::size_t expansions, std::size_t improvement = 20000) {
    ForwardSearchLimits limits;
    limits.max_expansions = expansions;
    limits.improvement_expansions = improvement;
    return limits;
  }

  bool past_deadline(std::size_t expansions) const {
    return deadline && expansions % 256 == 0 && std::chrono::steady_clock::now() >= *deadline;
  }
};

struct ForwardSearchResult {
  enum class Outcome : std::uint8_t { kFound, kExhausted, kLimit };
  Outcome outcome = Outcome::kLimit;
  std::vector<GroundStep> plan;  // when kFound: applicable in turn, goals hold at the end
  std::size_t expansions = 0;
  // A lifted goal's instance that holds at the end (one object per
  // variable); empty for ground goals.
  std::vector<blackboard::ObjectId> goal_binding;
};

// Searches from `state` (the atoms that hold; every other atom is false) for
// a sequence of ground actions of `task` after which every goal holds.
ForwardSearchResult forward_search(const blackboard::PlanningTask& task,
                                   std::span<const blackboard::GroundAtom> state,
                                   std::span<const GroundGoal> goals,
                                   const ForwardSearchLimits& limits = {});
// The same for a goal with variables; goal_binding tells the instance met.
ForwardSearchResult forward_search(const blackboard::PlanningTask& task,
                                   std::span<const blackboard::GroundAtom> state,
                                   const LiftedGoal& goal, const ForwardSearchLimits& limits = {});

}  // namespace ipem::plugins::guides

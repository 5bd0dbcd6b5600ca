#pragma once
// What plan adaptation (plan_adaptation.h) replays: the plan's steps still
// to come in an order its orderings allow, grounded as a replay from the
// current world meets them, and the weakest precondition of every suffix.
// Internal to plugins/best_first.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "blackboard/plan.h"
#include "plugins/best_first/plan_adaptation.h"
#include "plugins/guides/forward_search.h"
#include "plugins/guides/ground_search.h"
#include "plugins/guides/search_space.h"

namespace ipem::plugins::best_first::replay {

// The plan's steps still to come (live, primitive, not synthetic, executing
// or unexecuted), in an order the plan's orderings allow: executing ones
// first, then the order `order_hint` gives (per step id, -1 for none), then
// step ids; with one object per argument once grounded.
struct Remaining {
  std::vector<blackboard::StepId> steps;
  std::vector<guides::GroundStep> ground;
  std::size_t executing = 0;  // the first `executing` steps are in execution
};
// Nullopt for a plan with compound steps, or orders with a cycle.
std::optional<Remaining> remaining_steps(const blackboard::Plan& plan,
                                         std::span<const std::int64_t> order_hint);

// The steps grounded as a first replay from `start` meets them (executing
// ones apply whatever holds, the others where they can), and END's goals.
// `loosen` grounds without the constraints of the ranges about to go (the
// world broke them, or their producer has timed out) and prefers objects
// that let each step apply where it stands: SIPE's reinstantiation, which
// the paper likens to excising a range and reducing prior at BEGIN.
// Otherwise the plan's bindings stand and open classes take the guide's
// objects (`hint`: per step id, one per argument) or the first they may
// denote. Nullopt when a class denotes nothing or a positive goal is
// unknown to the space.
struct Grounding {
  Remaining remaining;
  std::vector<std::optional<std::uint32_t>> actions;  // per step; nullopt: not grounded
  std::vector<guides::GroundGoal> goals;              // END's, in END's order
  guides::ground::Goals end_goals;
};
std::optional<Grounding> ground_steps(const blackboard::Plan& plan,
                                      const guides::SearchSpace& space,
                                      std::span<const std::vector<blackboard::ObjectId>> hint,
                                      Remaining remaining, const guides::ground::State& start,
                                      bool loosen);

// The weakest precondition of the suffix from each position j in [0, n]:
// the atoms that must hold and those that must not for steps j.. to apply
// in turn and reach the goals. `valid[j]` false: no state lets that suffix
// through (a step deletes what a later one needs, or has no ground action).
struct Regression {
  std::vector<guides::ground::State> positive, negative;
  std::vector<bool> valid;

  bool satisfied(std::size_t j, const guides::ground::State& state) const;
  guides::ground::Goals goals(const guides::ground::GroundTask& task, std::size_t j) const;
};
Regression regress(const guides::ground::GroundTask& task,
                   std::span<const std::optional<std::uint32_t>> actions,
                   const guides::ground::Goals& goals);

// The steps still to come mapped onto `fresh`, a sequence planned afresh
// from the state after the executing steps: each step of `fresh`, in order,
// keeps the first step to come not used yet that is after the last kept one
// and stands for the same ground action; the executing steps stay in
// front; every other step to come is dropped.
AdaptedSequence map_onto(const Remaining& remaining, std::vector<guides::GroundStep> fresh);

}  // namespace ipem::plugins::best_first::replay

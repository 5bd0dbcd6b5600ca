#pragma once
// Plan adaptation: when the world changed under a plan, the sequence the
// repair should rebuild is the plan's own remaining steps, mended where the
// change broke them, not a plan searched afresh (Nebel & Koehler's case for
// reuse; LPG-ADAPT's replanning windows, Gerevini & Serina).
//
// adapt_plan takes the plan's live primitive steps that are still to come
// (executing ones first: their effects are still expected; then the
// unexecuted ones, in an order their orderings allow), grounds them (the
// bindings, the old guide's objects, or the first objects the bindings
// allow), and replays the sequence from the current world description:
//   - a step the rest of the sequence no longer needs (the world did its
//     work: what the steps after it need already holds) is dropped;
//   - at the first step that no longer applies (or at the end, when the
//     goals do not hold), a window of the sequence [k, j) is replaced by a
//     short bridge from the state reached so far into the weakest
//     precondition of the suffix from j (regressed through the suffix, so
//     the suffix then applies as it is). Windows with an empty bridge (the
//     world made steps k..j-1 unnecessary) cost nothing; so does a window
//     whose relaxed plan applies as it is; otherwise a bounded greedy
//     search on h_FF looks for the bridge, in rounds of growing budgets
//     over the windows (the bridge starting at k, a few before it, and one
//     at the front that puts back what the whole rest relies on: a moved
//     object moved back), and finally j = the end (the rest planned again
//     after the steps that still apply). The cheapest bridge plus suffix
//     wins. When no window works,
//     a plan searched afresh from what the executing steps will leave
//     takes its place, and the steps to come that agree with it (the same
//     ground action, in the same order) are kept.
// The result names, per element, the plan step it keeps (or none, for a
// bridge step), and the steps it drops; a partial plan follows it
// (plan_guide.h) with its executing and committed steps.
//
// HTN plans (compound steps) are not adapted: nullopt.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "blackboard/plan.h"
#include "plugins/guides/forward_search.h"
#include "plugins/guides/search_space.h"

namespace ipem::plugins::best_first {

struct AdaptedSequence {
  std::vector<guides::GroundStep> steps;
  // Per element of `steps`: the plan step it keeps, or kNoStep for a new one.
  std::vector<blackboard::StepId> plan_steps;
  // The plan's steps still to come that the sequence leaves out, ascending.
  std::vector<blackboard::StepId> dropped;
  // END's preconditions as the sequence reaches them (a goal with
  // variables takes the objects the replay chose), in END's order.
  std::vector<guides::GroundGoal> goals;
  // How the old sequence was mended.
  enum class Repair : std::uint8_t {
    kNone,       // it still applies and reaches the goals as it is
    kDropped,    // only steps the world made unnecessary were left out
    kBridged,    // a window was replaced by a bridge
    kReplanned,  // everything after the steps that still apply was planned again
  };
  Repair repair = Repair::kNone;
  std::size_t bridge_length = 0;
};

struct AdaptationLimits {
  // States one bridge search may expand.
  std::size_t bridge_expansions = 2000;
  // Windows tried past the first failing step, besides the one to the end.
  std::size_t extra_windows = 4;
  // The search of the window to the end (the rest planned again).
  guides::ForwardSearchLimits replan;
};

// `hint`, when not empty: per plan step id, an object per argument that a
// guide the plan followed gave it (empty for none), used for arguments the
// bindings leave open. `order_hint`: per plan step id, its position in that
// guide (-1 for none), the tie-break among steps the orders leave free.
// The space must cover the plan's CWD. Nullopt when the plan cannot be
// adapted (an HTN plan, a goal argument left open) or no plan is found.
std::optional<AdaptedSequence> adapt_plan(const blackboard::Plan& plan, guides::SearchSpace& space,
                                          std::span<const std::vector<blackboard::ObjectId>> hint,
                                          std::span<const std::int64_t> order_hint,
                                          const AdaptationLimits& limits);

// What a search space for adapting `plan` must be grounded from: the CWD's
// atoms and the atoms its executing steps are still expected to add.
std::vector<blackboard::GroundAtom> atoms_to_expect(const blackboard::Plan& plan);

}  // namespace ipem::plugins::best_first

#pragma once
// Reduce's support of a negative precondition by BEGIN under the closed
// world (PDDL's init is complete: what it does not list is false). The Plan
// posts the range and the separations that are forced
// (Plan::add_closed_world_range); what is a choice stays here: a CWD fact
// that agrees with the atom except at two or more open argument positions
// can be kept apart at any one of them, so the fix splits into one
// alternative per position of the first such fact.
//
// One alternative posts one separation. When no such fact remains after
// it, the same apply adds the range, which adopts every separation chosen
// for this precondition (they become owned by the range, so excising the
// range frees them again). When another such fact remains, the apply stops
// there: the precondition is still unsupported and its next fixes choose for
// the next fact. Until adopted, the chosen separations are owned by
// pending_choice_owner(consumer, precondition). A chain of small choices
// rather than one fix per combination keeps the fix list linear in the
// arity when many facts are involved (say `not (road ?from ?to)` against a
// road map), as the paper prefers simple transformations composed.

#include <cstdint>
#include <limits>
#include <vector>

#include "blackboard/plan.h"
#include "knowledge_sources/plugin_api.h"

namespace ipem::plugins::reduce {

// Fix::data[2] of a closed-world prior fix that needs no choice.
inline constexpr std::uint32_t kNoChoice = std::numeric_limits<std::uint32_t>::max();

// Owners [kFirstPendingOwner, blackboard::kFirstStepOwner) are reduce's:
// kFirstPendingOwner + (consumer << 8 | precondition). kNoOwner when the
// pair does not fit (a consumer id of 2^21 or more, or a precondition index
// of 256 or more); such a precondition is then offered no split fixes.
inline constexpr blackboard::ConstraintOwner kFirstPendingOwner = blackboard::ConstraintOwner{1}
                                                                  << 29;
blackboard::ConstraintOwner pending_choice_owner(blackboard::StepId consumer,
                                                 std::uint32_t precondition);

// Appends the closed-world `prior` fixes (kind `prior_kind`, cost 0) for the
// negative precondition `precondition` of `consumer`: none when a live CWD
// fact necessarily codesignates with the atom; {BEGIN, kClosedWorldEffect,
// kNoChoice, 0} when no fact leaves two or more positions open; else
// {BEGIN, kClosedWorldEffect, fact, position} for each open position of the
// first such fact.
void closed_world_fixes(const blackboard::Plan& plan, blackboard::StepId consumer,
                        std::uint32_t precondition, std::uint32_t prior_kind,
                        std::vector<knowledge_sources::Fix>& out);

// Applies one of those fixes (`fact`, `position` as in its data); false when
// it no longer applies.
bool apply_closed_world(blackboard::Plan& plan, blackboard::StepId consumer,
                        std::uint32_t precondition, std::uint32_t fact, std::uint32_t position);

}  // namespace ipem::plugins::reduce

#pragma once
// Choosing one object per codesignation class. Codesignation checks its
// classes only pairwise (x != y with both limited to one object passes), so
// a separation-respecting choice may not exist even when the store accepted
// every constraint; and a closed-world range (Plan::add_closed_world_range)
// needs its atom absent from the world, which its separations alone do not
// ensure. This is the complete search for a choice that keeps both
// (grounding_search.h).

#include <span>
#include <unordered_map>

#include "blackboard/plan.h"

namespace ipem::solution {

// Objects for the classes of `nodes`, of every class a live constraint of
// the plan touches and of every argument of a live closed-world range's
// atom, keyed by class representative (Codesignation::find). Bound classes
// keep their constant; the others get values from Codesignation::domain
// such that every separation holds and no closed-world range's atom is a
// live CWD fact, smallest first where there is a choice, so the answer is
// deterministic. Throws ExtractionError naming the classes (and the ranges)
// when no choice keeps them all.
std::unordered_map<blackboard::VarId, blackboard::ObjectId> ground_classes(
    const blackboard::Plan& plan, std::span<const blackboard::VarId> nodes);

}  // namespace ipem::solution

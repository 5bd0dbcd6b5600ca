#pragma once
// Choosing one object per codesignation class. Codesignation checks its
// classes only pairwise (x != y with both limited to one object passes), so
// a separation-respecting choice may not exist even when the store accepted
// every constraint; this is the complete search for one: each connected
// group of separated unbound classes is a small graph colouring problem,
// solved by backtracking with the most constrained class first and forward
// checking.

#include <span>
#include <unordered_map>

#include "blackboard/plan.h"

namespace ipem::solution {

// Objects for the classes of `nodes` and of every class a live constraint of
// the plan touches, keyed by class representative (Codesignation::find).
// Bound classes keep their constant; the others get values from
// Codesignation::domain, smallest first where there is a choice, so the
// answer is deterministic. Throws ExtractionError naming the classes when
// no choice keeps every separation.
std::unordered_map<blackboard::VarId, blackboard::ObjectId> ground_classes(
    const blackboard::Plan& plan, std::span<const blackboard::VarId> nodes);

}  // namespace ipem::solution

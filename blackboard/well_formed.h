#pragma once
// The well-formedness of a partial plan ([Ambros-Ingerson 1985], paper 3.2):
// every plan transformation must preserve it, so tests and debug builds of
// the scheduler check it after each one.

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "blackboard/plan.h"

namespace ipem::blackboard {

// Everything that makes `plan` ill-formed, one message per defect (empty
// when well-formed): a cyclic order; BEGIN not necessarily before, or END
// not necessarily after, a live step; a range whose producer is not
// necessarily before its consumer, whose literals differ in predicate or
// sign or whose arguments do not necessarily codesignate, or that mentions
// a step or index that does not exist; a class that can denote no object, a
// step argument bound to a constant outside its type, an Ivar bound to a
// constant; a posted constraint that does not hold; an order or range on a
// step that is not live; a closed-world range whose atom does not
// necessarily differ from a live CWD fact it was made against. A range from
// BEGIN whose fact left the CWD, or a closed-world range whose atom a new
// fact matches, is not ill-formed: that is the unsupported-range flaw
// (Plan::unsupported_ranges).
std::vector<std::string> check_well_formed(const Plan& plan);

// A cycle among `edges` over nodes [0, node_count), as the nodes along it
// with the first repeated at the end (`{2, 5, 2}`); nullopt when acyclic.
std::optional<std::vector<StepId>> find_order_cycle(
    std::size_t node_count, std::span<const std::pair<StepId, StepId>> edges);

// The message check_well_formed gives for `cycle`.
std::string describe_order_cycle(const Plan& plan, const std::vector<StepId>& cycle);

}  // namespace ipem::blackboard

#pragma once
// HDDL method preconditions as primitive steps. A method's :precondition
// must hold right before its first subtask; a plan-space planner protects a
// condition by making it the precondition of a step, so every method with a
// precondition gets a synthetic action schema
// `__method_precondition_<method>`: the method's parameters and
// precondition, no effects. Expanding the method adds one step of it,
// ordered before all of the method's children (plugins/expand), and reduce
// and linearize then treat its preconditions like any other.
//
// Printers of plans and validators must hide actions whose name starts with
// `__` (is_synthetic_action): they are bookkeeping, not part of the solution.
// PDDL and HDDL names start with a letter, so no domain can declare one.

#include <cstddef>
#include <optional>
#include <string_view>

#include "blackboard/schema.h"

namespace ipem::blackboard {

inline constexpr std::string_view kSyntheticPrefix = "__";
inline constexpr std::string_view kMethodPreconditionPrefix = "__method_precondition_";

// Whether a method has something to check before its first subtask (a
// literal or an equality).
bool has_method_precondition(const blackboard::Method& method);

// Appends the synthetic schema of every method with a precondition to
// task.domain.actions (interning its name) and returns how many it added;
// a method whose schema is already there is skipped, so a second call adds
// nothing. The planner calls it once after reading the task and before
// making any Plan of it: a Plan points into the action table, which this
// may reallocate.
std::size_t prepare_hierarchical_task(blackboard::PlanningTask& task);

// The synthetic action of `method`, if prepare_hierarchical_task made one.
std::optional<blackboard::ActionId> method_precondition_action(const blackboard::Domain& domain,
                                                               blackboard::MethodId method);

// True for names, and actions, that printers and validators must hide.
bool is_synthetic_name(std::string_view name);
bool is_synthetic_action(const blackboard::Domain& domain, blackboard::ActionId action);

}  // namespace ipem::blackboard

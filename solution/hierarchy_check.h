#pragma once
// The hierarchical half of the validator: does the decomposition refine the
// initial task network? Two passes over the tree of decomposition_tree.h:
// first what no state decides (methods match their tasks, children match
// subtasks, :constraints and types hold), then, with the states of the
// executed plan, the orderings, the method preconditions and the states of
// tasks that have no steps below them.
//
// A task with steps covers the states from the one before its first step to
// the one after its last; its method precondition must hold before its first
// step. A task without steps sits in one state of its parent's span, after
// every sibling ordered before it and before every sibling ordered after it,
// and its precondition (and its whole subtree's) must hold there.

#include <optional>
#include <string>
#include <vector>

#include "blackboard/schema.h"
#include "solution/decomposition_tree.h"
#include "solution/ground_state.h"
#include "solution/solution_plan.h"

namespace ipem::solution {

// The first violation in words, or nullopt. `states` holds every state of
// the executed plan. `warnings`, when not null, receives one line per root
// line or method line that is valid only in an order other than the one
// written (network_matcher.h, Listing): ipem accepts it, the IPC 2020
// verifier does not.
std::optional<std::string> check_hierarchy(const blackboard::PlanningTask& task,
                                           const SolutionPlan& plan, const DecompositionTree& tree,
                                           const StateTimeline& states,
                                           std::vector<std::string>* warnings = nullptr);

}  // namespace ipem::solution

#pragma once
// How much primitive work a compound task needs at least: the task
// decomposition graph estimate of HTN plan-space search (as in PANDA's TDG
// heuristics), for strategies that rate partial plans with unexpanded
// compound steps.
//
// Preconditions and variables are ignored: a method costs the sum of its
// subtasks, a primitive subtask 1 (0 for a synthetic `__` action, which is
// bookkeeping), a compound subtask the least cost of its task's methods;
// a task with no finite decomposition costs infinity. Recursive tasks are
// fine: the least fixpoint is found, so a task with one recursive and one
// terminating method costs what its cheapest full decomposition does.

#include <vector>

#include "blackboard/schema.h"
#include "plugins/heuristics/relaxed_costs.h"

namespace ipem::plugins::heuristics {

// Least number of primitive steps per compound task and method of one
// PlanningTask. Immutable once built, so concurrent reads are safe.
class TaskDecompositionCosts {
 public:
  // With `reachability` (read only while constructing), a primitive action
  // no ground instance of which is relaxed-reachable (schema cost infinite)
  // costs infinity, and so does a method whose precondition's synthetic
  // action (prepare_hierarchical_task) is unreachable.
  explicit TaskDecompositionCosts(const blackboard::PlanningTask& task,
                                  const RelaxedCosts* reachability = nullptr);

  // kInfiniteCost for a task with no finite decomposition or an unknown id.
  double min_primitive_steps(blackboard::CompoundTaskId task) const;
  double method_min_primitive_steps(blackboard::MethodId method) const;
  // 1, 0 for synthetic actions, kInfiniteCost for unreachable ones.
  double primitive_steps(blackboard::ActionId action) const;
  // A subtask as it stands in a network, primitive or compound.
  double call_min_primitive_steps(const blackboard::TaskCall& call) const;
  // The sum over a network's subtasks, e.g. the problem's :htn.
  double network_min_primitive_steps(const blackboard::TaskNetwork& network) const;

 private:
  std::vector<double> task_costs_;    // per CompoundTaskId
  std::vector<double> method_costs_;  // per MethodId
  std::vector<double> action_costs_;  // per ActionId
};

}  // namespace ipem::plugins::heuristics

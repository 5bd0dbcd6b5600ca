#pragma once
// The estimates a search strategy rates partial plans with, bundled per
// task and shared: the relaxed costs of open conditions (relaxed_costs.h)
// and the decomposition costs of unexpanded compound steps (task_costs.h),
// the latter aware of which actions are relaxed-reachable.

#include <memory>

#include "blackboard/schema.h"
#include "plugins/common/per_task_cache.h"
#include "plugins/heuristics/relaxed_costs.h"
#include "plugins/heuristics/task_costs.h"

namespace ipem::plugins::heuristics {

// Both tables of one PlanningTask; immutable, so concurrent reads are safe.
// For a PDDL task the decomposition table is empty.
struct TaskHeuristics {
  explicit TaskHeuristics(const blackboard::PlanningTask& task)
      : relaxed(task), decomposition(task, &relaxed) {}

  RelaxedCosts relaxed;
  TaskDecompositionCosts decomposition;
};

using HeuristicsCache = common::PerTaskCache<TaskHeuristics>;

// The heuristics of `task` from one cache per loaded module (each plugin
// links its own copy of this library), computed on first use by whichever
// thread asks first. Call it after prepare_hierarchical_task: a task whose
// action table changes afterwards is treated as a new task. The pointer
// must not outlive the module it came from.
std::shared_ptr<const TaskHeuristics> shared_heuristics(const blackboard::PlanningTask& task);

}  // namespace ipem::plugins::heuristics

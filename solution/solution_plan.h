#pragma once
// A ground solution plan as the IPC validators see it: the primitive steps in
// execution order and, for HTN problems, the decomposition that produced
// them. It refers to a PlanningTask by ids only and knows nothing of partial
// plans, so the reader, the writer, the validator and the extraction from a
// finished blackboard::Plan can all meet here.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "blackboard/schema.h"

namespace ipem::solution {

// An id of the IPC 2020 HTN plan format: primitive steps and decomposed
// tasks share one id space.
using TaskId = std::uint32_t;

// One primitive step: an action applied to objects.
struct PrimitiveStep {
  TaskId id = 0;  // for sequential (PDDL) plans, the 0-based position
  blackboard::ActionId action = 0;
  std::vector<blackboard::ObjectId> args;
  friend bool operator==(const PrimitiveStep&, const PrimitiveStep&) = default;
};

// How one compound task was refined: the task instance, the method chosen
// and the ids of the tasks the method put in its place (compound tasks or
// primitive steps), in the order the plan lists them.
struct Decomposition {
  TaskId id = 0;
  blackboard::CompoundTaskId task = 0;
  std::vector<blackboard::ObjectId> args;
  blackboard::MethodId method = 0;
  std::vector<TaskId> children;
  friend bool operator==(const Decomposition&, const Decomposition&) = default;
};

// The whole solution. `hierarchical` plans carry a decomposition whose
// `roots` stand for the problem's initial task network; sequential plans
// leave roots and decompositions empty.
struct SolutionPlan {
  std::vector<PrimitiveStep> steps;  // in execution order
  bool hierarchical = false;
  std::vector<TaskId> roots;
  std::vector<Decomposition> decompositions;  // in the order written
  friend bool operator==(const SolutionPlan&, const SolutionPlan&) = default;
};

// Names as the plan formats write them (lower case, as interned).
const std::string& object_name(const blackboard::PlanningTask& task, blackboard::ObjectId object);
// `name arg ...` without parentheses, the IPC 2020 HTN line form. Ids out
// of range are written as `<action 7>`, `<object 9>` so that text for a
// broken hand-built plan never reads out of bounds.
std::string call_words(const blackboard::PlanningTask& task, bool primitive, std::uint32_t schema,
                       std::span<const blackboard::ObjectId> args);
// `(move a b c)`.
std::string step_text(const blackboard::PlanningTask& task, const PrimitiveStep& step);
// `(deliver crate harbour)`.
std::string task_text(const blackboard::PlanningTask& task, const Decomposition& decomposition);

}  // namespace ipem::solution

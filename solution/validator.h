#pragma once
// The independent plan validator behind `ipem validate`. It checks a ground
// SolutionPlan against the task's schemas with ground states only (see
// ground_state.h) and never touches the planner's Plan, Codesignation or
// OrderGraph, so a bug there cannot hide itself here.
//
// Sequential semantics (PDDL, closed world): from the initial state each
// step's arguments fit the action's parameter types and its precondition
// holds (positive literals true, negative ones false, equalities on its
// arguments), then its deletes and then its adds are applied; the goal holds
// at the end (a goal with variables: under some assignment of objects that
// fit their types and satisfy the goal's equalities). Hierarchical plans must moreover refine the
// initial task network (docs/plans.md spells the rules out): roots match the :htn subtasks, each
// decomposition matches its method (task, subtasks, :constraints, :ordering, precondition before
// the first step below it), every step lies under exactly one task and every task under a root.

#include <cstddef>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "blackboard/schema.h"
#include "solution/solution_plan.h"

namespace ipem::solution {

struct ValidateOptions {
  // Receives the state change of every step when not null (`--verbose`).
  std::ostream* trace = nullptr;
};

// The outcome: valid, or the first violation found, in words.
struct Verdict {
  bool valid = true;
  std::string reason;  // empty when valid
  // What a valid plan gets right only for ipem: a root or method line that
  // matches its network only in an order other than the one written, which
  // the IPC 2020 verifier (matching in the order written) rejects.
  std::vector<std::string> warnings{};
  // "valid" or "plan is not valid: REASON".
  std::string str() const { return valid ? "valid" : "plan is not valid: " + reason; }
};

// Violations are looked for in this order: the plan's shape (hierarchical
// or not, as the problem requires; ids and tree structure), the steps in
// execution order, the goal, then the decomposition top-down.
Verdict validate(const blackboard::PlanningTask& task, const SolutionPlan& plan,
                 const ValidateOptions& options = {});

}  // namespace ipem::solution

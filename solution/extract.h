#pragma once
// Turning a finished partial plan into a ground SolutionPlan: the live
// primitive steps in a deterministic linearization (linearization.h), the
// planner's synthetic steps left out (synthetic_actions.h), every argument
// an object (grounding.h), and for HTN problems the decomposition recorded
// by Plan::expand, numbered as the IPC 2020 format expects (steps 0..n-1 in
// execution order, then the decomposed tasks depth-first from the roots).

#include <stdexcept>

#include "blackboard/plan.h"
#include "solution/solution_plan.h"

namespace ipem::solution {

// Why a plan could not be extracted: a compound step left unexpanded, a
// decomposition that lost a step, or no grounding that keeps every
// separation and keeps every closed-world range's atom out of the world.
class ExtractionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// For a plan with no flaws left. Arguments take the constant their class is
// bound to, else objects chosen by grounding.h. Throws ExtractionError.
SolutionPlan extract_solution(const blackboard::Plan& plan);

}  // namespace ipem::solution

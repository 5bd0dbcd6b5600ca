#pragma once
// Writing solution plans in the formats plan_reader.h reads: sequential
// plans as `(action arg ...)` lines, hierarchical ones in the IPC 2020 HTN
// track format. Reading the text back gives the same SolutionPlan.

#include <ostream>
#include <string>

#include "blackboard/schema.h"
#include "solution/solution_plan.h"

namespace ipem::solution {

// The format follows plan.hierarchical. Sequential plans end with a
// `; cost = N (unit cost)` comment, as IPC planners print it.
void write_plan(std::ostream& out, const blackboard::PlanningTask& task, const SolutionPlan& plan);
std::string plan_text(const blackboard::PlanningTask& task, const SolutionPlan& plan);

}  // namespace ipem::solution

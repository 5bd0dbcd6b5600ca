#pragma once
// Reading solution plans in the two IPC formats. A problem with an initial
// task network (:htn) takes the IPC 2020 HTN track format
//
//   ==>
//   0 drive truck1 depot market
//   root 5 6
//   5 deliver crate harbour -> m-deliver 7 0 8 9
//   <==
//
// and every other problem the sequential PDDL format, one `(action arg ...)`
// per line. docs/plans.md has both in full. Names are case-insensitive and
// checked against the task as they are read; a malformed line is refused
// with a pddl::ReadError naming file:line:col, what was expected and what
// was found. The reader checks what the text alone decides (names, arities,
// ids, the shape of the decomposition); whether the plan solves the problem
// is the validator's question (validator.h).

#include <filesystem>
#include <string>
#include <string_view>

#include "blackboard/pddl/diagnostic.h"
#include "blackboard/schema.h"
#include "blackboard/solution/solution_plan.h"

namespace ipem::solution {

// Reads `text` in the format the problem asks for; `file_name` is used in
// messages only. Throws pddl::ReadError.
SolutionPlan read_plan(const blackboard::PlanningTask& task, std::string_view text,
                       std::string file_name = "plan.txt");
// The same from a file; an unreadable file is "PATH: cannot read file: ...".
SolutionPlan read_plan_file(const blackboard::PlanningTask& task,
                            const std::filesystem::path& path);

// The two formats, whatever the problem says.
SolutionPlan read_sequential_plan(const blackboard::PlanningTask& task, std::string_view text,
                                  std::string file_name = "plan.txt");
SolutionPlan read_hierarchical_plan(const blackboard::PlanningTask& task, std::string_view text,
                                    std::string file_name = "plan.txt");

}  // namespace ipem::solution

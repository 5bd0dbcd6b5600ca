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
// per line. docs/plans.md has both in full. Names are checked against the
// task as they are read, case-insensitively unless asked otherwise (the IPC
// 2020 HTN verifier compares them as written); a malformed line is refused
// with a pddl::ReadError naming file:line:col, what was expected and what
// was found. The reader checks what the text alone decides (names, arities,
// ids, the shape of the decomposition); whether the plan solves the problem
// is the validator's question (validator.h).

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "blackboard/schema.h"
#include "pddl/diagnostic.h"
#include "solution/solution_plan.h"

namespace ipem::solution {

struct PlanReadOptions {
  // Compare action, task, method and object names as written, as the IPC
  // 2020 HTN verifier does: a name spelled otherwise than its declaration
  // (`groundstation2` for `GroundStation2`) is refused. Off by default:
  // names are case-insensitive, as in PDDL, and each name spelled otherwise
  // is reported once in `warnings`.
  bool case_sensitive_names = false;
  // Receives warnings (findings that do not stop reading) when not null.
  std::vector<pddl::Diagnostic>* warnings = nullptr;
};

// Reads `text` in the format the problem asks for; `file_name` is used in
// messages only. Throws pddl::ReadError.
SolutionPlan read_plan(const blackboard::PlanningTask& task, std::string_view text,
                       std::string file_name = "plan.txt", const PlanReadOptions& options = {});
// The same from a file; an unreadable file is "PATH: cannot read file: ...".
SolutionPlan read_plan_file(const blackboard::PlanningTask& task, const std::filesystem::path& path,
                            const PlanReadOptions& options = {});

// The two formats, whatever the problem says.
SolutionPlan read_sequential_plan(const blackboard::PlanningTask& task, std::string_view text,
                                  std::string file_name = "plan.txt",
                                  const PlanReadOptions& options = {});
SolutionPlan read_hierarchical_plan(const blackboard::PlanningTask& task, std::string_view text,
                                    std::string file_name = "plan.txt",
                                    const PlanReadOptions& options = {});

}  // namespace ipem::solution

// `ipem validate DOMAIN PROBLEM PLAN`: check a solution plan independently
// of the planner (solution/validator.h).

#include <spdlog/spdlog.h>

#include <ostream>
#include <string>
#include <vector>

#include "apps/arguments.h"
#include "apps/command.h"
#include "pddl/reader.h"
#include "solution/plan_reader.h"
#include "solution/validator.h"

namespace ipem::apps {
namespace {

// A plan that was read but does not solve the problem. It shares its value
// with kExitInternalError because the IPC validators exit 1 for an invalid
// plan; `validate` has no other use for 1.
constexpr int kExitInvalidPlan = 1;

void print_diagnostic(std::ostream& err, const pddl::Diagnostic& d, std::string_view severity) {
  err << d.where() << ": " << severity << ": " << d.message << "\n";
}

struct ValidateArguments {
  std::vector<std::string> files;
  ReadingOptions reading;
  solution::PlanReadOptions plan_options;
  bool verbose = false;
};

// Every option of `ipem validate`, stored into `parsed`.
po::options_description validate_options(ValidateArguments& parsed) {
  po::options_description options("Options");
  options.add_options()  //
      ("case-sensitive", flag(parsed.plan_options.case_sensitive_names),
       "refuse a plan whose names are not spelled as declared")  //
      ("verbose,v", flag(parsed.verbose), "print every step's state change before the verdict");
  options.add(reading_options(parsed.reading));
  return options;
}

void print_validate_options(std::ostream& out) {
  ValidateArguments unused;
  print_options(out, validate_options(unused));
}

int run_validate(const std::vector<std::string>& args, CommandIo io) {
  ValidateArguments parsed;
  parse_command_line(args, validate_options(parsed),
                     [&parsed](const std::string& file) { parsed.files.push_back(file); });
  const std::vector<std::string>& files = parsed.files;
  if (files.size() != 3)
    throw UsageError("expected DOMAIN, PROBLEM and PLAN, found " + std::to_string(files.size()) +
                     " file argument" + (files.size() == 1 ? "" : "s"));
  pddl::ReadOptions options = parsed.reading.options();
  solution::PlanReadOptions& plan_options = parsed.plan_options;
  const bool verbose = parsed.verbose;

  auto logger = spdlog::get("ipem");
  std::vector<pddl::Diagnostic> warnings;
  options.warnings = &warnings;
  try {
    if (logger) logger->debug("reading {} and {}", files[0], files[1]);
    const blackboard::PlanningTask task = pddl::read_files(files[0], files[1], options);
    for (const auto& w : warnings) print_diagnostic(io.err, w, "warning");
    warnings.clear();
    if (logger) logger->debug("reading plan {}", files[2]);
    plan_options.warnings = &warnings;
    const solution::SolutionPlan plan = solution::read_plan_file(task, files[2], plan_options);
    for (const auto& w : warnings) print_diagnostic(io.err, w, "warning");
    warnings.clear();
    solution::ValidateOptions validate_options;
    if (verbose) validate_options.trace = &io.out;
    const solution::Verdict verdict = solution::validate(task, plan, validate_options);
    for (const std::string& w : verdict.warnings) io.err << files[2] << ": warning: " << w << "\n";
    io.out << verdict.str() << "\n";
    return verdict.valid ? kExitOk : kExitInvalidPlan;
  } catch (const pddl::ReadError& e) {
    for (const auto& w : warnings) print_diagnostic(io.err, w, "warning");
    print_diagnostic(io.err, e.diagnostic(), "error");
    return kExitBadInput;
  }
}

}  // namespace

Command validate_command() {
  return Command{
      "validate",
      "Check that a plan solves a problem, independently of the planner",
      "ipem validate DOMAIN PROBLEM PLAN [--strict] [--case-sensitive] [--verbose]",
      "Reads a domain, a problem and a plan, and checks the plan with ground states only\n"
      "(closed world: apply deletes, then adds). A PDDL problem takes one '(action arg ...)'\n"
      "per line; a problem with an initial task network takes the IPC 2020 HTN format\n"
      "('==>', the steps, 'root ...', one 'ID task args -> method children' line per\n"
      "decomposed task, '<=='), whose decomposition must refine the :htn network.\n"
      "Prints 'valid' and exits 0, or 'plan is not valid: ' and the first violation\n"
      "and exits 1. Input that cannot be read is reported as 'FILE:LINE:COL: error:\n"
      "MESSAGE' on stderr with exit 2. The formats and rules are in docs/plans.md.\n"
      "Warnings on stderr name what the IPC 2020 HTN verifier would reject although the\n"
      "plan is valid: a name not spelled as declared (the verifier compares names as\n"
      "written), and a root or method line that lists its tasks in an order the\n"
      "network's orderings do not allow (the verifier matches them in that order).\n",
      &print_validate_options,
      &run_validate};
}

}  // namespace ipem::apps

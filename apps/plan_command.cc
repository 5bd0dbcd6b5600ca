// `ipem plan DOMAIN PROBLEM [-o FILE] [options]`: plan with the knowledge
// sources and a strategy, print the plan in the IPC format and the search
// statistics on stderr.

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "apps/arguments.h"
#include "apps/command.h"
#include "apps/planner.h"
#include "pddl/reader.h"
#include "solution/plan_writer.h"

namespace ipem::apps {
namespace {

namespace ks = ipem::knowledge_sources;

// Exit status when no plan was found: the problem has none, or a budget ran
// out (the statistics say which).
constexpr int kExitNoPlan = 1;

struct PlanArguments {
  std::vector<std::string> files;
  std::optional<std::string> output;
  ReadingOptions reading;
  pddl::ReadOptions read_options;
  PlannerConfig config;
  scheduler::Budget budget;
};

// Every option of `ipem plan`, stored into `parsed`.
po::options_description plan_options(PlanArguments& parsed) {
  po::options_description options("Options");
  options.add_options()("output,o", path("FILE", parsed.output),
                        "write the plan to FILE instead of stdout");
  options.add(planner_options(parsed.config, parsed.budget));
  options.add(reading_options(parsed.reading));
  return options;
}

void print_plan_options(std::ostream& out) {
  PlanArguments unused;
  print_options(out, plan_options(unused));
}

PlanArguments parse_arguments(const std::vector<std::string>& args) {
  PlanArguments parsed;
  parse_command_line(args, plan_options(parsed),
                     [&parsed](const std::string& file) { parsed.files.push_back(file); });
  if (parsed.files.size() != 2)
    throw UsageError("expected DOMAIN and PROBLEM, found " + std::to_string(parsed.files.size()) +
                     " file argument" + (parsed.files.size() == 1 ? "" : "s"));
  parsed.read_options = parsed.reading.options();
  return parsed;
}

void print_diagnostic(std::ostream& err, const pddl::Diagnostic& d, std::string_view severity) {
  err << d.where() << ": " << severity << ": " << d.message << "\n";
}

std::string mebibytes(std::uint64_t bytes) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(1) << static_cast<double>(bytes) / (1024.0 * 1024.0)
      << " MiB";
  return out.str();
}

// One "key: value" line each, so that scripts (bench/) can read them.
void print_statistics(std::ostream& err, const Planner& planner) {
  const scheduler::Scheduler& scheduler = planner.scheduler();
  const scheduler::Statistics& s = scheduler.statistics();
  err << "status: " << scheduler::to_string(scheduler.status()) << " ("
      << scheduler.status_message() << ")\n"
      << "strategy: " << planner.strategy_name() << "\n";
  if (planner.solution()) err << "plan length: " << planner.solution()->steps.size() << "\n";
  err << "plans created: " << s.plans_created << "\n"
      << "plans expanded: " << s.plans_expanded << "\n"
      << "dead ends: " << s.dead_ends << "\n"
      << "backtracks: " << s.backtracks << "\n";
  if (s.step_bound != 0)
    err << "step bound: " << s.step_bound << " (iteration " << s.iterations << ")\n";
  if (s.open_peak > 1) err << "open plans (peak): " << s.open_peak << "\n";
  if (s.put_back != 0) err << "plans rated and put back: " << s.put_back << "\n";
  for (const auto& [flaw_class, count] : s.fixed_by_class)
    err << "fixed " << flaw_class << ": " << count << "\n";
  if (s.rejected_solutions != 0) err << "flawless plans refused: " << s.rejected_solutions << "\n";
  if (s.plugin_failures != 0) err << "plugin failures skipped: " << s.plugin_failures << "\n";
  err << "time: " << std::fixed << std::setprecision(3) << s.time.count() << " s\n"
      << "peak memory: " << mebibytes(s.peak_memory_bytes) << "\n";
}

// Planning never binds an Ivar to a constant (only executing its action
// does, paper section 5), so a problem that needs an answer first has no
// plan here even though it can be achieved: say so next to "no plan".
void note_information_gathering(std::ostream& err, const blackboard::PlanningTask& task) {
  std::string actions;
  for (const blackboard::ActionSchema& action : task.domain.actions)
    if (!action.ivars.empty())
      actions += (actions.empty() ? "'" : ", '") + task.domain.name_of(action) + "'";
  if (actions.empty()) return;
  err << "ipem plan: note: the domain has information-gathering actions (" << actions
      << ") whose Ivars only executing them binds; a problem that needs their answers "
         "cannot be planned for without executing\n";
}

int run_plan(const std::vector<std::string>& args, CommandIo io) {
  PlanArguments parsed = parse_arguments(args);
  std::vector<pddl::Diagnostic> warnings;
  parsed.read_options.warnings = &warnings;
  blackboard::PlanningTask task;
  try {
    task = pddl::read_files(parsed.files[0], parsed.files[1], parsed.read_options);
  } catch (const pddl::ReadError& e) {
    for (const auto& w : warnings) print_diagnostic(io.err, w, "warning");
    print_diagnostic(io.err, e.diagnostic(), "error");
    return kExitBadInput;
  }
  for (const auto& w : warnings) print_diagnostic(io.err, w, "warning");
  // Checked before planning, so that a bad path costs no search; written
  // only with a plan, through a temporary file renamed over it, so that a
  // run without a plan never destroys an earlier one.
  std::filesystem::path output_path, temporary_path;
  std::ofstream output_file;
  if (parsed.output) {
    output_path = *parsed.output;
    temporary_path = output_path;
    temporary_path += ".ipem-tmp";
    output_file.open(temporary_path);
    if (!output_file) {
      io.err << "ipem plan: cannot write " << *parsed.output << "\n";
      return kExitBadInput;
    }
  }
  // Whatever happens below, the temporary file does not stay behind.
  struct RemoveOnExit {
    std::filesystem::path path;
    ~RemoveOnExit() {
      std::error_code ignored;
      if (!path.empty()) std::filesystem::remove(path, ignored);
    }
  } cleanup{temporary_path};

  std::unique_ptr<Planner> planner;
  try {
    planner = std::make_unique<Planner>(task, parsed.config);
  } catch (const SetupError& e) {
    io.err << "ipem plan: " << e.what() << "\n";
    return kExitBadInput;
  }
  const scheduler::RunStatus status = planner->scheduler().run(parsed.budget);
  print_statistics(io.err, *planner);
  if (status == scheduler::RunStatus::kStopped) {
    io.err << "ipem plan: stopped: " << planner->scheduler().status_message() << "\n";
    return kExitBadInput;
  }
  if (status != scheduler::RunStatus::kSolved || !planner->solution()) {
    io.err << "ipem plan: no plan found: " << planner->scheduler().status_message() << "\n";
    if (status == scheduler::RunStatus::kNoSolution) note_information_gathering(io.err, task);
    return kExitNoPlan;
  }
  std::ostream& out = parsed.output ? static_cast<std::ostream&>(output_file) : io.out;
  solution::write_plan(out, task, *planner->solution());
  out.flush();
  if (!out) {
    io.err << "ipem plan: writing the plan failed\n";
    return kExitBadInput;
  }
  if (parsed.output) {
    output_file.close();
    std::error_code error;
    std::filesystem::rename(temporary_path, output_path, error);
    if (error) {
      io.err << "ipem plan: cannot write " << output_path.string() << ": " << error.message()
             << "\n";
      return kExitBadInput;
    }
  }
  return kExitOk;
}

}  // namespace

Command plan_command() {
  return Command{
      "plan",
      "Find a plan for a problem and print it in the IPC format",
      "ipem plan DOMAIN PROBLEM [-o FILE] [--strategy NAME] [options]",
      "Plans with every knowledge source found on the plugin search path (see 'ipem\n"
      "plugins') under the chosen strategy, and prints the plan: for PDDL one\n"
      "'(action arg ...)' per line; for HDDL the IPC 2020 format with the decomposition\n"
      "('==>', the steps, 'root ...', the method lines, '<=='). Every plan is extracted as\n"
      "a ground plan and validated independently before it is accepted. Statistics go to\n"
      "stderr, one 'key: value' per line. Exit 0 with a plan; 1 when there is none or a\n"
      "budget ran out (the 'status:' line says which); 2 on bad input or a failing plugin.\n",
      &print_plan_options,
      &run_plan};
}

}  // namespace ipem::apps

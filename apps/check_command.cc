// `ipem check DOMAIN [PROBLEM]`: read, type-check and summarise.

#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <optional>

#include "apps/arguments.h"
#include "apps/command.h"
#include "pddl/reader.h"

namespace ipem::apps {
namespace {

namespace bb = ipem::blackboard;

void print_diagnostic(std::ostream& err, const pddl::Diagnostic& d, std::string_view severity) {
  err << d.where() << ": " << severity << ": " << d.message << "\n";
}

void print_domain(std::ostream& out, const bb::Domain& domain, const std::string& path) {
  out << "domain: " << domain.name << " (" << path << ")\n";
}

void print_requirements(std::ostream& out, const bb::Domain& domain) {
  out << "requirements:";
  if (domain.requirements.declared.empty()) out << " (none)";
  for (const std::string& r : domain.requirements.declared) out << " " << r;
  out << "\n";
}

std::size_t ivar_actions(const bb::Domain& domain) {
  return static_cast<std::size_t>(std::count_if(domain.actions.begin(), domain.actions.end(),
                                                [](const auto& a) { return !a.ivars.empty(); }));
}

int run_check(const std::vector<std::string>& args, CommandIo io) {
  std::vector<std::string> files;
  ReadingOptions reading;
  parse_command_line(args, reading_options(reading),
                     [&files](const std::string& file) { files.push_back(file); });
  if (files.empty() || files.size() > 2)
    throw UsageError("expected DOMAIN and PROBLEM, found " + std::to_string(files.size()) +
                     " file arguments");
  pddl::ReadOptions options = reading.options();

  auto logger = spdlog::get("ipem");
  std::vector<pddl::Diagnostic> warnings;
  options.warnings = &warnings;
  try {
    if (logger) logger->debug("reading domain {}", files[0]);
    bb::Domain domain = pddl::read_domain_file(files[0], options);
    std::optional<bb::Problem> problem;
    if (files.size() == 2) {
      if (logger) logger->debug("reading problem {}", files[1]);
      problem = pddl::read_problem_file(domain, files[1], options);
    }
    for (const auto& w : warnings) print_diagnostic(io.err, w, "warning");

    const auto types = domain.types.size() - 1;  // `object` is implicit
    print_domain(io.out, domain, files[0]);
    if (problem) io.out << "problem: " << problem->name << " (" << files[1] << ")\n";
    print_requirements(io.out, domain);
    io.out << "types: " << types << "  constants: " << domain.constants.size();
    if (problem) io.out << "  objects: " << problem->objects.size() - domain.constants.size();
    io.out << "  predicates: " << domain.predicates.size() << "  actions: " << domain.actions.size()
           << "\n";
    io.out << "tasks: " << domain.tasks.size() << "  methods: " << domain.methods.size();
    if (problem) {
      io.out << "  init facts: " << problem->init.size()
             << "  goals: " << problem->goal.literals.size() + problem->goal.equalities.size()
             << "  initial tasks: " << problem->htn.subtasks.size();
    }
    io.out << "  ivar actions: " << ivar_actions(domain) << "\n";
    io.out << "ok\n";
    return kExitOk;
  } catch (const pddl::ReadError& e) {
    for (const auto& w : warnings) print_diagnostic(io.err, w, "warning");
    print_diagnostic(io.err, e.diagnostic(), "error");
    return kExitBadInput;
  }
}

void print_check_options(std::ostream& out) {
  ReadingOptions unused;
  print_options(out, reading_options(unused));
}

}  // namespace

Command check_command() {
  return Command{
      "check",
      "Read and type-check a domain and a problem, and summarise them",
      "ipem check DOMAIN [PROBLEM] [--strict]",
      "Reads a PDDL or HDDL domain and (optionally) a problem for it, checks every name,\n"
      "arity and type, and prints a summary: names, requirements and the number of types,\n"
      "constants, objects, predicates, actions, tasks, methods, initial facts, goals,\n"
      "initial tasks and actions with information variables (Ivars). Prints 'ok' and exits\n"
      "0 when the input is valid; otherwise prints 'FILE:LINE:COL: error: MESSAGE' on\n"
      "stderr and exits 2. The language is described in docs/language.md.\n",
      &print_check_options,
      &run_check};
}

}  // namespace ipem::apps

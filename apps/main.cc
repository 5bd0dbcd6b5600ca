// The `ipem` command: global options, then one subcommand from the table.

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <exception>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "apps/command.h"

namespace ipem::apps {
namespace {

int run_help(const std::vector<std::string>& args, CommandIo io);

// Every command of `ipem`; adding one is one line here plus its factory.
const std::vector<Command>& command_table() {
  static const std::vector<Command> table = {
      check_command(),
      conformance_command(),
      demo_command(),
      plan_command(),
      plugins_command(),
      replay_command(),
      run_command(),
      validate_command(),
      Command{"help", "List the commands, or show the help of one", "ipem help [COMMAND]",
              "Without argument, lists the commands; with one, prints its usage and help.\n",
              &run_help},
  };
  return table;
}

const Command* find_command(std::string_view name) {
  for (const Command& c : command_table())
    if (c.name == name) return &c;
  return nullptr;
}

constexpr std::array<std::string_view, 7> kLogLevels{"trace", "debug",    "info", "warn",
                                                     "error", "critical", "off"};

void print_overview(std::ostream& out) {
  out << "ipem " << IPEM_VERSION << ": integrated planning, execution and monitoring\n\n"
      << "Usage: ipem [--log-level LEVEL] COMMAND [ARGS...]\n\nCommands:\n";
  std::size_t width = 0;
  for (const Command& c : command_table()) width = std::max(width, c.name.size());
  for (const Command& c : command_table())
    out << "  " << c.name << std::string(width - c.name.size() + 2, ' ') << c.summary << "\n";
  out << "\nGlobal options:\n"
      << "  --log-level LEVEL  log to stderr at LEVEL: trace, debug, info, warn (default),\n"
      << "                     error, critical or off\n"
      << "  --help, -h         show this list\n"
      << "  --version          print the version\n"
      << "\nRun 'ipem help COMMAND' or 'ipem COMMAND --help' for one command.\n";
}

void print_command_help(std::ostream& out, const Command& c) {
  out << "Usage: " << c.usage << "\n\n" << c.summary << ".\n\n" << c.help;
}

int run_help(const std::vector<std::string>& args, CommandIo io) {
  if (args.empty()) {
    print_overview(io.out);
    return kExitOk;
  }
  if (args.size() > 1) throw UsageError("expected at most one COMMAND");
  const Command* c = find_command(args[0]);
  if (c == nullptr) throw UsageError("unknown command '" + args[0] + "'");
  print_command_help(io.out, *c);
  return kExitOk;
}

int usage_error(std::ostream& err, const std::string& message, const Command* command) {
  err << "ipem: " << message << "\n";
  if (command != nullptr) {
    err << "Usage: " << command->usage << "\n"
        << "Run 'ipem " << command->name << " --help' for more.\n";
  } else {
    err << "Usage: ipem [--log-level LEVEL] COMMAND [ARGS...]\n"
        << "Run 'ipem --help' for the list of commands.\n";
  }
  return kExitBadInput;
}

void set_up_logging(const std::string& level) {
  auto logger = spdlog::get("ipem");
  if (!logger) logger = spdlog::stderr_logger_mt("ipem");
  logger->set_pattern("ipem: [%l] %v");
  logger->set_level(spdlog::level::from_str(level));
}

int run(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  // Global options may stand anywhere; take them out first.
  std::string log_level = "warn";
  for (std::size_t i = 0; i < args.size();) {
    std::optional<std::string> value;
    std::size_t taken = 1;
    if (args[i] == "--log-level") {
      if (i + 1 >= args.size()) return usage_error(std::cerr, "--log-level needs a LEVEL", nullptr);
      value = args[i + 1];
      taken = 2;
    } else if (args[i].rfind("--log-level=", 0) == 0) {
      value = args[i].substr(12);
    }
    if (!value) {
      ++i;
      continue;
    }
    if (std::find(kLogLevels.begin(), kLogLevels.end(), *value) == kLogLevels.end())
      return usage_error(std::cerr, "unknown log level '" + *value + "'", nullptr);
    log_level = *value;
    args.erase(args.begin() + static_cast<std::ptrdiff_t>(i),
               args.begin() + static_cast<std::ptrdiff_t>(i + taken));
  }
  set_up_logging(log_level);

  CommandIo io{std::cout, std::cerr};
  if (args.empty()) return usage_error(std::cerr, "no command given", nullptr);
  if (args[0] == "--help" || args[0] == "-h") {
    print_overview(std::cout);
    return kExitOk;
  }
  if (args[0] == "--version") {
    std::cout << "ipem " << IPEM_VERSION << "\n";
    return kExitOk;
  }
  const Command* command = find_command(args[0]);
  if (command == nullptr)
    return usage_error(std::cerr, "unknown command '" + args[0] + "'", nullptr);
  std::vector<std::string> rest(args.begin() + 1, args.end());
  if (std::find_if(rest.begin(), rest.end(),
                   [](const std::string& a) { return a == "--help" || a == "-h"; }) != rest.end()) {
    print_command_help(std::cout, *command);
    return kExitOk;
  }
  spdlog::get("ipem")->debug("running '{}'", command->name);
  try {
    return command->run(rest, io);
  } catch (const UsageError& e) {
    return usage_error(std::cerr, std::string(command->name) + ": " + e.what(), command);
  }
}

}  // namespace
}  // namespace ipem::apps

int main(int argc, char** argv) {
  try {
    return ipem::apps::run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "ipem: internal error: " << e.what() << "\n";
    return ipem::apps::kExitInternalError;
  }
}

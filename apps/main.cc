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

#include "apps/arguments.h"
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
              nullptr, &run_help},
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

struct GlobalOptions {
  std::string log_level = "warn";
  bool help = false;
  bool version = false;
};

// The options of `ipem` itself, which may stand anywhere on the line.
po::options_description global_options(GlobalOptions& global) {
  std::string levels;
  for (std::size_t i = 0; i < kLogLevels.size(); ++i)
    levels += std::string(i == 0                       ? ""
                          : i + 1 == kLogLevels.size() ? " or "
                                                       : ", ") +
              std::string(kLogLevels[i]);
  po::options_description options("Global options");
  options.add_options()  //
      ("log-level",
       text("LEVEL",
            [&global, levels](const std::string& level) {
              if (std::find(kLogLevels.begin(), kLogLevels.end(), level) == kLogLevels.end())
                throw BadValue("takes " + levels + ", not '" + level + "'");
              global.log_level = level;
            })
           ->default_value(global.log_level),
       ("log to stderr at LEVEL: " + levels).c_str())                                    //
      ("help,h", flag(global.help), "show this list, or the help of the COMMAND given")  //
      ("version", flag(global.version), "print the version");
  return options;
}

void print_overview(std::ostream& out) {
  out << "ipem " << IPEM_VERSION << ": integrated planning, execution and monitoring\n\n"
      << "Usage: ipem [--log-level LEVEL] COMMAND [ARGS...]\n\nCommands:\n";
  std::size_t width = 0;
  for (const Command& c : command_table()) width = std::max(width, c.name.size());
  for (const Command& c : command_table())
    out << "  " << c.name << std::string(width - c.name.size() + 2, ' ') << c.summary << "\n";
  GlobalOptions unused;
  out << "\n";
  print_options(out, global_options(unused));
  out << "\nRun 'ipem help COMMAND' or 'ipem COMMAND --help' for one command.\n";
}

void print_command_help(std::ostream& out, const Command& c) {
  out << "Usage: " << c.usage << "\n\n" << c.summary << ".\n\n" << c.description;
  if (c.print_options != nullptr) {
    out << "\n";
    c.print_options(out);
  }
}

int run_help(const std::vector<std::string>& args, CommandIo io) {
  std::vector<std::string> names;
  parse_command_line(args, po::options_description(),
                     [&names](const std::string& name) { names.push_back(name); });
  if (names.empty()) {
    print_overview(io.out);
    return kExitOk;
  }
  if (names.size() > 1) throw UsageError("expected at most one COMMAND");
  const Command* c = find_command(names[0]);
  if (c == nullptr) throw UsageError("unknown command '" + names[0] + "'");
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
  GlobalOptions global;
  std::vector<std::string> args;
  try {
    args = take_options(std::vector<std::string>(argv + 1, argv + argc), global_options(global));
  } catch (const UsageError& e) {
    return usage_error(std::cerr, e.what(), nullptr);
  }
  set_up_logging(global.log_level);

  CommandIo io{std::cout, std::cerr};
  const Command* command = nullptr;
  if (!args.empty()) {
    command = find_command(args[0]);
    if (command == nullptr)
      return usage_error(std::cerr, "unknown command '" + args[0] + "'", nullptr);
  }
  if (global.help) {
    if (command == nullptr)
      print_overview(std::cout);
    else
      print_command_help(std::cout, *command);
    return kExitOk;
  }
  if (global.version) {
    std::cout << "ipem " << IPEM_VERSION << "\n";
    return kExitOk;
  }
  if (command == nullptr) return usage_error(std::cerr, "no command given", nullptr);
  const std::vector<std::string> rest(args.begin() + 1, args.end());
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

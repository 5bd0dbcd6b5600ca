#pragma once
// The subcommands of `ipem`. Each command describes itself (name, one-line
// summary, usage, description, and its options as it declares them for
// parsing, apps/arguments.h) next to its code; main.cc keeps the one table
// of commands, and `ipem --help` / `ipem CMD --help` are generated from it.

#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace ipem::apps {

// Exit codes of every command (docs/language.md lists them).
inline constexpr int kExitOk = 0;
inline constexpr int kExitInternalError = 1;  // an unexpected failure of ipem itself
inline constexpr int kExitBadInput = 2;       // wrong usage, or input refused

// Where a command writes: stdout for results, stderr for diagnostics.
struct CommandIo {
  std::ostream& out;
  std::ostream& err;
};

// Thrown by a command whose arguments are wrong; main prints the message
// and the command's usage on stderr and exits with kExitBadInput.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A subcommand's self-description and entry point; `ipem --help` lists these.
struct Command {
  std::string_view name;
  std::string_view summary;      // one line, for the list of commands
  std::string_view usage;        // e.g. "ipem check DOMAIN [PROBLEM] [options]"
  std::string_view description;  // what it does, several lines
  // Prints the options the command parses, from their declaration (null:
  // it takes none).
  void (*print_options)(std::ostream& out);
  // Runs with the arguments after the command name (global options and
  // --help already removed); returns the exit code.
  int (*run)(const std::vector<std::string>& args, CommandIo io);
};

// The commands, one factory each (check_command.cc, ...).
Command check_command();
Command conformance_command();
Command demo_command();
Command plan_command();
Command replay_command();
Command run_command();
Command plugins_command();
Command validate_command();

}  // namespace ipem::apps

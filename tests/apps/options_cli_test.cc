// The command line of every `ipem` command, end to end: `--help` lists the
// options each command declares, and the parser takes exactly what the help
// lists (both come from one declaration per option, apps/arguments.h);
// unknown options, missing values, values out of range and values given
// to a flag are usage errors (exit 2) that name the option.

#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/run_ipem.h"

namespace {

namespace fs = std::filesystem;

using Result = ipem::test_support::CommandRun;

Result ipem(const std::vector<std::string>& args) {
  return ipem::test_support::run_ipem(args, {{"IPEM_PLUGIN_PATH", ""}});
}

std::string example(const std::string& relative) {
  return (fs::path(IPEM_SOURCE_DIR) / "examples" / "domains" / relative).string();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The usage error of `command`: the message, then its usage line.
void expect_usage_error(const Result& r, const std::string& command, const std::string& message) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_TRUE(r.err.starts_with("ipem: " + command + ": " + message + "\nUsage: ipem " + command))
      << r.err;
}

struct CommandOptions {
  std::string command;
  // As the help lists them: "--name VALUE" or "--name" for a flag.
  std::vector<std::string> options;
};

const std::vector<CommandOptions>& expected_options() {
  static const std::vector<std::string> reading{"--strict", "--allow-domain-mismatch"};
  static const std::vector<std::string> planning{"--strategy NAME (=best-first)",
                                                 "--strategy-option K=V",
                                                 "--ks-option SOURCE.K=V",
                                                 "--knowledge-sources A,B",
                                                 "--threads N (=2)",
                                                 "--time-limit SECONDS",
                                                 "--step-limit N",
                                                 "--memory-limit MIB",
                                                 "--on-plugin-failure P (=stop)",
                                                 "--plugins DIR"};
  static const std::vector<std::string> running{"--effectors N",
                                                "--seed N",
                                                "--policy P (=afresh)",
                                                "--repair-cycles N",
                                                "--cycle-time T",
                                                "--horizon T",
                                                "--world \"PROGRAM ARGS\"",
                                                "--world-timeout T (=10)",
                                                "--realtime",
                                                "--speed X (=1)",
                                                "--trace FILE",
                                                "--dot DIR",
                                                "--interactive",
                                                "-q [ --quiet ]"};
  static const std::vector<CommandOptions> all = [] {
    auto join = [](std::vector<std::vector<std::string>> parts) {
      std::vector<std::string> out;
      for (const auto& part : parts) out.insert(out.end(), part.begin(), part.end());
      return out;
    };
    return std::vector<CommandOptions>{
        {"check", reading},
        {"plan", join({{"-o [ --output ] FILE"}, planning, reading})},
        {"validate", join({{"--case-sensitive", "-v [ --verbose ]"}, reading})},
        {"run", join({running, planning, reading})},
        {"demo", join({running, planning, reading})},
        {"plugins", {"--plugins DIR"}},
        {"conformance",
         {"--domain D", "--problem P", "--no-project-domains", "--plugins DIR",
          "--threads N,M (=1,2)", "--detect-budget MS (=1000)", "--run-cycles N (=1000)",
          "--run-time MS (=1000)"}},
        {"replay", {}},
        {"help", {}},
    };
  }();
  return all;
}

// The option lines of a command's help: Boost's layout puts every option
// at column 2, and the wrapped help further right.
std::vector<std::string> option_lines(const std::string& help) {
  std::vector<std::string> out;
  for (const std::string& line : lines_of(help))
    if (line.starts_with("  -")) out.push_back(line);
  return out;
}

// "--name" of an option line ("  -o [ --output ] FILE ..." gives "--output").
std::string long_name(const std::string& line) {
  const std::size_t start = line.find("--");
  const std::size_t end = line.find_first_of(" ]", start);
  return line.substr(start, end - start);
}

TEST(OptionsCli, EveryCommandsHelpListsItsOptions) {
  for (const CommandOptions& expected : expected_options()) {
    SCOPED_TRACE(expected.command);
    for (const auto& args : std::vector<std::vector<std::string>>{{expected.command, "--help"},
                                                                  {"help", expected.command}}) {
      const Result r = ipem(args);
      EXPECT_EQ(r.exit_code, 0) << r.err;
      EXPECT_EQ(r.err, "");
      EXPECT_TRUE(r.out.starts_with("Usage: ipem " + expected.command)) << r.out;
      for (const std::string& option : expected.options)
        EXPECT_NE(r.out.find("\n  " + option + " "), std::string::npos) << option << "\n" << r.out;
      // Nothing else: each option once, none the list does not know.
      EXPECT_EQ(option_lines(r.out).size(), expected.options.size()) << r.out;
      for (const std::string& line : lines_of(r.out))
        EXPECT_EQ(line.find_last_not_of(' ') + 1, line.size()) << "trailing blanks: " << line;
    }
  }
}

// What the help lists is what the parser takes, with the arity the help
// shows: an option that takes a value says so when it has none; a flag,
// followed by nothing, leaves the unknown option before it to be refused.
TEST(OptionsCli, TheParserTakesWhatTheHelpLists) {
  for (const CommandOptions& expected : expected_options()) {
    SCOPED_TRACE(expected.command);
    const Result help = ipem({expected.command, "--help"});
    for (const std::string& line : option_lines(help.out)) {
      const std::string name = long_name(line);
      SCOPED_TRACE(name);
      // Value names are capitals (or quoted); help texts start lower case.
      std::size_t after = line.find(name) + name.size();
      if (line.compare(after, 2, " ]") == 0) after += 2;  // "-o [ --output ] FILE"
      ++after;
      const bool takes_value =
          std::isupper(static_cast<unsigned char>(line[after])) || line[after] == '"';
      const Result r = ipem({expected.command, "--no-such-option", name});
      EXPECT_EQ(r.exit_code, 2) << r.err;
      EXPECT_EQ(r.err.find("unknown option '" + name), std::string::npos) << r.err;
      if (takes_value)
        EXPECT_TRUE(r.err.starts_with("ipem: " + expected.command + ": " + name + " needs a "))
            << r.err;
      else
        EXPECT_TRUE(
            r.err.starts_with("ipem: " + expected.command + ": unknown option '--no-such-option'"))
            << r.err;
    }
  }
}

TEST(OptionsCli, AnUnknownOptionIsNamedAsWritten) {
  for (const CommandOptions& expected : expected_options()) {
    SCOPED_TRACE(expected.command);
    expect_usage_error(ipem({expected.command, "--no-such-option"}), expected.command,
                       "unknown option '--no-such-option'");
    expect_usage_error(ipem({expected.command, "--no-such-option=3"}), expected.command,
                       "unknown option '--no-such-option=3'");
    expect_usage_error(ipem({expected.command, "-Z"}), expected.command, "unknown option '-Z'");
  }
  // No abbreviations: "--strat" is not "--strategy".
  expect_usage_error(ipem({"plan", "--strat", "ipem", "d", "p"}), "plan",
                     "unknown option '--strat'");
  // The files are no option, even under the name the parser gives them.
  expect_usage_error(ipem({"check", "--operand", example("blocks/domain.pddl")}), "check",
                     "unknown option '--operand'");
}

TEST(OptionsCli, AMissingValueNamesTheOption) {
  const std::string domain = example("blocks/domain.pddl");
  const std::string problem = example("blocks/sussman.pddl");
  expect_usage_error(ipem({"plan", domain, problem, "--threads"}), "plan",
                     "--threads needs a value");
  expect_usage_error(ipem({"plan", domain, problem, "--time-limit="}), "plan",
                     "--time-limit needs a value");
  expect_usage_error(ipem({"plan", domain, problem, "-o"}), "plan", "--output needs a FILE");
  expect_usage_error(ipem({"run", "x.scenario", "--trace"}), "run", "--trace needs a FILE");
  expect_usage_error(ipem({"demo", "--world="}), "demo", "--world needs a value");
  expect_usage_error(ipem({"conformance", "--plugins"}), "conformance", "--plugins needs a DIR");
  // The global options are taken out first, and say so without a command.
  const Result r = ipem({"check", domain, "--log-level"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.err.starts_with("ipem: --log-level needs a value\nUsage: ipem [--log-level LEVEL]"))
      << r.err;
}

TEST(OptionsCli, AValueOutOfRangeNamesTheOptionAndTheRange) {
  const std::string domain = example("blocks/domain.pddl");
  const std::string problem = example("blocks/sussman.pddl");
  expect_usage_error(ipem({"plan", domain, problem, "--memory-limit", "0.5"}), "plan",
                     "--memory-limit needs a number from 1 to 1099511627776, not '0.5'");
  expect_usage_error(ipem({"plan", domain, problem, "--step-limit=ten"}), "plan",
                     "--step-limit needs a whole number from 0 to 18446744073709551615, not 'ten'");
  expect_usage_error(ipem({"demo", "--effectors", "1000001"}), "demo",
                     "--effectors needs a whole number from 1 to 1000000, not '1000001'");
  expect_usage_error(ipem({"demo", "--speed", "0"}), "demo",
                     "--speed needs a number of at least 1e-06, not '0'");
  expect_usage_error(ipem({"demo", "--world-timeout", "nan", "--world", "true"}), "demo",
                     "--world-timeout needs a number of at least 0.001, not 'nan'");
  expect_usage_error(ipem({"conformance", "--detect-budget", "0"}), "conformance",
                     "--detect-budget wants a positive integer, not '0'");
  expect_usage_error(ipem({"conformance", "--threads", ""}), "conformance",
                     "--threads needs a list like 1,2");
  const Result r = ipem({"--log-level", "loud", "check", domain});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(
      r.err.starts_with("ipem: --log-level takes trace, debug, info, warn, error, "
                        "critical or off, not 'loud'\n"))
      << r.err;
}

TEST(OptionsCli, AFlagTakesNoValue) {
  expect_usage_error(ipem({"check", "--strict=yes", example("blocks/domain.pddl")}), "check",
                     "--strict takes no value");
  expect_usage_error(ipem({"validate", "--verbose=1", "d", "p", "plan"}), "validate",
                     "--verbose takes no value");
  expect_usage_error(ipem({"conformance", "--no-project-domains=true", "x.so"}), "conformance",
                     "--no-project-domains takes no value");
}

// Global options may stand anywhere before a "--"; after it every word is
// the command's.
TEST(OptionsCli, GlobalOptionsStandAnywhereBeforeTheEndOfOptions) {
  const std::string domain = example("blocks/domain.pddl");
  Result r = ipem({"check", domain, "--log-level=debug"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("ipem: [debug] reading domain " + domain), std::string::npos) << r.err;
  r = ipem({"check", "--", domain, "--log-level=debug"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--log-level=debug: error: cannot read file"), std::string::npos) << r.err;
}

}  // namespace

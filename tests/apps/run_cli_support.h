#pragma once
// Helpers of the end-to-end tests of `ipem run`, `ipem demo` and `ipem
// replay`: running the built binary hermetically (optionally with text on
// stdin, for --interactive), naming the example scenarios, and reading the
// JSON-lines traces it writes.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/run_ipem.h"

namespace ipem::run_cli_test {

namespace fs = std::filesystem;
using nlohmann::json;
using Result = test_support::CommandRun;

// A path no other test process uses (ctest runs tests in parallel).
inline std::string temp_path(const std::string& name) {
  static std::atomic<int> count{0};
  return (fs::path(::testing::TempDir()) /
          ("run_cli_" + std::to_string(::getpid()) + "_" + std::to_string(++count) + "_" + name))
      .string();
}

// `ipem ARGS...` seeing only the build's plugins (a plugin folder in the
// environment would add knowledge sources to every run). With `input`, it
// is what the command reads on stdin; without, stdin is empty, so a run
// never waits for a person.
inline Result ipem(const std::vector<std::string>& args, const std::string& input = "") {
  const std::string in = temp_path("stdin");
  const std::string out = temp_path("stdout");
  const std::string err = temp_path("stderr");
  std::ofstream(in) << input;
  std::string command = "IPEM_PLUGIN_PATH= " + test_support::shell_quoted(IPEM_BINARY);
  for (const std::string& arg : args) command += " " + test_support::shell_quoted(arg);
  command += " <" + test_support::shell_quoted(in) + " >" + test_support::shell_quoted(out) +
             " 2>" + test_support::shell_quoted(err);
  const int status = std::system(command.c_str());
  Result run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = test_support::read_whole_file(out);
  run.err = test_support::read_whole_file(err);
  fs::remove(in);
  fs::remove(out);
  fs::remove(err);
  return run;
}

inline std::string scenario(const std::string& relative) {
  return (fs::path(IPEM_SOURCE_DIR) / "examples" / "scenarios" / relative).string();
}

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

inline bool contains(const std::string& text, const std::string& what) {
  return text.find(what) != std::string::npos;
}

// The `outcome: ...` line of stderr, without its prefix; empty when missing.
inline std::string outcome_line(const std::string& err) {
  for (const std::string& line : lines_of(err))
    if (line.starts_with("outcome: ")) return line.substr(9);
  return "";
}

// Every line of a trace file parsed; a line that is not JSON fails the test
// and becomes a discarded value.
inline std::vector<json> read_trace(const std::string& file) {
  std::vector<json> lines;
  std::size_t number = 0;
  for (const std::string& line : lines_of(test_support::read_whole_file(file))) {
    ++number;
    json value = json::parse(line, nullptr, false);
    EXPECT_FALSE(value.is_discarded()) << file << ":" << number << ": not JSON: " << line;
    lines.push_back(std::move(value));
  }
  return lines;
}

inline void write_lines(const std::string& file, const std::vector<json>& lines) {
  std::ofstream out(file);
  for (const json& line : lines) out << line.dump() << "\n";
}

}  // namespace ipem::run_cli_test

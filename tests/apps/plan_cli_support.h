#pragma once
// Helpers of the end-to-end tests of `ipem plan`: running it hermetically,
// naming the example files, reading its statistics and its plans.

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/run_ipem.h"

namespace ipem::plan_cli_test {

namespace fs = std::filesystem;

using Result = test_support::CommandRun;

// A plugin folder in the environment would add knowledge sources to every
// run; the tests see only the build's plugins and what they pass with
// --plugins.
inline Result ipem(const std::vector<std::string>& args) {
  return test_support::run_ipem(args, {{"IPEM_PLUGIN_PATH", ""}});
}

inline std::string example(const std::string& relative) {
  return (fs::path(IPEM_SOURCE_DIR) / "examples" / "domains" / relative).string();
}

// A path no other test process uses (ctest runs tests in parallel).
inline std::string temp_path(const std::string& name) {
  static std::atomic<int> count{0};
  return (fs::path(::testing::TempDir()) /
          ("plan_cli_" + std::to_string(::getpid()) + "_" + std::to_string(++count) + "_" + name))
      .string();
}

inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The `key: value` statistics lines of stderr, in order; the lines of the
// command's own messages ("ipem plan: ...", "ipem: [warning] ...") are not
// statistics.
inline std::vector<std::string> statistics_lines(const std::string& err) {
  std::vector<std::string> out;
  for (const std::string& line : lines_of(err))
    if (!line.starts_with("ipem") && line.find(": ") != std::string::npos) out.push_back(line);
  return out;
}

// The statistics that do not depend on the machine: all but the time and
// the memory.
inline std::vector<std::string> search_statistics(const std::string& err) {
  std::vector<std::string> out;
  for (const std::string& line : statistics_lines(err))
    if (!line.starts_with("time: ") && !line.starts_with("peak memory: ")) out.push_back(line);
  return out;
}

// The value of statistic `key`, or nullopt when the line is missing.
inline std::optional<std::string> statistic(const std::string& err, const std::string& key) {
  for (const std::string& line : statistics_lines(err))
    if (line.starts_with(key + ": ")) return line.substr(key.size() + 2);
  return std::nullopt;
}

// The statistic as a count; -1 when it is missing or not a number.
inline long long count_statistic(const std::string& err, const std::string& key) {
  const std::optional<std::string> value = statistic(err, key);
  if (!value || value->empty() || value->find_first_not_of("0123456789") != std::string::npos)
    return -1;
  return std::stoll(*value);
}

// The number of primitive steps of a plan in the IPC format: `(action ...)`
// lines of a PDDL plan, `ID action ...` lines between `==>` and `root` of a
// hierarchical one.
inline std::size_t action_count(const std::string& plan) {
  std::size_t count = 0;
  bool hierarchical = false;
  for (const std::string& line : lines_of(plan)) {
    if (line == "==>") {
      hierarchical = true;
      continue;
    }
    if (hierarchical && line.starts_with("root")) break;
    if (hierarchical ? !line.empty() : line.starts_with("(")) ++count;
  }
  return count;
}

inline std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t count = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1))
    ++count;
  return count;
}

}  // namespace ipem::plan_cli_test

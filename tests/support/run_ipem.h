#pragma once
// Runs the built `ipem` binary (IPEM_BINARY, defined for every test by
// ipem_add_test) the way a user would, capturing exit code, stdout and
// stderr. Shared by every end-to-end test of the command.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace ipem::test_support {

struct CommandRun {
  int exit_code = -1;  // -1 when the process did not exit normally
  std::string out;
  std::string err;
};

inline std::string read_whole_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// One shell word, whatever `text` holds.
inline std::string shell_quoted(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  quoted += '\'';
  return quoted;
}

// `program ARGS...` with `environment` (NAME, value) pairs set for that
// run. ctest runs tests in parallel processes: every run writes files of
// its own.
inline CommandRun run_program(
    const std::string& program, const std::vector<std::string>& args,
    const std::vector<std::pair<std::string, std::string>>& environment = {}) {
  static std::atomic<int> runs{0};
  const std::string stem = "ipem_run_" + std::to_string(::getpid()) + "_" + std::to_string(++runs);
  const std::filesystem::path dir = ::testing::TempDir();
  const std::filesystem::path out = dir / (stem + ".out");
  const std::filesystem::path err = dir / (stem + ".err");
  std::string command;
  for (const auto& [name, value] : environment) command += name + "=" + shell_quoted(value) + " ";
  command += shell_quoted(program);
  for (const std::string& arg : args) command += " " + shell_quoted(arg);
  command += " >" + shell_quoted(out.string()) + " 2>" + shell_quoted(err.string());
  const int status = std::system(command.c_str());
  CommandRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = read_whole_file(out);
  run.err = read_whole_file(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return run;
}

#if defined(IPEM_BINARY)
// `ipem ARGS...`, the build's binary.
inline CommandRun run_ipem(
    const std::vector<std::string>& args,
    const std::vector<std::pair<std::string, std::string>>& environment = {}) {
  return run_program(IPEM_BINARY, args, environment);
}
#endif

}  // namespace ipem::test_support

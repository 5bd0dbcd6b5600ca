// End-to-end tests of `ipem run --world` when the world program misbehaves
// in the middle of a run (tests/sim/misbehaving_world.cc, striking at its
// 28th advance, after both of Figure 1's moves have started): it dies, it
// hangs, it writes garbage, it floods its output, it forks a helper and
// hangs. Each time the run ends cleanly: exit 1 with the reason, the trace
// written up to that moment and ending with its result, `ipem replay`
// reading it and finding the same events, and no process of the world left
// in the process table.

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/apps/run_cli_support.h"

namespace ipem::run_cli_test {
namespace {

// The live processes whose command line contains `tag`, as "PID: COMMAND".
// Zombies do not count: they are dead, waiting for a parent to reap them.
std::vector<std::string> processes_tagged(const std::string& tag) {
  std::vector<std::string> found;
  for (const fs::directory_entry& entry : fs::directory_iterator("/proc")) {
    const std::string pid = entry.path().filename().string();
    if (pid.empty() || !std::isdigit(static_cast<unsigned char>(pid[0]))) continue;
    std::string command = test_support::read_whole_file(entry.path() / "cmdline");
    if (command.find(tag) == std::string::npos) continue;
    const std::string stat = test_support::read_whole_file(entry.path() / "stat");
    const std::size_t close = stat.rfind(')');
    if (close == std::string::npos || close + 2 >= stat.size() || stat[close + 2] == 'Z') continue;
    for (char& c : command)
      if (c == '\0') c = ' ';
    found.push_back(pid + ": " + command);
  }
  return found;
}

// A tag no other run uses: ctest runs tests in parallel.
std::string unique_tag(const std::string& mode) {
  static std::atomic<int> count{0};
  return "--tag=ipem-run-world-failure-" + std::to_string(::getpid()) + "-" +
         std::to_string(++count) + "-" + mode.substr(0, mode.find('@'));
}

struct Misbehaviour {
  std::string mode;
  std::string reason;   // what the run's error must say
  std::string timeout;  // --world-timeout
};

class RunWorldFailure : public ::testing::TestWithParam<Misbehaviour> {};

TEST_P(RunWorldFailure, TheRunEndsCleanlyWithItsReasonAndItsTrace) {
  const Misbehaviour& m = GetParam();
  const std::string tag = unique_tag(m.mode);
  const std::string figure1 = std::string(IPEM_SOURCE_DIR) + "/examples/domains/figure1/";
  const std::string world = std::string(IPEM_MISBEHAVING_WORLD) + " " + m.mode + " " + tag + " " +
                            figure1 + "domain.pddl " + figure1 + "problem.pddl";
  const std::string trace_file = temp_path("world-failure.jsonl");
  const Result r = ipem({"run", scenario("figure1.scenario"), "-q", "--world", world,
                         "--world-timeout", m.timeout, "--trace", trace_file});

  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "ipem run: the world failed: " + std::string(IPEM_MISBEHAVING_WORLD) +
                                  ": " + m.reason))
      << r.err;
  EXPECT_TRUE(outcome_line(r.err).starts_with("world failed (")) << r.err;
  EXPECT_FALSE(contains(r.err, "internal error")) << r.err;
  const std::vector<std::string> left = processes_tagged(tag);
  std::string listing;
  for (const std::string& process : left) listing += "\n  " + process;
  EXPECT_TRUE(left.empty()) << "left behind:" << listing;
  for (const std::string& process : left) ::kill(std::stoi(process), SIGKILL);

  // The trace: the header, the run up to the failure, its end and result.
  const std::vector<json> trace = read_trace(trace_file);
  ASSERT_GE(trace.size(), 3u);
  EXPECT_EQ(trace.front().value("type", ""), "run");
  std::size_t started = 0;
  for (const json& line : trace) started += line.value("type", "") == "started" ? 1 : 0;
  EXPECT_GE(started, 2u) << "the world should fail in the middle of the run";
  const json& done = trace[trace.size() - 2];
  EXPECT_EQ(done.value("type", ""), "done");
  EXPECT_TRUE(contains(done.value("text", ""), m.reason)) << done.dump();
  EXPECT_EQ(trace.back().value("type", ""), "result");
  EXPECT_EQ(trace.back().value("outcome", ""), "world failed");

  // Replay runs the same world again, which fails the same way.
  const Result replay = ipem({"replay", trace_file});
  EXPECT_EQ(replay.exit_code, 0) << replay.out << replay.err;
  EXPECT_TRUE(contains(replay.out, "replay: the same")) << replay.out;
  const std::vector<std::string> left_by_replay = processes_tagged(tag);
  EXPECT_TRUE(left_by_replay.empty()) << "the replay left " << left_by_replay.size();
  for (const std::string& process : left_by_replay) ::kill(std::stoi(process), SIGKILL);
  fs::remove(trace_file);
}

// The hangs wait for --world-timeout (3 s of silence); the others are ended
// by the world's own doing, with a time-out long enough never to decide.
INSTANTIATE_TEST_SUITE_P(
    Misbehaviours, RunWorldFailure,
    ::testing::Values(
        Misbehaviour{"die-mid-advance@28", "exited with status 4 while waiting for the advance",
                     "60"},
        Misbehaviour{"hang-on-advance@28", "no answer to the advance until 2.2 within 3 s", "3"},
        Misbehaviour{"garbage-on-advance@28",
                     "babbles: more than 100 unusable lines while waiting for the advance", "60"},
        Misbehaviour{"flood-on-advance@28",
                     "flooded its output: more than 100000 lines while waiting for the advance",
                     "60"},
        Misbehaviour{"fork-and-hang@28", "no answer to the advance until 2.2 within 3 s", "3"}),
    [](const ::testing::TestParamInfo<Misbehaviour>& info) {
      std::string name = info.param.mode.substr(0, info.param.mode.find('@'));
      for (char& c : name)
        if (c == '-') c = '_';
      return name;
    });

// --world-timeout is the world program's: refused without one, and it must
// be a positive number of seconds.
TEST(RunWorldFailureOptions, WorldTimeoutNeedsAWorldAndAPositiveNumber) {
  Result r = ipem({"run", scenario("figure1.scenario"), "--world-timeout", "3"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "--world-timeout is for a world program; give one with --world"))
      << r.err;
  r = ipem({"run", scenario("figure1.scenario"), "--world", "true", "--world-timeout", "0"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "--world-timeout")) << r.err;
}

}  // namespace
}  // namespace ipem::run_cli_test

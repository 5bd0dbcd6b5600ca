// The process effector against worlds that talk too much or leave helpers
// behind: a world that writes more unusable lines than its limit while one
// answer is awaited babbles, one that writes more lines of any kind floods
// its output; both fail the effector, and a flood's answer is dropped. The
// warnings kept stay bounded. Ending the world ends its process group, so
// a helper it forked goes with it.

#include <gtest/gtest.h>
#include <sys/types.h>

#include <cctype>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "process_effector_test_support.h"
#include "sim/process_effector.h"
#include "sim/simulator.h"

namespace ipem::sim {
namespace {

using namespace ipem::sim::testing;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The live (not zombie) processes of process group `group`.
int live_processes_in_group(pid_t group) {
  int live = 0;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || !std::isdigit(static_cast<unsigned char>(name[0]))) continue;
    std::ifstream in(entry.path() / "stat");
    std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream fields(stat.substr(close + 2));
    char state = 0;
    long parent = 0, pgrp = 0;
    fields >> state >> parent >> pgrp;
    if (pgrp == group && state != 'Z') ++live;
  }
  return live;
}

class ProcessEffectorBabbleTest : public Figure1Test {
 protected:
  std::vector<Observation> expected() {
    Simulator simulator(task_, {});
    simulator.start(move("a", "b", "c"));
    return simulator.advance_until(1.0);
  }
};

TEST_F(ProcessEffectorBabbleTest, AWorldThatWritesGarbageFailsAtItsLimit) {
  ProcessEffectorOptions options = test_options();
  options.max_unusable_lines = 10;
  ProcessEffector world(task_, misbehaving_blocks_world("garbage-on-advance"), options);
  ASSERT_TRUE(world.start(move("a", "b", "c")).started());
  // What it reported before the garbage stands.
  EXPECT_EQ(world.advance_until(1.0), expected());
  ASSERT_TRUE(world.failure());
  EXPECT_TRUE(
      contains(*world.failure(),
               "babbles: more than 10 unusable lines while waiting for the advance until 1"))
      << *world.failure();
  EXPECT_EQ(world.warning_count(), 11u);
  EXPECT_EQ(world.pid(), -1);
}

TEST_F(ProcessEffectorBabbleTest, TheWarningsKeptAreBounded) {
  ProcessEffectorOptions options = test_options();
  options.max_unusable_lines = 50;
  options.max_kept_warnings = 5;
  ProcessEffector world(task_, misbehaving_blocks_world("garbage-on-advance"), options);
  ASSERT_TRUE(world.start(move("a", "b", "c")).started());
  world.advance_until(1.0);
  EXPECT_EQ(world.warnings().size(), 5u);
  EXPECT_EQ(world.warning_count(), 51u);
  EXPECT_TRUE(contains(world.warnings().front(), ": not JSON; skipped")) << world.warnings()[0];
}

TEST_F(ProcessEffectorBabbleTest, AFloodingWorldFailsAndItsAnswerIsDropped) {
  ProcessEffectorOptions options = test_options();
  options.max_answer_lines = 1000;
  ProcessEffector world(task_, misbehaving_blocks_world("flood-on-advance"), options);
  ASSERT_TRUE(world.start(move("a", "b", "c")).started());
  EXPECT_TRUE(world.advance_until(1.0).empty());
  ASSERT_TRUE(world.failure());
  EXPECT_TRUE(contains(*world.failure(),
                       "flooded its output: more than 1000 lines while waiting for the advance "
                       "until 1"))
      << *world.failure();
  EXPECT_EQ(world.now(), 0.0);           // none of the flooded answer is believed
  EXPECT_EQ(world.warning_count(), 0u);  // its lines were well-formed
}

TEST_F(ProcessEffectorBabbleTest, AHelperTheWorldForkedEndsWithIt) {
  ProcessEffectorOptions options = test_options();
  options.response_timeout = 0.5;
  ProcessEffector world(task_, misbehaving_blocks_world("fork-and-hang"), options);
  const pid_t group = world.pid();
  ASSERT_TRUE(world.start(move("a", "b", "c")).started());
  EXPECT_EQ(live_processes_in_group(group), 1);  // the world, in a group of its own
  world.advance_until(1.0);
  ASSERT_TRUE(world.failure());
  EXPECT_TRUE(contains(*world.failure(), "no answer to the advance until 1")) << *world.failure();
  // SIGKILL is delivered asynchronously: the helper, which is not our child
  // and cannot be waited for, may still be listed for a moment on a loaded
  // machine. It must be gone soon, not at once.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (live_processes_in_group(group) > 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(live_processes_in_group(group), 0);
}

}  // namespace
}  // namespace ipem::sim

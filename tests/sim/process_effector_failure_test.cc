// The process effector against worlds that break the protocol: malformed and
// oversized lines are skipped with warnings; a world that dies, closes its
// output or hangs fails the effector without losing what it reported; a
// world that cannot be started or greeted throws at construction.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <stdexcept>

#include "process_effector_test_support.h"
#include "sim/process_effector.h"
#include "sim/simulator.h"

namespace ipem::sim {
namespace {

using namespace ipem::sim::testing;
using Strings = std::vector<std::string>;

class ProcessEffectorFailureTest : public Figure1Test {
 protected:
  // What the in-process simulator observes for (move a b c) and an advance
  // to 1: the reference every misbehaving run must still deliver.
  std::vector<Observation> expected() {
    Simulator simulator(task_, {});
    simulator.start(move("a", "b", "c"));
    return simulator.advance_until(1.0);
  }
  static bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
  }
  // After a failure every call answers at once, without the world.
  void expect_failed_for_good(ProcessEffector& world) {
    ASSERT_TRUE(world.failure());
    StartResult refused = world.start(move("u2", "t5", "r1"));
    EXPECT_EQ(refused.status, StartStatus::kNoFreeEffector);
    EXPECT_EQ(refused.message, "the world failed: " + *world.failure());
    EXPECT_FALSE(world.cancel(1));
    EXPECT_TRUE(world.advance_until(world.now() + 1).empty());
    EXPECT_EQ(world.free_effectors(), 0u);
    EXPECT_EQ(world.next_event_time(), std::nullopt);
    EXPECT_EQ(world.pid(), -1);  // killed and reaped already
  }
};

TEST_F(ProcessEffectorFailureTest, MalformedLinesAreSkippedWithAWarningEach) {
  ProcessEffector world(task_, misbehaving_blocks_world("malformed-lines"), test_options());
  ASSERT_TRUE(world.start(move("a", "b", "c")).started());
  EXPECT_EQ(world.advance_until(1.0), expected());
  EXPECT_EQ(world.failure(), std::nullopt);
  const Strings reasons = {
      "not JSON",
      "not a JSON object",
      "no \"type\" string",
      "unknown type \"wibble\"",
      "deleted: no \"fact\" field",
      "added: \"time\" is not a finite number",
      "added: unknown predicate \"levitating\"",
      "added: (on) takes 2 arguments, not 1",
      "added: unknown object \"zz\"",
      "added: time -1 goes backwards",
      "finished: execution 99 is not running",
      "a \"started\" line while waiting for the advance until 1",
  };
  ASSERT_EQ(world.warnings().size(), reasons.size());
  for (std::size_t i = 0; i < reasons.size(); ++i) {
    // Line 1 is the hello, line 2 the start's answer.
    const std::string at =
        std::string(IPEM_MISBEHAVING_WORLD) + ": line " + std::to_string(i + 3) + ": ";
    EXPECT_EQ(world.warnings()[i].rfind(at, 0), 0u) << world.warnings()[i];
    EXPECT_TRUE(contains(world.warnings()[i], reasons[i])) << world.warnings()[i];
  }
  // The run goes on.
  ASSERT_TRUE(world.start(move("u2", "t5", "r1")).started());
  EXPECT_EQ(world.advance_until(2.0).size(), 5u);
}

TEST_F(ProcessEffectorFailureTest, AnOversizedLineIsSkippedWithAWarning) {
  ProcessEffectorOptions options = test_options();
  options.max_line_bytes = 4096;
  ProcessEffector world(task_, misbehaving_blocks_world("oversized-line"), options);
  ASSERT_TRUE(world.start(move("a", "b", "c")).started());
  EXPECT_EQ(world.advance_until(1.0), expected());
  ASSERT_EQ(world.warnings().size(), 1u);
  EXPECT_TRUE(contains(world.warnings()[0], ": line 3: a line of 65536 bytes, over the limit"))
      << world.warnings()[0];
  EXPECT_EQ(world.failure(), std::nullopt);
}

TEST_F(ProcessEffectorFailureTest, AWorldThatExitsFailsTheEffectorWithoutSignals) {
  ProcessEffector world(task_, misbehaving_blocks_world("die-after-start"), test_options());
  StartResult started = world.start(move("a", "b", "c"));
  ASSERT_TRUE(started.started());
  // Wait until it has exited, without reaping it, so that the advance is
  // written to a dead reader: EPIPE, not SIGPIPE's death of this test.
  siginfo_t exited{};
  ASSERT_EQ(waitid(P_PID, static_cast<id_t>(world.pid()), &exited, WEXITED | WNOWAIT), 0);
  EXPECT_TRUE(world.advance_until(1.0).empty());
  ASSERT_TRUE(world.failure());
  EXPECT_TRUE(
      contains(*world.failure(), std::string(IPEM_MISBEHAVING_WORLD) +
                                     ": exited with status 3 before reading the advance until 1"))
      << *world.failure();
  EXPECT_TRUE(contains(*world.failure(), "after line 2 of its output")) << *world.failure();
  expect_failed_for_good(world);
}

TEST_F(ProcessEffectorFailureTest, AWorldDyingMidAdvanceLosesNothingItReported) {
  ProcessEffector world(task_, misbehaving_blocks_world("die-mid-advance"), test_options());
  ASSERT_TRUE(world.start(move("a", "b", "c")).started());
  EXPECT_EQ(world.advance_until(1.0), expected());
  ASSERT_TRUE(world.failure());
  EXPECT_TRUE(
      contains(*world.failure(), "exited with status 4 while waiting for the advance until 1"))
      << *world.failure();
  EXPECT_EQ(world.now(), 1.0);  // where the last report left the clock
  expect_failed_for_good(world);
}

TEST_F(ProcessEffectorFailureTest, AHangingWorldTimesOutAndIsKilled) {
  ProcessEffectorOptions options = test_options();
  options.response_timeout = 0.5;
  ProcessEffector world(task_, misbehaving_blocks_world("hang-on-advance"), options);
  ASSERT_TRUE(world.start(move("a", "b", "c")).started());
  const auto began = std::chrono::steady_clock::now();
  EXPECT_EQ(world.advance_until(1.0), expected());
  const std::chrono::duration<double> waited = std::chrono::steady_clock::now() - began;
  EXPECT_LT(waited.count(), 2.0);
  ASSERT_TRUE(world.failure());
  EXPECT_TRUE(contains(*world.failure(), "no answer to the advance until 1 within 0.5 s"))
      << *world.failure();
  expect_failed_for_good(world);
}

TEST_F(ProcessEffectorFailureTest, AWorldThatClosesItsOutputFailsTheEffector) {
  ProcessEffectorOptions options = test_options();
  options.exit_grace = 0.2;  // it will not exit by itself
  ProcessEffector world(task_, misbehaving_blocks_world("close-stdout"), options);
  ASSERT_TRUE(world.start(move("a", "b", "c")).started());
  EXPECT_TRUE(world.advance_until(1.0).empty());
  ASSERT_TRUE(world.failure());
  EXPECT_TRUE(contains(*world.failure(), "closed its stdout while waiting for the advance"))
      << *world.failure();
  expect_failed_for_good(world);
}

// Message of the std::runtime_error `make` throws, or "" when it does not.
template <class Make>
std::string construction_error(Make make) {
  try {
    make();
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  return "";
}

TEST_F(ProcessEffectorFailureTest, AMissingProgramThrowsNamingTheCommand) {
  std::string error = construction_error([&] {
    ProcessEffector(task_, {"/nonexistent/ipem-world", "x"}, test_options());
  });
  EXPECT_TRUE(contains(error, "cannot start '/nonexistent/ipem-world'")) << error;
  EXPECT_TRUE(contains(error, "No such file")) << error;
  EXPECT_THROW(ProcessEffector(task_, {}, test_options()), std::invalid_argument);
}

TEST_F(ProcessEffectorFailureTest, NoHelloThrowsAfterTheHelloTimeout) {
  ProcessEffectorOptions options = test_options();
  options.hello_timeout = 0.3;
  const auto began = std::chrono::steady_clock::now();
  std::string error = construction_error(
      [&] { ProcessEffector(task_, misbehaving_blocks_world("no-hello"), options); });
  const std::chrono::duration<double> waited = std::chrono::steady_clock::now() - began;
  EXPECT_TRUE(contains(
      error, std::string(IPEM_MISBEHAVING_WORLD) + ": no answer to its hello within 0.3 s"))
      << error;
  EXPECT_LT(waited.count(), 2.0);
}

TEST_F(ProcessEffectorFailureTest, AHelloInAnotherProtocolThrows) {
  std::string error = construction_error(
      [&] { ProcessEffector(task_, misbehaving_blocks_world("bad-hello"), test_options()); });
  EXPECT_TRUE(contains(error, ": line 1: hello: speaks protocol 99; this ipem speaks protocol 1"))
      << error;
}

TEST_F(ProcessEffectorFailureTest, AWorldThatExitsBeforeItsHelloThrows) {
  // ipem-sim-world refuses an unknown option and exits with status 2.
  std::string error = construction_error([&] {
    ProcessEffector(task_, blocks_world({"--wibble", "1"}), test_options());
  });
  EXPECT_TRUE(contains(error, "exited with status 2 while waiting for its hello")) << error;
}

}  // namespace
}  // namespace ipem::sim

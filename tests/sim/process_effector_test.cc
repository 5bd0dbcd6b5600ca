// The process effector against the reference world, ipem-sim-world: the
// handshake, the same observations as the in-process Simulator, refusals,
// cancelling, sensing and the child's end.

#include "sim/process_effector.h"

#include <sys/wait.h>

#include <cerrno>
#include <fstream>
#include <stdexcept>

#include "process_effector_test_support.h"
#include "sim/simulator.h"

namespace ipem::sim {
namespace {

using namespace ipem::sim::testing;
using Strings = std::vector<std::string>;

class ProcessEffectorTest : public Figure1Test {
 protected:
  // A run exercising parallel effectors, a refusal, a failed precondition,
  // a cancel and clock jumps; returns everything the effector answered.
  Strings drive(Effector& effector) {
    Strings transcript;
    auto record = [&](const std::vector<Observation>& observed) {
      for (const std::string& line : show(task_, observed)) transcript.push_back(line);
      observations_.insert(observations_.end(), observed.begin(), observed.end());
      transcript.push_back(show_clock(effector));
    };
    transcript.push_back(show_clock(effector));
    transcript.push_back(show(effector.start(move("a", "b", "c"))));
    transcript.push_back(show(effector.start(move("u2", "t5", "r1"))));
    transcript.push_back(show(effector.start(move("d", "t3", "r2"))));  // both busy
    transcript.push_back(show_clock(effector));
    record(effector.advance_until(1.5));
    record(effector.advance_until(3.0));
    transcript.push_back(show(effector.start(move("c", "t2", "r3"))));  // c is not clear: fails
    transcript.push_back(show(effector.start(move("d", "t3", "r2"))));
    record(effector.advance_until(4.0));
    transcript.push_back(effector.cancel(4) ? "cancelled" : "not running");
    transcript.push_back(effector.cancel(4) ? "cancelled" : "not running");
    record(effector.advance_until(10.0));
    return transcript;
  }
  std::vector<Observation> observations_;
};

TEST_F(ProcessEffectorTest, TheHelloGivesEffectorsTimeoutsAndTheClock) {
  ProcessEffector world(task_, blocks_world({"--effectors", "2", "--duration", "3"}),
                        test_options());
  EXPECT_EQ(world.effector_count(), 2u);
  EXPECT_EQ(world.free_effectors(), 2u);
  EXPECT_EQ(world.timeout(move_), 6.0);
  EXPECT_THROW(world.timeout(99), std::invalid_argument);
  EXPECT_EQ(world.now(), 0.0);
  EXPECT_EQ(world.next_event_time(), std::nullopt);
  EXPECT_EQ(world.failure(), std::nullopt);
  EXPECT_TRUE(world.warnings().empty());
  EXPECT_GT(world.pid(), 0);
}

TEST_F(ProcessEffectorTest, GivesTheSameObservationsAsTheInProcessSimulator) {
  SimulationSettings settings;
  settings.effectors = 2;
  settings.actions[move_].duration = 3.0;
  Simulator simulator(task_, settings);
  Strings expected = drive(simulator);
  std::vector<Observation> expected_observations = std::move(observations_);
  observations_.clear();

  ProcessEffector world(task_, blocks_world({"--effectors", "2", "--duration=3"}), test_options());
  EXPECT_EQ(drive(world), expected);
  EXPECT_EQ(observations_, expected_observations);  // ids, times, facts, reasons
  EXPECT_EQ(world.failure(), std::nullopt);
  EXPECT_TRUE(world.warnings().empty()) << world.warnings().front();
  // The run did what the comment says, so the comparison means something.
  EXPECT_NE(std::find(expected.begin(), expected.end(), "cancelled"), expected.end());
  EXPECT_NE(expected[3].find("refused"), std::string::npos);
  bool precondition_failed = false;
  for (const Observation& o : expected_observations) {
    precondition_failed |=
        o.kind == Observation::Kind::kFailed && o.reason.find("precondition") != std::string::npos;
  }
  EXPECT_TRUE(precondition_failed);
}

TEST_F(ProcessEffectorTest, RefusalsMapToTheirStartStatus) {
  ProcessEffector world(task_, blocks_world(), test_options());
  ASSERT_TRUE(world.start(move("a", "b", "c")).started());
  StartResult busy = world.start(move("u2", "t5", "r1"));
  EXPECT_EQ(busy.status, StartStatus::kNoFreeEffector);
  EXPECT_NE(busy.message.find("busy"), std::string::npos) << busy.message;
  world.advance_until(1.0);
  StartResult unbound = world.start(ground_action(task_, "move", {"u2", "", "r1"}));
  EXPECT_EQ(unbound.status, StartStatus::kBadArguments);
  EXPECT_NE(unbound.message.find("unbound"), std::string::npos) << unbound.message;
  StartResult ill_typed = world.start(move("t1", "b", "c"));  // t1 is a location
  EXPECT_EQ(ill_typed.status, StartStatus::kBadArguments);
  EXPECT_NE(ill_typed.message.find("wrong type"), std::string::npos) << ill_typed.message;
  StartResult short_of_one = world.start(ground_action(task_, "move", {"u2", "t5"}));
  EXPECT_EQ(short_of_one.status, StartStatus::kBadArguments);
  // What cannot be named on the wire is refused without asking the world.
  EXPECT_EQ(world.start(GroundAction{99, {}}).status, StartStatus::kUnknownAction);
  GroundAction no_object = move("u2", "t5", "r1");
  no_object.args[2] = 999;
  EXPECT_EQ(world.start(no_object).status, StartStatus::kBadArguments);
  // Refusals take no execution number, as in the simulator.
  StartResult started = world.start(move("u2", "t5", "r1"));
  ASSERT_TRUE(started.started()) << started.message;
  EXPECT_EQ(started.execution, 2u);
  EXPECT_TRUE(world.warnings().empty());
}

TEST_F(ProcessEffectorTest, AnActionTheWorldDoesNotKnowIsAnUnknownAction) {
  // The world's domain calls the action `shift`: ipem's `move` is unknown
  // there, and the hello's time-out for `shift` is ignored with a warning.
  std::ifstream original(example_path("blocks/domain.pddl"));
  std::string text((std::istreambuf_iterator<char>(original)), std::istreambuf_iterator<char>());
  text.replace(text.find("(:action move"), 13, "(:action shift");
  auto renamed = std::filesystem::path(::testing::TempDir()) / "ipem_shift_domain.pddl";
  std::ofstream(renamed) << text;
  ProcessEffector world(task_,
                        {IPEM_SIM_WORLD, renamed.string(), example_path("blocks/figure1.pddl")},
                        test_options());
  EXPECT_EQ(world.timeout(move_), 2.0);  // the hello's default_timeout
  ASSERT_EQ(world.warnings().size(), 1u);
  EXPECT_NE(world.warnings()[0].find("unknown action \"shift\""), std::string::npos);
  StartResult result = world.start(move("a", "b", "c"));
  EXPECT_EQ(result.status, StartStatus::kUnknownAction);
  EXPECT_NE(result.message.find("move"), std::string::npos) << result.message;
}

TEST_F(ProcessEffectorTest, CancelStopsARunningExecutionAndFreesItsEffector) {
  ProcessEffector world(task_, blocks_world(), test_options());
  StartResult started = world.start(move("a", "b", "c"));
  ASSERT_TRUE(started.started());
  EXPECT_EQ(world.free_effectors(), 0u);
  EXPECT_EQ(world.next_event_time(), 1.0);
  EXPECT_TRUE(world.cancel(started.execution));
  EXPECT_EQ(world.free_effectors(), 1u);
  EXPECT_EQ(world.next_event_time(), std::nullopt);
  EXPECT_FALSE(world.cancel(started.execution));
  EXPECT_FALSE(world.cancel(42));
  EXPECT_TRUE(world.advance_until(5.0).empty());
  EXPECT_EQ(world.now(), 5.0);
  EXPECT_THROW(world.advance_until(4.0), std::invalid_argument);
}

TEST(ProcessEffectorDinnerTest, SensingRevealsIvarsByName) {
  bb::PlanningTask task = example("dinner/domain.hddl", "dinner/sandy.hddl");
  ProcessEffector world(task,
                        {IPEM_SIM_WORLD, example_path("dinner/domain.hddl"),
                         example_path("dinner/sandy.hddl"), "--sense", "ask:thing=pizza"},
                        test_options());
  StartResult asked = world.start(ground_action(task, "ask", {"sandy", ""}));
  ASSERT_TRUE(asked.started()) << asked.message;
  std::vector<Observation> observed = world.advance_until(1.0);
  EXPECT_EQ(show(task, observed), (Strings{"1.00 sensed sandy pizza #1",
                                           "1.00 +(likes sandy pizza) #1", "1.00 finished #1"}));
  ASSERT_FALSE(observed.empty());
  EXPECT_EQ(observed[0].bindings,
            (std::vector<bb::ObjectId>{object(task, "sandy"), object(task, "pizza")}));
}

TEST_F(ProcessEffectorTest, TheChildIsReapedWhenTheEffectorGoes) {
  pid_t pid = 0;
  {
    ProcessEffector world(task_, blocks_world(), test_options());
    pid = world.pid();
    ASSERT_TRUE(world.start(move("a", "b", "c")).started());
  }
  errno = 0;
  EXPECT_EQ(waitpid(pid, nullptr, WNOHANG), -1);
  EXPECT_EQ(errno, ECHILD);  // not ours any more: reaped, no zombie
}

}  // namespace
}  // namespace ipem::sim

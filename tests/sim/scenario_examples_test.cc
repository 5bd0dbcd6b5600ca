// The example scenarios (examples/scenarios/) read, and a Simulator built
// from each runs their story: the Figure 1 baby and the manipulator that
// bumps into d and r1 (paper 4), Sandy's answer (paper 5), the random baby.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "scenario_test_support.h"
#include "sim/scenario.h"
#include "sim/simulator.h"
#include "sim_test_support.h"

namespace ipem::sim {
namespace {

using namespace ipem::sim::testing;
using Strings = std::vector<std::string>;

TEST(ScenarioExamplesTest, EveryExampleReadsAndMakesASimulator) {
  std::size_t count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(scenarios_dir())) {
    if (entry.path().extension() != ".scenario") continue;
    SCOPED_TRACE(entry.path().string());
    const Scenario scenario = read_scenario(entry.path());
    EXPECT_EQ(scenario.name, entry.path().stem().string());
    EXPECT_NO_THROW(Simulator(*scenario.task, scenario.settings));
    ++count;
  }
  EXPECT_GE(count, 3u);
}

TEST(ScenarioExamplesTest, Figure1TheBabyMovesBeforeExecutionAndTheMoveBumpsIntoDAndR1) {
  const Scenario scenario = read_scenario(scenarios_dir() / "figure1.scenario");
  const auto& task = *scenario.task;
  EXPECT_EQ(scenario.horizon, std::optional<Time>(100.0));
  EXPECT_EQ(scenario.cycle_time, std::optional<Time>(0.1));
  Simulator sim(task, scenario.settings);
  EXPECT_EQ(sim.effector_count(), 1u);
  EXPECT_EQ(sim.timeout(action(task, "move")), 6.0);

  // Figure 1:ii and 1:iii: the baby's two moves, before execution starts
  // (timed against the executive's planning cycles of 0.1).
  EXPECT_EQ(show(task, sim.advance_until(1.2)),
            (Strings{"0.85 -(on d t3)", "0.85 -(clear r1)", "0.85 +(on d r1)", "0.85 +(clear t3)",
                     "1.15 -(on a b)", "1.15 -(clear u2)", "1.15 +(on a u2)", "1.15 +(clear b)"}));

  // Figure 1:iv: (move a from u2 to c) picks a up, then bumps into d and r1.
  ASSERT_TRUE(sim.start(ground_action(task, "move", {"a", "u2", "c"})).started());
  EXPECT_EQ(show(task, sim.advance_until(10.0)),
            (Strings{"2.20 +(clear u2) #1", "3.20 -(on a u2) #1", "3.20 -(clear t3) #1",
                     "3.20 -(on d r1) #1", "3.20 -(clear c) #1", "3.20 +(on a t3) #1",
                     "3.20 +(on d c) #1", "3.20 +(clear r1) #1",
                     "5.20 failed: the action had side effects #1"}));
  EXPECT_TRUE(sim.world().holds(atom(task, "on", {"d", "c"})));
  EXPECT_TRUE(sim.world().holds(atom(task, "clear", {"r1"})));
  EXPECT_FALSE(sim.world().holds(atom(task, "on", {"a", "c"})));

  // Only the first occurrence fails: the replanned move of d succeeds.
  ASSERT_TRUE(sim.start(ground_action(task, "move", {"d", "c", "r1"})).started());
  const Strings second = show(task, sim.advance_until(20.0));
  ASSERT_FALSE(second.empty());
  EXPECT_EQ(second.back(), "14.00 finished #2");
}

TEST(ScenarioExamplesTest, DinnerAskingSandyRevealsFondue) {
  const Scenario scenario = read_scenario(scenarios_dir() / "dinner.scenario");
  const auto& task = *scenario.task;
  Simulator sim(task, scenario.settings);
  EXPECT_EQ(sim.effector_count(), 2u);
  ASSERT_TRUE(sim.start(ground_action(task, "ask", {"sandy", ""})).started());
  EXPECT_EQ(show(task, sim.advance_until(5.0)),
            (Strings{"2.00 sensed sandy fondue #1", "2.00 +(likes sandy fondue) #1",
                     "2.00 finished #1"}));
}

// Runs moves of u1 between t4 and u2, which the random baby never touches,
// and returns every observation up to the horizon.
std::vector<Observation> run_random_baby(const Scenario& scenario, int& finished, int& failed) {
  const auto& task = *scenario.task;
  Simulator sim(task, scenario.settings);
  std::vector<Observation> all;
  finished = failed = 0;
  while (sim.now() < *scenario.horizon) {
    const bool on_t4 = sim.world().holds(atom(task, "on", {"u1", "t4"}));
    const auto move = on_t4 ? ground_action(task, "move", {"u1", "t4", "u2"})
                            : ground_action(task, "move", {"u1", "u2", "t4"});
    const StartResult started = sim.start(move);
    EXPECT_TRUE(started.started()) << started.message;
    append(all, sim.advance_until(sim.now() + 3.0));
    for (const Observation& o : all) {
      if (o.execution != started.execution) continue;
      finished += o.kind == Observation::Kind::kFinished;
      failed += o.kind == Observation::Kind::kFailed;
    }
  }
  return all;
}

TEST(ScenarioExamplesTest, RandomBabyIsReproducibleAndSometimesFails) {
  const Scenario scenario = read_scenario(scenarios_dir() / "random-baby.scenario");
  ASSERT_TRUE(scenario.horizon);
  int finished = 0, failed = 0;
  const std::vector<Observation> first = run_random_baby(scenario, finished, failed);
  EXPECT_GT(finished, 0);
  EXPECT_GT(failed, 0);
  const auto exogenous =
      std::count_if(first.begin(), first.end(), [](const Observation& o) { return !o.execution; });
  EXPECT_GT(exogenous, 0);
  int again_finished = 0, again_failed = 0;
  EXPECT_EQ(run_random_baby(scenario, again_finished, again_failed), first);
}

}  // namespace
}  // namespace ipem::sim

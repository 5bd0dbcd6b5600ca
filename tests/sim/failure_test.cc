// Execution failures (paper 4): nothing happens, part happens, the bumped
// manipulator's side effects, a hang only the time-out catches, and rules
// chosen by occurrence or by a seeded probability.

#include <gtest/gtest.h>

#include "sim/simulator.h"
#include "sim_test_support.h"

namespace ipem::sim {
namespace {

using namespace ipem::sim::testing;
using Strings = std::vector<std::string>;
using Mode = FailureRule::Mode;
using Indices = std::vector<std::uint32_t>;

using FailureTest = Figure1Test;

TEST_F(FailureTest, NothingOnTheNthOccurrenceOnly) {
  SimulationSettings settings;
  settings.failures.push_back(nth(move_, 2, Mode::kNothing));
  Simulator sim(task_, settings);
  ASSERT_TRUE(sim.start(move("a", "b", "c")).started());
  sim.advance_until(1.0);
  ASSERT_TRUE(sim.start(move("a", "c", "b")).started());  // the second move
  EXPECT_EQ(show(task_, sim.advance_until(2.0)),
            (Strings{"2.00 failed: the action had no effect #2"}));
  EXPECT_TRUE(sim.world().holds(atom(task_, "on", {"a", "c"})));
  ASSERT_TRUE(sim.start(move("a", "c", "b")).started());  // the third works
  EXPECT_EQ(show(task_, sim.advance_until(3.0)).back(), "3.00 finished #3");
  EXPECT_TRUE(sim.world().holds(atom(task_, "on", {"a", "b"})));
}

TEST_F(FailureTest, PartialLandsOnlyTheListedEffects) {
  SimulationSettings settings;
  // a is picked up (b clear, a off b) but never put down.
  FailureRule rule = nth(move_, 1, Mode::kPartial);
  rule.effects = Indices{1, 2};
  settings.failures.push_back(rule);
  Simulator sim(task_, settings);
  ASSERT_TRUE(sim.start(move("a", "b", "c")).started());
  EXPECT_EQ(show(task_, sim.advance_until(1.0)),
            (Strings{"1.00 -(on a b) #1", "1.00 +(clear b) #1",
                     "1.00 failed: the action achieved only part of its effects #1"}));
  EXPECT_TRUE(sim.world().holds(atom(task_, "clear", {"c"})));
}

TEST_F(FailureTest, TheBumpedManipulatorHasSideEffectsAndFails) {
  SimulationSettings settings;
  settings.actions[move_].duration = 2.0;
  settings.actions[move_].effect_delays = {{1, 0.5}, {2, 0.5}};
  // Paper 4: picking a up succeeds, then the manipulator bumps d onto r1.
  FailureRule bump = nth(move_, 1, Mode::kSideEffects);
  bump.effects = Indices{1, 2};
  bump.side_effects = {add(atom(task_, "on", {"d", "r1"})), del(atom(task_, "on", {"d", "t3"})),
                       add(atom(task_, "clear", {"t3"})), del(atom(task_, "clear", {"r1"}))};
  bump.side_effect_delay = 1.0;
  settings.failures.push_back(bump);
  Simulator sim(task_, settings);
  ASSERT_TRUE(sim.start(move("a", "b", "c")).started());
  EXPECT_EQ(show(task_, sim.advance_until(2.0)),
            (Strings{"0.50 -(on a b) #1", "0.50 +(clear b) #1", "1.00 -(on d t3) #1",
                     "1.00 -(clear r1) #1", "1.00 +(on d r1) #1", "1.00 +(clear t3) #1",
                     "2.00 failed: the action had side effects #1"}));
}

TEST_F(FailureTest, SideEffectsDefaultToAllIntendedEffectsAtTheEnd) {
  SimulationSettings settings;
  FailureRule bump = nth(move_, 1, Mode::kSideEffects);
  bump.side_effects = {del(atom(task_, "clear", {"r1"}))};
  settings.failures.push_back(bump);
  Simulator sim(task_, settings);
  ASSERT_TRUE(sim.start(move("a", "b", "c")).started());
  auto observed = show(task_, sim.advance_until(1.0));
  ASSERT_EQ(observed.size(), 6u);
  EXPECT_EQ(observed[4], "1.00 -(clear r1) #1");  // after the intended effects
  EXPECT_TRUE(sim.world().holds(atom(task_, "on", {"a", "c"})));
}

TEST_F(FailureTest, AHangNeverFinishesAndOnlyTheTimeoutCatchesIt) {
  SimulationSettings settings;
  settings.actions[move_].duration = 1.0;
  settings.actions[move_].timeout = 3.0;
  settings.failures.push_back(nth(move_, 1, Mode::kHang));
  Simulator sim(task_, settings);
  StartResult started = sim.start(move("a", "b", "c"));
  ASSERT_TRUE(started.started());
  const Time deadline = sim.now() + sim.timeout(move_);
  std::vector<Observation> observed = sim.advance_until(deadline);
  EXPECT_EQ(observed.size(), 4u);  // the effects landed ...
  for (const Observation& o : observed) {
    EXPECT_NE(o.kind, Observation::Kind::kFinished);  // ... but no end came
    EXPECT_NE(o.kind, Observation::Kind::kFailed);
  }
  EXPECT_EQ(sim.next_event_time(), std::nullopt);
  EXPECT_EQ(sim.free_effectors(), 0u);
  EXPECT_EQ(sim.start(move("u2", "t5", "r1")).status, StartStatus::kNoFreeEffector);
  // The executive declares it timed out and gives up on it.
  EXPECT_TRUE(sim.cancel(started.execution));
  EXPECT_TRUE(sim.start(move("u2", "t5", "r1")).started());
}

TEST_F(FailureTest, AHangCanLandNothing) {
  SimulationSettings settings;
  FailureRule rule = nth(move_, 1, Mode::kHang);
  rule.effects = Indices{};
  settings.failures.push_back(rule);
  Simulator sim(task_, settings);
  ASSERT_TRUE(sim.start(move("a", "b", "c")).started());
  EXPECT_EQ(sim.next_event_time(), std::nullopt);
  EXPECT_TRUE(sim.advance_until(100).empty());
}

// Moves a between b and c `n` times; true where a move failed.
std::vector<bool> shuttle(const bb::PlanningTask& task, const SimulationSettings& settings, int n) {
  Simulator sim(task, settings);
  std::vector<bool> failed;
  for (int i = 0; i < n; ++i) {
    bool on_b = sim.world().holds(atom(task, "on", {"a", "b"}));
    auto go = ground_action(task, "move", {"a", on_b ? "b" : "c", on_b ? "c" : "b"});
    EXPECT_TRUE(sim.start(go).started());
    auto observed = sim.advance_until(sim.now() + 1.0);
    failed.push_back(observed.back().kind == Observation::Kind::kFailed);
  }
  return failed;
}

TEST_F(FailureTest, ProbabilityRulesAreDeterministicForASeed) {
  SimulationSettings settings;
  settings.failures.push_back(chance(move_, 0.5, Mode::kNothing));
  settings.seed = 7;
  std::vector<bool> first = shuttle(task_, settings, 40);
  EXPECT_EQ(shuttle(task_, settings, 40), first);
  long failures = std::count(first.begin(), first.end(), true);
  EXPECT_GT(failures, 5);
  EXPECT_LT(failures, 35);
  settings.seed = 8;
  EXPECT_NE(shuttle(task_, settings, 40), first);
  settings.failures[0].probability = 0.0;
  EXPECT_EQ(shuttle(task_, settings, 10), std::vector<bool>(10, false));
  settings.failures[0].probability = 1.0;
  EXPECT_EQ(shuttle(task_, settings, 10), std::vector<bool>(10, true));
}

TEST_F(FailureTest, AnOccurrenceRuleWinsOverALaterProbabilityRule) {
  SimulationSettings settings;
  settings.failures.push_back(nth(move_, 1, Mode::kHang));
  settings.failures.push_back(chance(move_, 1.0, Mode::kNothing));
  Simulator sim(task_, settings);
  ASSERT_TRUE(sim.start(move("a", "b", "c")).started());
  EXPECT_EQ(sim.advance_until(1.0).size(), 4u);  // hangs: effects, no end
}

}  // namespace
}  // namespace ipem::sim

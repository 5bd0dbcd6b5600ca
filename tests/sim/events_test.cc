// Exogenous change (paper 4, the mischievous baby): scheduled events at their
// times, interleaved with effects in time order; seeded random events; the
// world always equals what the observations say; whole runs deterministic.

#include <gtest/gtest.h>

#include <algorithm>

#include "sim/simulator.h"
#include "sim_test_support.h"

namespace ipem::sim {
namespace {

using namespace ipem::sim::testing;
using Strings = std::vector<std::string>;

class EventsTest : public Figure1Test {
 protected:
  // Paper 4: the baby moves d from t3 to r1, later a from b to u2.
  ScheduledEvent baby_moves(Time at, const char* b, const char* from, const char* to) {
    return {at,
            {add(atom(task_, "on", {b, to})), add(atom(task_, "clear", {from})),
             del(atom(task_, "on", {b, from})), del(atom(task_, "clear", {to}))}};
  }
  SimulationSettings random_settings(std::uint64_t seed) {
    SimulationSettings settings;
    settings.seed = seed;
    settings.random_events.rate = 2.0;
    for (const char* place : {"r1", "r2", "r3", "t1"}) {
      settings.random_events.candidates.push_back(add(atom(task_, "clear", {place})));
      settings.random_events.candidates.push_back(del(atom(task_, "clear", {place})));
    }
    return settings;
  }
};

TEST_F(EventsTest, ScheduledEventsHappenAtTheirTimesInterleavedWithEffects) {
  SimulationSettings settings;
  settings.actions[move_].duration = 2.0;
  settings.actions[move_].effect_delays = {{1, 0.5}, {2, 0.5}};
  settings.events.push_back(baby_moves(1.5, "d", "t3", "r1"));
  settings.events.push_back(baby_moves(0.0, "u1", "t4", "r3"));  // before anything
  settings.events.push_back(baby_moves(2.0, "u2", "t5", "r2"));  // ties with the end
  Simulator sim(task_, settings);
  EXPECT_EQ(sim.next_event_time(), 0.0);
  ASSERT_TRUE(sim.start(ground_action(task_, "move", {"a", "b", "c"})).started());
  EXPECT_EQ(show(task_, sim.advance_until(3.0)),
            (Strings{"0.00 -(on u1 t4)", "0.00 -(clear r3)", "0.00 +(on u1 r3)", "0.00 +(clear t4)",
                     "0.50 -(on a b) #1", "0.50 +(clear b) #1", "1.50 -(on d t3)",
                     "1.50 -(clear r1)", "1.50 +(on d r1)", "1.50 +(clear t3)", "2.00 -(on u2 t5)",
                     "2.00 -(clear r2)", "2.00 +(on u2 r2)", "2.00 +(clear t5)",
                     "2.00 -(clear c) #1", "2.00 +(on a c) #1", "2.00 finished #1"}));
}

TEST_F(EventsTest, ObservationsComeInTimeOrderAcrossManyCalls) {
  Simulator sim(task_, random_settings(3));
  std::vector<Observation> all;
  for (int step = 1; step <= 50; ++step) append(all, sim.advance_until(step * 0.2));
  ASSERT_FALSE(all.empty());
  EXPECT_TRUE(std::is_sorted(all.begin(), all.end(),
                             [](const auto& a, const auto& b) { return a.time < b.time; }));
  for (const Observation& o : all) EXPECT_EQ(o.execution, std::nullopt);
}

std::vector<Observation> run_random(const bb::PlanningTask& task, SimulationSettings settings,
                                    Time until, Time step) {
  Simulator sim(task, std::move(settings));
  std::vector<Observation> all;
  for (Time t = step; t < until; t += step) append(all, sim.advance_until(t));
  append(all, sim.advance_until(until));
  return all;
}

TEST_F(EventsTest, RandomEventsAreDeterministicForASeedAndDifferForAnother) {
  auto first = run_random(task_, random_settings(11), 10.0, 10.0);
  EXPECT_GT(first.size(), 3u);
  EXPECT_EQ(run_random(task_, random_settings(11), 10.0, 10.0), first);
  // How the executive slices time does not change what happens.
  EXPECT_EQ(run_random(task_, random_settings(11), 10.0, 0.37), first);
  EXPECT_NE(run_random(task_, random_settings(12), 10.0, 10.0), first);
}

TEST_F(EventsTest, RandomEventsComeAtRoughlyTheirRate) {
  Simulator sim(task_, random_settings(5));
  std::size_t draws = 0;  // nothing else is scheduled: each step is one draw
  while (*sim.next_event_time() <= 100.0) {
    sim.advance_until(*sim.next_event_time());
    ++draws;
  }
  EXPECT_GT(draws, 150u);  // rate 2 over 100: about 200
  EXPECT_LT(draws, 250u);
}

struct RunResult {
  std::vector<Observation> observed;
  World world;  // the simulator's true state at the end
};

// A small executive: keeps both effectors busy on a fixed list of moves,
// with the baby, random events and failures in the way.
RunResult busy_run(const bb::PlanningTask& task, SimulationSettings settings) {
  Simulator sim(task, std::move(settings));
  const Strings moves[] = {{"a", "b", "c"}, {"u2", "t5", "r1"}, {"d", "t3", "r2"},
                           {"a", "c", "b"}, {"u1", "t4", "r3"}, {"b", "t1", "t5"}};
  std::size_t next = 0;
  RunResult run;
  while (sim.now() < 30.0) {
    while (next < std::size(moves) && sim.free_effectors() > 0) {
      EXPECT_TRUE(sim.start(ground_action(task, "move", moves[next++])).started());
    }
    append(run.observed, sim.advance_until(std::min(30.0, sim.next_event_time().value_or(30.0))));
  }
  run.world = sim.world();
  return run;
}

TEST_F(EventsTest, TheWorldIsWhatTheObservationsSayAndRunsAreDeterministic) {
  SimulationSettings settings = random_settings(21);
  settings.effectors = 2;
  settings.random_events.rate = 0.3;
  settings.actions[move_].duration = 2.0;
  settings.actions[move_].effect_delays = {{1, 0.5}, {2, 0.5}};
  settings.events.push_back(baby_moves(0.25, "d", "t3", "r1"));
  settings.events.push_back(baby_moves(3.0, "a", "c", "u2"));
  FailureRule bump = nth(move_, 3, FailureRule::Mode::kSideEffects);
  bump.side_effects = {add(atom(task_, "clear", {"t2"}))};
  settings.failures.push_back(bump);
  settings.failures.push_back(chance(move_, 0.3, FailureRule::Mode::kPartial));
  RunResult run = busy_run(task_, settings);
  const std::vector<Observation>& all = run.observed;
  EXPECT_EQ(replay(task_, all), run.world);
  std::size_t ends = std::count_if(all.begin(), all.end(), [](const Observation& o) {
    return o.kind == Observation::Kind::kFinished || o.kind == Observation::Kind::kFailed;
  });
  EXPECT_EQ(ends, 6u);  // every move ended one way or the other
  EXPECT_EQ(busy_run(task_, settings).observed, all);
  settings.seed = 22;
  EXPECT_NE(busy_run(task_, settings).observed, all);
}

}  // namespace
}  // namespace ipem::sim

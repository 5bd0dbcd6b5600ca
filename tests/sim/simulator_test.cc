// The simulator's normal behaviour: effects at their delays, finishing at
// the duration, effectors as a limit, time-outs, refusals, preconditions
// checked at start, sensing of Ivars, cancelling and the clock.

#include "sim/simulator.h"

#include <gtest/gtest.h>

#include <stdexcept>

#include "sim_test_support.h"

namespace ipem::sim {
namespace {

using namespace ipem::sim::testing;
using Strings = std::vector<std::string>;

using BlocksSimulatorTest = Figure1Test;

TEST_F(BlocksSimulatorTest, EffectsLandAtTheirDelaysAndTheActionFinishesAtItsDuration) {
  SimulationSettings settings;
  // (move ?b ?from ?to): 0 (on ?b ?to), 1 (clear ?from), 2 (not (on ?b ?from)),
  // 3 (not (clear ?to)). Picking a up frees b at 1; the rest lands at 3.
  settings.actions[move_].duration = 3.0;
  settings.actions[move_].effect_delays = {{1, 1.0}, {2, 1.0}};
  Simulator sim(task_, settings);
  StartResult started = sim.start(move("a", "b", "c"));
  ASSERT_TRUE(started.started()) << started.message;
  EXPECT_EQ(started.execution, 1u);
  EXPECT_EQ(sim.next_event_time(), 1.0);
  EXPECT_TRUE(sim.advance_until(0.5).empty());
  EXPECT_EQ(show(task_, sim.advance_until(1.0)),
            (Strings{"1.00 -(on a b) #1", "1.00 +(clear b) #1"}));
  EXPECT_EQ(sim.next_event_time(), 3.0);
  EXPECT_TRUE(sim.advance_until(2.9).empty());
  EXPECT_EQ(show(task_, sim.advance_until(3.0)),
            (Strings{"3.00 -(clear c) #1", "3.00 +(on a c) #1", "3.00 finished #1"}));
  EXPECT_EQ(sim.next_event_time(), std::nullopt);
  EXPECT_EQ(sim.now(), 3.0);
}

TEST_F(BlocksSimulatorTest, ByDefaultEverythingLandsAtOneAndTimesOutAtTwo) {
  Simulator sim(task_, {});
  EXPECT_EQ(sim.timeout(move_), 2.0);
  ASSERT_TRUE(sim.start(move("a", "b", "c")).started());
  EXPECT_EQ(show(task_, sim.advance_until(5)),
            (Strings{"1.00 -(on a b) #1", "1.00 -(clear c) #1", "1.00 +(on a c) #1",
                     "1.00 +(clear b) #1", "1.00 finished #1"}));
}

TEST_F(BlocksSimulatorTest, TimeoutIsConfiguredOrTwiceTheDuration) {
  SimulationSettings settings;
  settings.actions[move_].duration = 4.0;
  Simulator twice(task_, settings);
  EXPECT_EQ(twice.timeout(move_), 8.0);
  settings.actions[move_].timeout = 5.5;
  Simulator configured(task_, settings);
  EXPECT_EQ(configured.timeout(move_), 5.5);
  EXPECT_THROW(configured.timeout(99), std::invalid_argument);
}

TEST_F(BlocksSimulatorTest, EffectorsAreALimitAndFreeAgainAfterFinishing) {
  SimulationSettings settings;
  settings.effectors = 2;
  Simulator sim(task_, settings);
  EXPECT_EQ(sim.effector_count(), 2u);
  StartResult first = sim.start(move("a", "b", "c"));
  StartResult second = sim.start(move("u2", "t5", "r1"));  // paper 4: in parallel
  ASSERT_TRUE(first.started() && second.started());
  EXPECT_NE(first.effector, second.effector);
  EXPECT_EQ(sim.free_effectors(), 0u);
  StartResult third = sim.start(move("d", "t3", "r2"));
  EXPECT_EQ(third.status, StartStatus::kNoFreeEffector);
  EXPECT_NE(third.message.find("busy"), std::string::npos);
  sim.advance_until(1.0);
  EXPECT_EQ(sim.free_effectors(), 2u);
  StartResult again = sim.start(move("d", "t3", "r2"));
  EXPECT_TRUE(again.started()) << again.message;
  EXPECT_EQ(again.execution, 3u);  // ids are never reused, refusals take none
}

TEST_F(BlocksSimulatorTest, RefusesUnknownActionsAndBadArguments) {
  Simulator sim(task_, {});
  EXPECT_EQ(sim.start({99, {}}).status, StartStatus::kUnknownAction);
  StartResult arity = sim.start(ground_action(task_, "move", {"a", "b"}));
  EXPECT_EQ(arity.status, StartStatus::kBadArguments);
  EXPECT_NE(arity.message.find("takes 3 arguments"), std::string::npos) << arity.message;
  StartResult unbound = sim.start(ground_action(task_, "move", {"a", "", "c"}));
  EXPECT_EQ(unbound.status, StartStatus::kBadArguments);
  EXPECT_NE(unbound.message.find("?from"), std::string::npos) << unbound.message;
  StartResult typed = sim.start(ground_action(task_, "move", {"t1", "b", "c"}));
  EXPECT_EQ(typed.status, StartStatus::kBadArguments);
  EXPECT_EQ(sim.start({move_, {0u, 1u, 999u}}).status, StartStatus::kBadArguments);
  EXPECT_EQ(sim.free_effectors(), 1u);
}

TEST_F(BlocksSimulatorTest, PreconditionsAreCheckedAtStartAndAFailingStartAchievesNothing) {
  SimulationSettings settings;
  settings.actions[move_].duration = 2.0;
  Simulator sim(task_, settings);
  ASSERT_TRUE(sim.start(move("b", "t1", "c")).started());  // a is on b
  EXPECT_EQ(sim.free_effectors(), 0u);                     // busy trying
  EXPECT_EQ(show(task_, sim.advance_until(2.0)),
            (Strings{"2.00 failed: precondition does not hold at start: (clear b) #1"}));
  EXPECT_EQ(sim.world(), World(task_.problem));
}

TEST_F(BlocksSimulatorTest, EffectsLandEvenWhenTheWorldChangedAfterTheStart) {
  SimulationSettings settings;
  settings.actions[move_].duration = 2.0;
  // The baby takes c's place away while a is in the air: the world does not
  // re-check, the move still lands.
  settings.events.push_back({1.0, {del(atom(task_, "clear", {"c"}))}});
  Simulator sim(task_, settings);
  ASSERT_TRUE(sim.start(move("a", "b", "c")).started());
  auto observed = show(task_, sim.advance_until(2.0));
  EXPECT_EQ(observed.front(), "1.00 -(clear c)");
  EXPECT_EQ(observed.back(), "2.00 finished #1");
  EXPECT_TRUE(sim.world().holds(atom(task_, "on", {"a", "c"})));
}

TEST_F(BlocksSimulatorTest, CancelFreesTheEffectorAndDropsWhatIsStillToCome) {
  SimulationSettings settings;
  settings.actions[move_].duration = 2.0;
  settings.actions[move_].effect_delays = {{1, 0.5}};
  Simulator sim(task_, settings);
  ExecutionId id = sim.start(move("a", "b", "c")).execution;
  EXPECT_EQ(show(task_, sim.advance_until(1.0)), (Strings{"0.50 +(clear b) #1"}));
  EXPECT_TRUE(sim.cancel(id));
  EXPECT_FALSE(sim.cancel(id));
  EXPECT_EQ(sim.free_effectors(), 1u);
  EXPECT_EQ(sim.next_event_time(), std::nullopt);
  EXPECT_TRUE(sim.world().holds(atom(task_, "clear", {"b"})));  // stays changed
  EXPECT_TRUE(sim.world().holds(atom(task_, "on", {"a", "b"})));
}

TEST_F(BlocksSimulatorTest, TheClockOnlyMovesForward) {
  Simulator sim(task_, {});
  sim.advance_until(2.0);
  EXPECT_EQ(sim.now(), 2.0);
  EXPECT_THROW(sim.advance_until(1.0), std::invalid_argument);
  ASSERT_TRUE(sim.start(move("a", "b", "c")).started());
  EXPECT_EQ(sim.next_event_time(), 3.0);  // starts happen now
}

TEST_F(BlocksSimulatorTest, RejectsSettingsThatDoNotFitTheTask) {
  auto refused = [&](auto change) {
    SimulationSettings settings;
    change(settings);
    EXPECT_THROW((Simulator{task_, settings}), std::invalid_argument);
  };
  refused([](SimulationSettings& s) { s.effectors = 0; });
  refused([&](SimulationSettings& s) { s.actions[move_].duration = 0; });
  refused([&](SimulationSettings& s) { s.actions[move_].effect_delays = {{1, 1.5}}; });
  refused([&](SimulationSettings& s) { s.actions[move_].effect_delays = {{7, 0.5}}; });
  refused([&](SimulationSettings& s) { s.actions[move_].sensed = {{0, 0}}; });  // no Ivar
  refused([](SimulationSettings& s) { s.actions[42] = {}; });
  refused([&](SimulationSettings& s) {
    s.failures.push_back(chance(move_, 1.5, FailureRule::Mode::kNothing));
  });
  refused([](SimulationSettings& s) { s.events.push_back({-1.0, {}}); });
  refused([](SimulationSettings& s) { s.random_events.rate = 1.0; });  // no candidates
}

class DinnerSimulatorTest : public ::testing::Test {
 protected:
  bb::PlanningTask task_ = example("dinner/domain.hddl", "dinner/sandy.hddl");
  bb::ActionId ask_ = action(task_, "ask");
};

TEST_F(DinnerSimulatorTest, SensingRevealsTheConfiguredValueAndTheEffectsUseIt) {
  SimulationSettings settings;
  settings.actions[ask_].sensed = {{1, object(task_, "pizza")}};  // ?thing
  Simulator sim(task_, settings);
  StartResult asked = sim.start(ground_action(task_, "ask", {"sandy", ""}));
  ASSERT_TRUE(asked.started()) << asked.message;
  std::vector<Observation> observed = sim.advance_until(1.0);
  EXPECT_EQ(show(task_, observed), (Strings{"1.00 sensed sandy pizza #1",
                                            "1.00 +(likes sandy pizza) #1", "1.00 finished #1"}));
  EXPECT_EQ(observed[0].bindings,
            (std::vector<bb::ObjectId>{object(task_, "sandy"), object(task_, "pizza")}));
}

TEST_F(DinnerSimulatorTest, TheWorldsValueWinsOverAGuessedIvar) {
  SimulationSettings settings;
  settings.actions[ask_].sensed = {{1, object(task_, "sushi")}};
  Simulator sim(task_, settings);
  ASSERT_TRUE(sim.start(ground_action(task_, "ask", {"sandy", "fondue"})).started());
  sim.advance_until(1.0);
  EXPECT_TRUE(sim.world().holds(atom(task_, "likes", {"sandy", "sushi"})));
  EXPECT_FALSE(sim.world().holds(atom(task_, "likes", {"sandy", "fondue"})));
}

TEST_F(DinnerSimulatorTest, AnUnboundIvarWithoutASensedValueIsRefused) {
  Simulator sim(task_, {});
  StartResult asked = sim.start(ground_action(task_, "ask", {"sandy", ""}));
  EXPECT_EQ(asked.status, StartStatus::kBadArguments);
  EXPECT_NE(asked.message.find("Ivar"), std::string::npos) << asked.message;
}

TEST_F(DinnerSimulatorTest, AnActionThatLandsNothingRevealsNothing) {
  SimulationSettings settings;
  settings.actions[ask_].sensed = {{1, object(task_, "pizza")}};
  settings.failures.push_back(nth(ask_, 1, FailureRule::Mode::kNothing));
  Simulator sim(task_, settings);
  ASSERT_TRUE(sim.start(ground_action(task_, "ask", {"sandy", ""})).started());
  EXPECT_EQ(show(task_, sim.advance_until(1.0)),
            (Strings{"1.00 failed: the action had no effect #1"}));
}

class TransportSimulatorTest : public ::testing::Test {
 protected:
  bb::PlanningTask task_ = example("transport/domain.hddl", "transport/two-packages.hddl");
};

TEST_F(TransportSimulatorTest, ADeliveryStepByStepEndsWhereTheObservationsSay) {
  SimulationSettings settings;
  settings.actions[action(task_, "drive")].duration = 5.0;
  Simulator sim(task_, settings);
  std::vector<Observation> all;
  const std::vector<Strings> steps = {{"pick-up", "truck1", "depot", "crate"},
                                      {"drive", "truck1", "depot", "market"},
                                      {"drive", "truck1", "market", "harbour"},
                                      {"drop", "truck1", "harbour", "crate"}};
  for (const Strings& step : steps) {
    StartResult started =
        sim.start(ground_action(task_, step[0], Strings(step.begin() + 1, step.end())));
    ASSERT_TRUE(started.started()) << started.message;
    append(all, sim.advance_until(*sim.next_event_time()));
    EXPECT_EQ(all.back().kind, Observation::Kind::kFinished) << show(task_, all.back());
  }
  EXPECT_EQ(sim.now(), 12.0);
  EXPECT_TRUE(sim.world().holds(atom(task_, "at", {"crate", "harbour"})));
  EXPECT_TRUE(sim.world().holds(atom(task_, "empty", {"truck1"})));
  EXPECT_EQ(replay(task_, all), sim.world());
}

TEST_F(TransportSimulatorTest, DrivingFromTheWrongPlaceFailsNamingTheCondition) {
  Simulator sim(task_, {});
  ASSERT_TRUE(sim.start(ground_action(task_, "drive", {"truck1", "market", "harbour"})).started());
  EXPECT_EQ(show(task_, sim.advance_until(1.0)),
            (Strings{"1.00 failed: precondition does not hold at start: (at truck1 market) #1"}));
}

}  // namespace
}  // namespace ipem::sim

// Reading correct scenarios (sim/scenario.h): every field of
// SimulationSettings filled as written, the defaults of what is left out,
// effects named as written in the schema, paths relative to the file.

#include <gtest/gtest.h>

#include <cstdint>
#include <optional>
#include <vector>

#include "scenario_test_support.h"
#include "sim/scenario.h"
#include "sim_test_support.h"

namespace ipem::sim {
namespace {

using namespace ipem::sim::testing;
namespace bb = ipem::blackboard;
using Indices = std::vector<std::uint32_t>;

// Failure rule effects as expected: `some({...})`.
std::optional<Indices> some(Indices indices) { return indices; }

// The index of `(predicate ?parameters...)` among the effects of `action`.
std::uint32_t effect_index(const bb::PlanningTask& task, const std::string& action_name,
                           const std::string& predicate, const std::vector<std::string>& params,
                           bool positive) {
  const bb::ActionSchema& schema = task.domain.actions[action(task, action_name)];
  for (std::uint32_t e = 0; e < schema.effects.size(); ++e) {
    const bb::Literal& literal = schema.effects[e];
    bool same =
        literal.positive == positive && literal.atom.args.size() == params.size() &&
        task.domain.symbols.name(task.domain.predicates[literal.atom.predicate].name) == predicate;
    for (std::size_t i = 0; same && i < params.size(); ++i) {
      same =
          literal.atom.args[i].is_parameter() &&
          task.domain.symbols.name(schema.parameters[literal.atom.args[i].index].name) == params[i];
    }
    if (same) return e;
  }
  throw std::invalid_argument("no such effect");
}

TEST(ScenarioTest, ACorrectScenarioFillsEverySetting) {
  const Scenario scenario = read_scenario_text(blocks_scenario(R"(
  (:effectors 3)
  (:seed 12345678901234)
  (:horizon 50.5)
  (:action move :duration 4 :timeout 6
     :delay (clear ?from) 1 :delay (not (on ?b ?from)) 0.5)
  (:event 0.5 (and (not (on d t3)) (on d r1)))
  (:event 2 (clear t3))
  (:failure move :occurrence 2 :mode side-effects
     :effects ((clear ?from) (on ?b ?to))
     :side-effects (and (on d c) (not (clear c)))
     :side-effect-delay 2)
  (:failure move :probability 0.25 :mode hang)
  (:random-events :rate 0.05 :candidates (and (clear r1) (not (clear r2)))))"),
                                               inline_file());
  const bb::PlanningTask& task = *scenario.task;
  const bb::ActionId move = action(task, "move");
  const SimulationSettings& settings = scenario.settings;

  EXPECT_EQ(scenario.name, "test");
  EXPECT_EQ(scenario.file, inline_file());
  EXPECT_EQ(scenario.domain_file, scenarios_dir().parent_path() / "domains/blocks/domain.pddl");
  EXPECT_EQ(scenario.problem_file, scenarios_dir().parent_path() / "domains/blocks/figure1.pddl");
  EXPECT_EQ(task.problem.name, "figure1");
  EXPECT_EQ(scenario.horizon, std::optional<Time>(50.5));
  EXPECT_EQ(settings.effectors, 3u);
  EXPECT_EQ(settings.seed, 12345678901234u);

  ASSERT_EQ(settings.actions.size(), 1u);
  const ActionSettings& behaviour = settings.actions.at(move);
  EXPECT_EQ(behaviour.duration, 4.0);
  EXPECT_EQ(behaviour.timeout, std::optional<Time>(6.0));
  const std::uint32_t clear_from = effect_index(task, "move", "clear", {"from"}, true);
  const std::uint32_t on_to = effect_index(task, "move", "on", {"b", "to"}, true);
  const std::uint32_t not_on_from = effect_index(task, "move", "on", {"b", "from"}, false);
  EXPECT_EQ(behaviour.effect_delays,
            (std::map<std::uint32_t, Time>{{clear_from, 1.0}, {not_on_from, 0.5}}));
  EXPECT_TRUE(behaviour.sensed.empty());

  ASSERT_EQ(settings.events.size(), 2u);
  EXPECT_EQ(settings.events[0].time, 0.5);
  EXPECT_EQ(settings.events[0].changes,
            (std::vector<GroundLiteral>{del(atom(task, "on", {"d", "t3"})),
                                        add(atom(task, "on", {"d", "r1"}))}));
  EXPECT_EQ(settings.events[1].time, 2.0);
  EXPECT_EQ(settings.events[1].changes,
            (std::vector<GroundLiteral>{add(atom(task, "clear", {"t3"}))}));

  ASSERT_EQ(settings.failures.size(), 2u);
  const FailureRule& first = settings.failures[0];
  EXPECT_EQ(first.action, move);
  EXPECT_EQ(first.occurrence, std::optional<std::uint32_t>(2));
  EXPECT_EQ(first.mode, FailureRule::Mode::kSideEffects);
  EXPECT_EQ(first.effects, some({clear_from, on_to}));
  EXPECT_EQ(first.side_effects, (std::vector<GroundLiteral>{add(atom(task, "on", {"d", "c"})),
                                                            del(atom(task, "clear", {"c"}))}));
  EXPECT_EQ(first.side_effect_delay, std::optional<Time>(2.0));
  const FailureRule& second = settings.failures[1];
  EXPECT_FALSE(second.occurrence);
  EXPECT_EQ(second.probability, 0.25);
  EXPECT_EQ(second.mode, FailureRule::Mode::kHang);
  EXPECT_FALSE(second.effects);
  EXPECT_TRUE(second.side_effects.empty());
  EXPECT_FALSE(second.side_effect_delay);

  EXPECT_EQ(settings.random_events.rate, 0.05);
  EXPECT_EQ(settings.random_events.candidates,
            (std::vector<GroundLiteral>{add(atom(task, "clear", {"r1"})),
                                        del(atom(task, "clear", {"r2"}))}));
}

TEST(ScenarioTest, WhatIsLeftOutKeepsTheDefaultsOfSimulationSettings) {
  const Scenario scenario = read_scenario_text(blocks_scenario(""), inline_file());
  const SimulationSettings defaults;
  EXPECT_EQ(scenario.settings.effectors, defaults.effectors);
  EXPECT_EQ(scenario.settings.seed, defaults.seed);
  EXPECT_TRUE(scenario.settings.actions.empty());
  EXPECT_TRUE(scenario.settings.failures.empty());
  EXPECT_TRUE(scenario.settings.events.empty());
  EXPECT_EQ(scenario.settings.random_events.rate, 0.0);
  EXPECT_FALSE(scenario.horizon);

  // An (:action) section sets only what it says.
  const Scenario partial =
      read_scenario_text(blocks_scenario("(:action move :timeout 3)"), inline_file());
  const ActionSettings& move = partial.settings.actions.at(action(*partial.task, "move"));
  EXPECT_EQ(move.duration, ActionSettings{}.duration);
  EXPECT_EQ(move.timeout, std::optional<Time>(3.0));
  EXPECT_TRUE(move.effect_delays.empty());
}

TEST(ScenarioTest, FailureEffectsDefaultByModeAndAcceptEveryListSpelling) {
  const Scenario scenario = read_scenario_text(blocks_scenario(R"(
  (:failure move :occurrence 1)
  (:failure move :occurrence 2 :mode partial :effects ())
  (:failure move :occurrence 3 :mode partial :effects (clear ?from))
  (:failure move :occurrence 4 :mode partial :effects (and (clear ?from) (not (clear ?to)))))"),
                                               inline_file());
  const bb::PlanningTask& task = *scenario.task;
  const auto& rules = scenario.settings.failures;
  ASSERT_EQ(rules.size(), 4u);
  EXPECT_EQ(rules[0].mode, FailureRule::Mode::kNothing);  // the default mode
  EXPECT_FALSE(rules[0].effects);
  EXPECT_EQ(rules[1].effects, some({}));
  const std::uint32_t clear_from = effect_index(task, "move", "clear", {"from"}, true);
  const std::uint32_t not_clear_to = effect_index(task, "move", "clear", {"to"}, false);
  EXPECT_EQ(rules[2].effects, some({clear_from}));
  EXPECT_EQ(rules[3].effects, some({clear_from, not_clear_to}));
}

TEST(ScenarioTest, SectionsComeInAnyOrderAndNamesIgnoreCase) {
  const Scenario scenario = read_scenario_text(R"(
(DEFINE (SCENARIO Mixed)
  (:failure MOVE :occurrence 1 :side-effect-delay 0.5 :mode SIDE-EFFECTS
     :side-effects (On D C))
  (:action Move :delay (CLEAR ?From) 0.25 :duration 2)
  (:PROBLEM "../domains/blocks/figure1.pddl")
  (:Domain "../domains/blocks/domain.pddl"))
)",
                                               inline_file());
  EXPECT_EQ(scenario.name, "Mixed");
  const bb::PlanningTask& task = *scenario.task;
  const bb::ActionId move = action(task, "move");
  EXPECT_EQ(scenario.settings.actions.at(move).duration, 2.0);
  EXPECT_EQ(scenario.settings.failures.at(0).side_effects,
            (std::vector<GroundLiteral>{add(atom(task, "on", {"d", "c"}))}));
}

// The other way round: a problem that declares its names in mixed case (as
// IPC problems do: `GroundStation2`, `Van1`) is referred to in any case.
TEST(ScenarioTest, MixedCaseDeclarationsAreFoundInAnyCase) {
  const Scenario scenario = read_scenario_text(R"(
(define (scenario courier)
  (:domain "../domains/courier/domain.hddl")
  (:problem "../domains/courier/ordered.hddl")
  (:action drive :duration 2)
  (:action PICKUP :duration 1)
  (:event 1.5 (and (not (parcelat parcela depot)) (PARCELAT ParcelA market))))
)",
                                               inline_file());
  const bb::PlanningTask& task = *scenario.task;
  EXPECT_EQ(scenario.settings.actions.at(action(task, "Drive")).duration, 2.0);
  EXPECT_EQ(scenario.settings.actions.at(action(task, "PickUp")).duration, 1.0);
  ASSERT_EQ(scenario.settings.events.size(), 1u);
  EXPECT_EQ(scenario.settings.events[0].changes,
            (std::vector<GroundLiteral>{del(atom(task, "ParcelAt", {"ParcelA", "Depot"})),
                                        add(atom(task, "ParcelAt", {"ParcelA", "Market"}))}));
}

TEST(ScenarioTest, SensedValuesAreStoredByIvarParameter) {
  const Scenario scenario = read_scenario_text(
      dinner_scenario("(:action ask :duration 2 :sense ?thing fondue)"), inline_file());
  const bb::PlanningTask& task = *scenario.task;
  const ActionSettings& ask = scenario.settings.actions.at(action(task, "ask"));
  EXPECT_EQ(ask.duration, 2.0);
  EXPECT_EQ(ask.sensed, (std::map<std::uint32_t, bb::ObjectId>{{1, object(task, "fondue")}}));
}

TEST(ScenarioTest, RelativePathsResolveAgainstTheScenarioFileNotTheWorkingDirectory) {
  const auto file = scenarios_dir() / "errors" / "relative.scenario";
  // Elsewhere, so a path taken relative to the working directory would miss;
  // restored even when reading throws, for the tests that follow.
  struct WorkingDirectory {
    std::filesystem::path previous = std::filesystem::current_path();
    WorkingDirectory() { std::filesystem::current_path(std::filesystem::temp_directory_path()); }
    ~WorkingDirectory() { std::filesystem::current_path(previous); }
  };
  const Scenario scenario = [&] {
    WorkingDirectory elsewhere;
    return read_scenario(file);
  }();
  EXPECT_EQ(scenario.domain_file, scenarios_dir().parent_path() / "domains/dinner/domain.hddl");
  EXPECT_EQ(scenario.problem_file, scenarios_dir().parent_path() / "domains/dinner/sandy.hddl");
  const bb::PlanningTask& task = *scenario.task;
  EXPECT_EQ(scenario.settings.actions.at(action(task, "ask")).sensed.at(1), object(task, "pizza"));
}

TEST(ScenarioTest, AnAbsolutePathIsTakenAsItIs) {
  const auto blocks = scenarios_dir().parent_path() / "domains" / "blocks";
  const Scenario scenario = read_scenario_text(
      "(define (scenario absolute) (:domain \"" + (blocks / "domain.pddl").string() +
          "\") (:problem " + (blocks / "sussman.pddl").string() + "))",
      "/nowhere/at/all.scenario");
  EXPECT_EQ(scenario.domain_file, blocks / "domain.pddl");
  EXPECT_EQ(scenario.problem_file, blocks / "sussman.pddl");
}

}  // namespace
}  // namespace ipem::sim

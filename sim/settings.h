#pragma once
// What a simulated run is made of: a scenario's content as a plain struct.
// Everything has a default, so `SimulationSettings{}` is a world with one
// effector where every action takes 1.0, lands all its effects at the end,
// never fails and nothing else happens. Scenario files will fill this struct;
// the simulator never reads text.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "blackboard/schema.h"
#include "sim/effector.h"
#include "sim/world.h"

namespace ipem::sim {

// How one action schema behaves when executed.
struct ActionSettings {
  // From start to kFinished. Must be > 0 so every step takes time.
  Time duration = 1.0;
  // Effect index (into ActionSchema::effects) -> delay after start, in
  // [0, duration]. An effect not listed lands at `duration`. Effects with the
  // same delay land together, as one PDDL effect (deletes before adds).
  std::map<std::uint32_t, Time> effect_delays;
  // What timeout() answers; none means 2 x duration.
  std::optional<Time> timeout;
  // Ivar parameter index -> the object the world reveals for it (the dinner
  // domain's `ask`: what Sandy likes). An Ivar the executive leaves unbound
  // needs an entry; when it has one, the world's value wins over whatever the
  // executive guessed for that parameter (what Sandy likes is up to Sandy).
  std::map<std::uint32_t, blackboard::ObjectId> sensed;
};

// A way for an execution to go wrong. Rules are tried in order at every
// start of `action`; the first that matches decides.
struct FailureRule {
  enum class Mode : std::uint8_t {
    kNothing,      // no effect at all, then kFailed at the duration
    kPartial,      // only `effects` land (default none), then kFailed
    kSideEffects,  // `effects` (default all) and `side_effects`, then kFailed:
                   // the manipulator that bumps into d and r1 (paper 4)
    kHang,         // `effects` (default all) land, and then nothing: neither
                   // kFinished nor kFailed; only the time-out catches it
  };
  blackboard::ActionId action = 0;
  // The n-th start of `action` (1-based, counting every accepted start). When
  // none, the rule matches each start with `probability`, drawn from the
  // run's seed.
  std::optional<std::uint32_t> occurrence;
  double probability = 0.0;
  Mode mode = Mode::kNothing;
  // Which of the action's effects land (effect indices); see Mode.
  std::optional<std::vector<std::uint32_t>> effects;
  std::vector<GroundLiteral> side_effects;
  // When the side effects land after start; none means at the duration.
  std::optional<Time> side_effect_delay;
};

// Changes at a fixed time that no execution causes (the mischievous baby).
struct ScheduledEvent {
  Time time = 0;
  std::vector<GroundLiteral> changes;  // one PDDL effect: deletes first
};

// A Poisson process of exogenous changes: on average `rate` per unit of
// time, each one candidate chosen uniformly. rate 0 turns it off.
struct RandomEvents {
  double rate = 0.0;
  std::vector<GroundLiteral> candidates;
};

struct SimulationSettings {
  std::size_t effectors = 1;
  std::map<blackboard::ActionId, ActionSettings> actions;  // absent: defaults
  std::vector<FailureRule> failures;
  std::vector<ScheduledEvent> events;
  RandomEvents random_events;
  // Seeds both random streams (failures and random events). They are
  // separate streams, so how often the executive calls advance_until never
  // changes which random events happen, only when starts happen does.
  std::uint64_t seed = 0;
};

// Throws std::invalid_argument naming the first thing in `settings` that
// does not fit `task`: unknown action or effect index, a delay outside
// [0, duration], a non-Ivar `sensed` entry, a bad ground atom, a negative
// rate or time, a probability outside [0, 1], zero effectors.
void validate(const blackboard::PlanningTask& task, const SimulationSettings& settings);

}  // namespace ipem::sim

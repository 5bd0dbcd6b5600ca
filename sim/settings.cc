#include "sim/settings.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ipem::sim {

namespace bb = ipem::blackboard;

namespace {

[[noreturn]] void fail(const std::string& message) {
  throw std::invalid_argument("simulation settings: " + message);
}

void check_time(Time t, const std::string& what) {
  if (!std::isfinite(t) || t < 0) fail(what + " must be a finite time >= 0");
}

void check_atom(const bb::PlanningTask& task, const bb::GroundAtom& atom,
                const std::string& where) {
  if (atom.predicate >= task.domain.predicates.size()) fail(where + ": unknown predicate");
  const bb::Predicate& predicate = task.domain.predicates[atom.predicate];
  if (atom.args.size() != predicate.parameters.size()) {
    fail(where + ": (" + task.domain.symbols.name(predicate.name) + ") takes " +
         std::to_string(predicate.parameters.size()) + " arguments");
  }
  for (bb::ObjectId arg : atom.args) {
    if (arg >= task.problem.objects.size()) fail(where + ": unknown object");
  }
}

void check_literals(const bb::PlanningTask& task, const std::vector<GroundLiteral>& literals,
                    const std::string& where) {
  for (const GroundLiteral& literal : literals) check_atom(task, literal.atom, where);
}

std::string action_name(const bb::PlanningTask& task, bb::ActionId action) {
  return "action " + task.domain.symbols.name(task.domain.actions[action].name);
}

void check_effects(const bb::ActionSchema& schema, const std::vector<std::uint32_t>& effects,
                   const std::string& where) {
  for (std::uint32_t index : effects) {
    if (index >= schema.effects.size()) fail(where + ": no effect " + std::to_string(index));
  }
}

}  // namespace

void validate(const bb::PlanningTask& task, const SimulationSettings& settings) {
  if (settings.effectors == 0) fail("at least one effector is needed");
  for (const auto& [action, behaviour] : settings.actions) {
    if (action >= task.domain.actions.size()) fail("unknown action " + std::to_string(action));
    const bb::ActionSchema& schema = task.domain.actions[action];
    const std::string where = action_name(task, action);
    if (!std::isfinite(behaviour.duration) || behaviour.duration <= 0) {
      fail(where + ": duration must be > 0");
    }
    for (const auto& [effect, delay] : behaviour.effect_delays) {
      if (effect >= schema.effects.size()) fail(where + ": no effect " + std::to_string(effect));
      check_time(delay, where + ": effect delay");
      if (delay > behaviour.duration) fail(where + ": effect delay after the duration");
    }
    if (behaviour.timeout) check_time(*behaviour.timeout, where + ": timeout");
    for (const auto& [parameter, object] : behaviour.sensed) {
      if (std::find(schema.ivars.begin(), schema.ivars.end(), parameter) == schema.ivars.end()) {
        fail(where + ": parameter " + std::to_string(parameter) + " is not an Ivar");
      }
      if (object >= task.problem.objects.size() ||
          !task.domain.fits(task.problem.objects[object].types,
                            schema.parameters[parameter].type)) {
        fail(where + ": sensed value does not fit parameter " + std::to_string(parameter));
      }
    }
  }
  for (const FailureRule& rule : settings.failures) {
    if (rule.action >= task.domain.actions.size()) {
      fail("failure rule for unknown action " + std::to_string(rule.action));
    }
    const std::string where = "failure rule for " + action_name(task, rule.action);
    const bb::ActionSchema& schema = task.domain.actions[rule.action];
    if (rule.occurrence && *rule.occurrence == 0) fail(where + ": occurrences count from 1");
    if (!rule.occurrence && !(rule.probability >= 0 && rule.probability <= 1)) {
      fail(where + ": probability must be in [0, 1]");
    }
    if (rule.effects) check_effects(schema, *rule.effects, where);
    check_literals(task, rule.side_effects, where);
    if (rule.side_effect_delay) {
      check_time(*rule.side_effect_delay, where + ": side effect delay");
      auto found = settings.actions.find(rule.action);
      Time duration = found == settings.actions.end() ? 1.0 : found->second.duration;
      if (*rule.side_effect_delay > duration) fail(where + ": side effect after the duration");
    }
  }
  for (const ScheduledEvent& event : settings.events) {
    check_time(event.time, "event time");
    check_literals(task, event.changes, "event");
  }
  if (!std::isfinite(settings.random_events.rate) || settings.random_events.rate < 0) {
    fail("random event rate must be >= 0");
  }
  if (settings.random_events.rate > 0 && settings.random_events.candidates.empty()) {
    fail("random events need candidates");
  }
  check_literals(task, settings.random_events.candidates, "random event");
}

}  // namespace ipem::sim

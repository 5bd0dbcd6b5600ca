#include "sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "sim/random.h"

namespace ipem::sim {

namespace bb = ipem::blackboard;

namespace {

// Keeps the event stream apart from the failure stream for the same seed.
constexpr std::uint64_t kEventStream = 0x9e3779b97f4a7c15ULL;

const char* mode_reason(FailureRule::Mode mode) {
  switch (mode) {
    case FailureRule::Mode::kNothing:
      return "the action had no effect";
    case FailureRule::Mode::kPartial:
      return "the action achieved only part of its effects";
    case FailureRule::Mode::kSideEffects:
      return "the action had side effects";
    case FailureRule::Mode::kHang:
      return "the action hangs";
  }
  return "";
}

}  // namespace

Simulator::Simulator(const bb::PlanningTask& task, SimulationSettings settings)
    : task_(task),
      settings_(std::move(settings)),
      failure_engine_(settings_.seed),
      event_engine_(settings_.seed ^ kEventStream) {
  validate(task_, settings_);
  world_ = World(task_.problem);
  busy_.assign(settings_.effectors, false);
  for (std::size_t i = 0; i < settings_.events.size(); ++i) {
    const ScheduledEvent& scheduled = settings_.events[i];
    Event event;
    event.changes = scheduled.changes;
    queue_.emplace(EventKey{scheduled.time, 0, i, 0}, std::move(event));
  }
  schedule_random(0);
}

std::size_t Simulator::free_effectors() const {
  return static_cast<std::size_t>(std::count(busy_.begin(), busy_.end(), false));
}

const ActionSettings& Simulator::action_settings(bb::ActionId action) const {
  static const ActionSettings kDefaults;
  auto found = settings_.actions.find(action);
  return found == settings_.actions.end() ? kDefaults : found->second;
}

Time Simulator::timeout(bb::ActionId action) const {
  if (action >= task_.domain.actions.size()) {
    throw std::invalid_argument("timeout: unknown action " + std::to_string(action));
  }
  const ActionSettings& behaviour = action_settings(action);
  return behaviour.timeout.value_or(2 * behaviour.duration);
}

StartResult Simulator::refuse(StartStatus status, std::string message) const {
  StartResult result;
  result.status = status;
  result.message = std::move(message);
  return result;
}

std::optional<std::string> Simulator::bind(const GroundAction& action,
                                           std::vector<bb::ObjectId>& args) const {
  const bb::ActionSchema& schema = task_.domain.actions[action.action];
  const std::string name = task_.domain.symbols.name(schema.name);
  if (action.args.size() != schema.parameters.size()) {
    return "(" + name + ") takes " + std::to_string(schema.parameters.size()) + " arguments, not " +
           std::to_string(action.args.size());
  }
  const ActionSettings& behaviour = action_settings(action.action);
  args.assign(schema.parameters.size(), 0);
  for (std::uint32_t i = 0; i < schema.parameters.size(); ++i) {
    const std::string parameter =
        "parameter ?" + task_.domain.symbols.name(schema.parameters[i].name) + " of (" + name + ")";
    auto sensed = behaviour.sensed.find(i);
    if (sensed != behaviour.sensed.end()) {
      args[i] = sensed->second;  // the world's answer wins over the executive's guess
      continue;
    }
    if (!action.args[i]) {
      bool ivar = std::find(schema.ivars.begin(), schema.ivars.end(), i) != schema.ivars.end();
      return parameter + (ivar ? " is an Ivar the simulation has no sensed value for"
                               : " is unbound and is not an Ivar");
    }
    bb::ObjectId object = *action.args[i];
    if (object >= task_.problem.objects.size()) {
      return parameter + ": no object " + std::to_string(object);
    }
    if (!task_.domain.fits(task_.problem.objects[object].types, schema.parameters[i].type)) {
      return parameter + ": " + task_.domain.symbols.name(task_.problem.objects[object].name) +
             " has the wrong type";
    }
    args[i] = object;
  }
  return std::nullopt;
}

const FailureRule* Simulator::draw_failure(bb::ActionId action, std::uint32_t occurrence) {
  for (const FailureRule& rule : settings_.failures) {
    if (rule.action != action) continue;
    if (rule.occurrence) {
      if (*rule.occurrence == occurrence) return &rule;
      continue;
    }
    // Every probability rule reached consumes one draw, whatever the world
    // looks like, so the failure stream depends only on the starts.
    if (uniform_unit(failure_engine_) < rule.probability) return &rule;
  }
  return nullptr;
}

StartResult Simulator::start(const GroundAction& action) {
  if (action.action >= task_.domain.actions.size()) {
    return refuse(StartStatus::kUnknownAction, "no action " + std::to_string(action.action));
  }
  std::vector<bb::ObjectId> args;
  if (auto error = bind(action, args)) return refuse(StartStatus::kBadArguments, *error);
  auto free = std::find(busy_.begin(), busy_.end(), false);
  if (free == busy_.end()) {
    return refuse(StartStatus::kNoFreeEffector,
                  "all " + std::to_string(busy_.size()) + " effectors are busy");
  }
  const std::uint32_t occurrence = ++starts_[action.action];
  const FailureRule* failure = draw_failure(action.action, occurrence);
  const auto unmet_condition =
      unmet(task_, task_.domain.actions[action.action].precondition, args, world_);

  StartResult result;
  result.execution = next_execution_++;
  result.effector = static_cast<std::size_t>(free - busy_.begin());
  *free = true;
  running_.emplace(result.execution, Running{result.effector, args});
  schedule_execution(
      result.execution, action, args, failure, !unmet_condition,
      unmet_condition ? "precondition does not hold at start: " + *unmet_condition : std::string());
  return result;
}

void Simulator::schedule_execution(ExecutionId id, const GroundAction& action,
                                   const std::vector<bb::ObjectId>& args,
                                   const FailureRule* failure, bool preconditions_hold,
                                   const std::string& unmet_reason) {
  const bb::ActionSchema& schema = task_.domain.actions[action.action];
  const ActionSettings& behaviour = action_settings(action.action);
  using Mode = FailureRule::Mode;

  std::vector<std::uint32_t> landing;
  if (preconditions_hold) {
    std::vector<std::uint32_t> all(schema.effects.size());
    for (std::uint32_t i = 0; i < all.size(); ++i) all[i] = i;
    if (!failure) {
      landing = all;
    } else if (failure->mode == Mode::kPartial) {
      landing = failure->effects.value_or(std::vector<std::uint32_t>{});
    } else if (failure->mode != Mode::kNothing) {
      landing = failure->effects.value_or(all);
    }
    std::sort(landing.begin(), landing.end());
    landing.erase(std::unique(landing.begin(), landing.end()), landing.end());
  }

  std::map<Time, std::vector<GroundLiteral>> batches;
  for (std::uint32_t index : landing) {
    auto delay = behaviour.effect_delays.find(index);
    Time at = now_ + (delay == behaviour.effect_delays.end() ? behaviour.duration : delay->second);
    const bb::Literal& effect = schema.effects[index];
    batches[at].push_back({ground(effect.atom, args), effect.positive});
  }
  bool first = true;
  for (auto& [at, changes] : batches) {
    Event event;
    event.execution = id;
    event.changes = std::move(changes);
    event.sense = first && !schema.ivars.empty();
    first = false;
    queue_.emplace(EventKey{at, 2, id, 0}, std::move(event));
  }
  if (preconditions_hold && failure && failure->mode == Mode::kSideEffects) {
    Event event;
    event.execution = id;
    event.changes = failure->side_effects;
    queue_.emplace(
        EventKey{now_ + failure->side_effect_delay.value_or(behaviour.duration), 2, id, 1},
        std::move(event));
  }
  if (preconditions_hold && failure && failure->mode == Mode::kHang) return;
  Event end;
  end.execution = id;
  end.end = preconditions_hold && !failure ? End::kFinished : End::kFailed;
  end.reason = !preconditions_hold ? unmet_reason : failure ? mode_reason(failure->mode) : "";
  queue_.emplace(EventKey{now_ + behaviour.duration, 2, id, 2}, std::move(end));
}

void Simulator::schedule_random(Time after) {
  const RandomEvents& random = settings_.random_events;
  if (random.rate <= 0) return;
  Time at = after + exponential(event_engine_, random.rate);
  Event event;
  event.changes = {random.candidates[uniform_index(event_engine_, random.candidates.size())]};
  event.random = true;
  queue_.emplace(EventKey{at, 1, random_draws_++, 0}, std::move(event));
}

bool Simulator::cancel(ExecutionId execution) {
  auto found = running_.find(execution);
  if (found == running_.end()) return false;
  busy_[found->second.effector] = false;
  running_.erase(found);
  std::erase_if(queue_, [&](const auto& entry) {
    return std::get<1>(entry.first) == 2 && std::get<2>(entry.first) == execution;
  });
  return true;
}

void Simulator::inject(std::vector<GroundLiteral> changes) {
  for (const GroundLiteral& change : changes) {
    const bb::GroundAtom& atom = change.atom;
    if (atom.predicate >= task_.domain.predicates.size())
      throw std::invalid_argument("inject: unknown predicate id " + std::to_string(atom.predicate));
    if (atom.args.size() != task_.domain.predicates[atom.predicate].parameters.size())
      throw std::invalid_argument("inject: wrong arity for " + describe(task_, atom));
    for (bb::ObjectId object : atom.args)
      if (object >= task_.problem.objects.size())
        throw std::invalid_argument("inject: unknown object id " + std::to_string(object));
  }
  Event event;
  event.changes = std::move(changes);
  // After the scenario's own events at the same time (class 0, by index).
  queue_.emplace(EventKey{now_, 0, settings_.events.size() + injections_++, 0}, std::move(event));
}

bool Simulator::fail_now(ExecutionId execution, std::string reason) {
  if (!running_.contains(execution)) return false;
  std::erase_if(queue_, [&](const auto& entry) {
    return std::get<1>(entry.first) == 2 && std::get<2>(entry.first) == execution;
  });
  Event end;
  end.execution = execution;
  end.end = End::kFailed;
  end.reason = std::move(reason);
  queue_.emplace(EventKey{now_, 2, execution, 2}, std::move(end));
  return true;
}

std::vector<ExecutionId> Simulator::running_executions() const {
  std::vector<ExecutionId> out;
  for (const auto& [id, running] : running_) out.push_back(id);
  return out;
}

std::optional<Time> Simulator::next_event_time() const {
  if (queue_.empty()) return std::nullopt;
  return std::get<0>(queue_.begin()->first);
}

std::vector<Observation> Simulator::advance_until(Time until) {
  if (!std::isfinite(until) || until < now_) {
    throw std::invalid_argument("advance_until: " + std::to_string(until) +
                                " is not a finite time at or after now (" + std::to_string(now_) +
                                ")");
  }
  std::vector<Observation> out;
  while (!queue_.empty() && std::get<0>(queue_.begin()->first) <= until) {
    auto node = queue_.extract(queue_.begin());
    now_ = std::get<0>(node.key());
    process(node.key(), node.mapped(), out);
  }
  now_ = until;
  return out;
}

void Simulator::process(const EventKey& key, Event& event, std::vector<Observation>& out) {
  const Time at = std::get<0>(key);
  if (event.sense) {
    Observation sensed;
    sensed.kind = Observation::Kind::kSensed;
    sensed.time = at;
    sensed.execution = event.execution;
    sensed.bindings = running_.at(*event.execution).args;
    out.push_back(std::move(sensed));
  }
  for (GroundLiteral& change : world_.apply(event.changes)) {
    Observation fact;
    fact.kind = change.positive ? Observation::Kind::kFactAdded : Observation::Kind::kFactDeleted;
    fact.time = at;
    fact.execution = event.execution;
    fact.fact = std::move(change.atom);
    out.push_back(std::move(fact));
  }
  if (event.end != End::kNone) {
    auto running = running_.find(*event.execution);
    busy_[running->second.effector] = false;
    running_.erase(running);
    Observation end;
    end.kind =
        event.end == End::kFinished ? Observation::Kind::kFinished : Observation::Kind::kFailed;
    end.time = at;
    end.execution = event.execution;
    end.reason = std::move(event.reason);
    out.push_back(std::move(end));
  }
  if (event.random) schedule_random(at);
}

}  // namespace ipem::sim

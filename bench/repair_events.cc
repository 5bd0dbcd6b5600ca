#include "bench/repair_events.h"

#include <algorithm>
#include <array>
#include <random>
#include <utility>

namespace ipem::bench {

namespace bb = blackboard;

namespace {

constexpr std::array<EventKind, 4> kKinds{EventKind::kMove, EventKind::kFail, EventKind::kHang,
                                          EventKind::kPartial};

std::string action_text(const bb::PlanningTask& task, const sim::GroundAction& action) {
  std::string text = "(" + task.domain.symbols.name(task.domain.actions[action.action].name);
  for (const std::optional<bb::ObjectId>& arg : action.args)
    text += " " + (arg ? object_name(task, *arg) : std::string("?"));
  return text + ")";
}

}  // namespace

std::string_view event_name(EventKind kind) {
  switch (kind) {
    case EventKind::kMove:
      return "move";
    case EventKind::kFail:
      return "fail";
    case EventKind::kHang:
      return "hang";
    case EventKind::kPartial:
      return "partial";
  }
  return "?";
}

std::optional<EventKind> event_named(std::string_view name) {
  for (EventKind kind : kKinds)
    if (event_name(kind) == name) return kind;
  return std::nullopt;
}

std::span<const EventKind> all_event_kinds() { return kKinds; }

std::string event_names() {
  std::string names;
  for (EventKind kind : kKinds)
    names += (names.empty() ? "" : ", ") + std::string(event_name(kind));
  return names;
}

FaultyWorld::FaultyWorld(const bb::PlanningTask& task, sim::SimulationSettings settings,
                         std::function<void()> on_event)
    : task_(task), simulator_(task, std::move(settings)), on_event_(std::move(on_event)) {}

std::size_t FaultyWorld::free_effectors() const {
  if (move_pending_) return 0;
  const std::size_t free = simulator_.free_effectors();
  return free > stalled_.size() ? free - stalled_.size() : 0;
}

sim::StartResult FaultyWorld::start(const sim::GroundAction& action) {
  if (free_effectors() == 0) {
    sim::StartResult refused;
    refused.status = sim::StartStatus::kNoFreeEffector;
    refused.message = "every effector is busy";
    return refused;
  }
  const sim::StartResult result = simulator_.start(action);
  if (!result.started()) return result;
  ++starts_;
  if (fault_ && *fault_ != EventKind::kMove && target_ == 0 && starts_ == fault_start_) {
    target_ = result.execution;
    target_action_ = action;
    target_args_.clear();
    for (const std::optional<bb::ObjectId>& arg : action.args)
      target_args_.push_back(arg.value_or(0));
    const auto settings = simulator_.settings().actions.find(action.action);
    const sim::Time duration =
        settings != simulator_.settings().actions.end() ? settings->second.duration : 1.0;
    fault_time_ = now() + duration / 2;
    target_deadline_ = now() + simulator_.timeout(action.action);
  }
  return result;
}

sim::Time FaultyWorld::timeout(bb::ActionId action) const { return simulator_.timeout(action); }

bool FaultyWorld::cancel(sim::ExecutionId execution) {
  if (stalled_.erase(execution)) return true;
  return simulator_.cancel(execution);
}

std::optional<sim::Time> FaultyWorld::next_event_time() const {
  std::optional<sim::Time> next = simulator_.next_event_time();
  if (target_ != 0 && !fault_done_ && (!next || fault_time_ < *next)) next = fault_time_;
  return next;
}

std::vector<sim::Observation> FaultyWorld::advance_until(sim::Time until) {
  std::vector<sim::Observation> out;
  if (target_ != 0 && !fault_done_ && fault_time_ <= until) {
    out = simulator_.advance_until(fault_time_);
    apply_fault(out);
  }
  std::vector<sim::Observation> rest = simulator_.advance_until(until);
  out.insert(out.end(), rest.begin(), rest.end());
  if (move_pending_) {
    move_pending_ = false;
    deliver();
  } else if (fault_done_ && (*fault_ == EventKind::kHang || *fault_ == EventKind::kPartial) &&
             until >= target_deadline_) {
    deliver();
  }
  return out;
}

void FaultyWorld::apply_fault(std::vector<sim::Observation>& out) {
  fault_done_ = true;
  const std::string action = action_text(task_, target_action_);
  if (*fault_ == EventKind::kFail) {
    simulator_.fail_now(target_, "the benchmark made it fail half-way");
    std::vector<sim::Observation> failed = simulator_.advance_until(fault_time_);
    out.insert(out.end(), failed.begin(), failed.end());
    fault_text_ = action + " failed half-way";
    deliver();
    return;
  }
  // Hang or partial: the simulator ends the execution (nothing more of it
  // lands) but the executive is never told; the effector stays taken until
  // the executive gives up on it (cancel, at the time-out).
  simulator_.fail_now(target_, "stalled");
  stalled_.insert(target_);
  std::vector<sim::GroundLiteral> landed;
  if (*fault_ == EventKind::kPartial) {
    std::vector<sim::GroundLiteral> adds;
    for (const bb::Literal& effect : task_.domain.actions[target_action_.action].effects)
      if (effect.positive) adds.push_back({sim::ground(effect.atom, target_args_), true});
    std::mt19937 random(fault_seed_);
    if (adds.size() == 1) landed = adds;
    while (adds.size() > 1 && (landed.empty() || landed.size() == adds.size())) {
      landed.clear();
      for (const sim::GroundLiteral& add : adds)
        if (std::bernoulli_distribution(0.5)(random)) landed.push_back(add);
    }
    if (!landed.empty()) simulator_.inject(landed);
  }
  for (sim::Observation& observation : simulator_.advance_until(fault_time_)) {
    if (observation.execution == target_ && observation.kind == sim::Observation::Kind::kFailed)
      continue;  // the end nobody hears of
    // What the injection landed is the stalled execution's doing.
    if (!observation.execution) observation.execution = target_;
    out.push_back(std::move(observation));
  }
  fault_text_ = action + " stalled half-way";
  if (*fault_ == EventKind::kPartial) {
    fault_text_ += landed.empty() ? ", having landed nothing" : " after landing";
    for (const sim::GroundLiteral& literal : landed)
      fault_text_ += " " + sim::describe(task_, literal.atom);
  }
}

void FaultyWorld::deliver() {
  if (delivered_) return;
  delivered_ = true;
  if (on_event_) on_event_();
}

std::optional<std::string> FaultyWorld::failure() const {
  if (stop_why_.empty()) return std::nullopt;
  if (stop_deadline_ && std::chrono::steady_clock::now() < *stop_deadline_) return std::nullopt;
  return stop_why_;
}

void FaultyWorld::arm_fault(EventKind kind, std::uint64_t nth, std::uint32_t seed) {
  fault_ = kind;
  fault_start_ = starts_ + nth;
  fault_seed_ = seed;
}

void FaultyWorld::inject(const WorldEvent& event) {
  std::vector<sim::GroundLiteral> changes;
  for (const bb::GroundAtom& atom : event.removed) changes.push_back({atom, false});
  for (const bb::GroundAtom& atom : event.added) changes.push_back({atom, true});
  simulator_.inject(std::move(changes));
  move_pending_ = true;
}

void FaultyWorld::stop_at(std::optional<std::chrono::steady_clock::time_point> deadline,
                          std::string why) {
  stop_deadline_ = deadline;
  stop_why_ = std::move(why);
}

}  // namespace ipem::bench

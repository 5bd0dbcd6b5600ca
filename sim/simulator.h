#pragma once
// A simulated world behind the Effector interface, so an executive can be
// tested against durations, parallel effectors, failures, hangs, the
// mischievous baby and sensing without a robot (paper 3.3 and 4). Everything
// that happens is an event on one queue; the clock jumps from event to
// event, so a run is exact and, for a seed, identical on every machine.
//
// Semantics chosen here:
// - Preconditions are checked when an action starts, against the world at
//   that moment, because that is when the planner judged the step ready
//   (paper 3.3). If they do not hold, the execution achieves nothing and
//   reports kFailed at its duration, the reason naming the first unmet
//   condition; the effector is busy meanwhile, as a real one trying and
//   giving up would be. Once started, effects land at their delays whatever
//   the world did in between: the world is not a planner and does not
//   re-check.
// - Only real changes are observed: adding a true atom or deleting a false
//   one produces no observation.
// - Ties at the same time come in this order: scheduled events (in settings
//   order), random events, then executions by id; within an execution its
//   sensing, its effects (deletes first), its side effects, then kFinished or
//   kFailed.
// - Sensing: an action with Ivars reveals their values (ActionSettings::
//   sensed) with the first of its effects that lands, just before those
//   facts; an execution that lands nothing reveals nothing.

#include <cstdint>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "blackboard/schema.h"
#include "sim/effector.h"
#include "sim/settings.h"
#include "sim/world.h"

namespace ipem::sim {

class Simulator : public Effector {
 public:
  // `task` must outlive the simulator. Throws std::invalid_argument when
  // `settings` does not fit `task` (see validate()).
  Simulator(const blackboard::PlanningTask& task, SimulationSettings settings);

  Time now() const override { return now_; }
  std::size_t effector_count() const override { return busy_.size(); }
  std::size_t free_effectors() const override;
  StartResult start(const GroundAction& action) override;
  Time timeout(blackboard::ActionId action) const override;
  bool cancel(ExecutionId execution) override;
  std::optional<Time> next_event_time() const override;
  std::vector<Observation> advance_until(Time until) override;

  // A hand in the world from outside the scenario (a person at `ipem run
  // --interactive`, a test): `changes` happen now as one exogenous event,
  // reported by the next advance_until. Throws std::invalid_argument for an
  // atom that names an unknown predicate or object or has the wrong arity.
  void inject(std::vector<GroundLiteral> changes);
  // Makes a running execution give up now: its effects still to come never
  // land, and kFailed with `reason` comes with the next advance_until. False
  // when it is not running.
  bool fail_now(ExecutionId execution, std::string reason);
  // The executions running now, ascending.
  std::vector<ExecutionId> running_executions() const;

  // The true state, for tests and for a scenario's report; an executive must
  // not look.
  const World& world() const { return world_; }
  const SimulationSettings& settings() const { return settings_; }

 private:
  // (time, class, major, minor): class 0 scheduled, 1 random, 2 execution;
  // major the settings index, the random draw or the ExecutionId; minor the
  // part of an execution (0 effects, 1 side effects, 2 end).
  using EventKey = std::tuple<Time, int, std::uint64_t, int>;
  enum class End : std::uint8_t { kNone, kFinished, kFailed };
  struct Event {
    std::optional<ExecutionId> execution;
    std::vector<GroundLiteral> changes;
    bool sense = false;   // report the execution's bindings first
    bool random = false;  // draw the next random event when done
    End end = End::kNone;
    std::string reason;
  };
  struct Running {
    std::size_t effector = 0;
    std::vector<blackboard::ObjectId> args;  // Ivars bound
  };

  StartResult refuse(StartStatus status, std::string message) const;
  std::optional<std::string> bind(const GroundAction& action,
                                  std::vector<blackboard::ObjectId>& args) const;
  const FailureRule* draw_failure(blackboard::ActionId action, std::uint32_t occurrence);
  void schedule_execution(ExecutionId id, const GroundAction& action,
                          const std::vector<blackboard::ObjectId>& args, const FailureRule* failure,
                          bool preconditions_hold, const std::string& unmet_reason);
  void schedule_random(Time after);
  void process(const EventKey& key, Event& event, std::vector<Observation>& out);
  const ActionSettings& action_settings(blackboard::ActionId action) const;

  const blackboard::PlanningTask& task_;
  SimulationSettings settings_;
  World world_;
  Time now_ = 0;
  std::vector<bool> busy_;  // per effector
  std::map<EventKey, Event> queue_;
  std::map<ExecutionId, Running> running_;
  std::map<blackboard::ActionId, std::uint32_t> starts_;  // occurrences so far
  ExecutionId next_execution_ = 1;
  std::uint64_t random_draws_ = 0;
  std::uint64_t injections_ = 0;
  std::mt19937_64 failure_engine_;
  std::mt19937_64 event_engine_;
};

}  // namespace ipem::sim

#pragma once
// The execution interface: the world as an executive sees it (paper 3.3).
// The executive never reads the world's state; it starts ground actions on
// effectors (the paper's manipulators) and learns what happened only from
// observations, the way IPEM's CWD learns from sensors. An `Effector` is
// abstract so the same executive drives the simulator (sim/simulator.h) in
// tests and, implemented by a user, a real system.
//
// Time is a plain number on the implementation's clock (seconds, ticks: the
// executive never needs the unit). It only moves when the executive calls
// `advance_until`, so a simulated run is reproducible and a real one can map
// the call onto "wait until then and drain the sensors".

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "blackboard/schema.h"

namespace ipem::sim {

using Time = double;
// Identifies one start of an action, unique over a run; never reused, so an
// observation arriving late can always be matched to its step.
using ExecutionId = std::uint64_t;

// An action to execute: the schema and one argument per parameter. An Ivar
// parameter (ActionSchema::ivars) may be left empty: its value is what the
// world reveals, reported by a kSensed observation. Any other parameter must
// be bound; the planner only executes actions whose non-Ivar bindings are
// fixed (paper 3.3, "ready for execution").
struct GroundAction {
  blackboard::ActionId action = 0;
  std::vector<std::optional<blackboard::ObjectId>> args;
};

// Something the executive learns, stamped with the time it happened. Facts
// carry the execution that caused them, or none for an exogenous change (the
// mischievous baby), because the monitor treats the two differently: an
// expected effect extends a range, a surprise may excise one.
struct Observation {
  enum class Kind : std::uint8_t {
    kFactAdded,    // `fact` became true
    kFactDeleted,  // `fact` became false
    kSensed,       // `bindings` holds every argument of `execution`, Ivars bound
    kFinished,     // `execution` ended as intended; its effector is free
    kFailed,       // `execution` gave up; its effector is free; see `reason`
  };
  Kind kind = Kind::kFactAdded;
  Time time = 0;
  std::optional<ExecutionId> execution;        // none: an exogenous change
  blackboard::GroundAtom fact;                 // kFactAdded, kFactDeleted
  std::vector<blackboard::ObjectId> bindings;  // kSensed
  std::string reason;                          // kFailed
  friend bool operator==(const Observation&, const Observation&) = default;
};

// Why `start` did not start anything. Running out of effectors is a normal
// condition the executive waits out, so it is a status, not an exception.
enum class StartStatus : std::uint8_t {
  kStarted,
  kNoFreeEffector,  // every effector is busy; retry after a kFinished/kFailed
  kUnknownAction,   // the ActionId names no schema of the domain
  kBadArguments,    // wrong arity, an unknown or ill-typed object, an unbound
                    // non-Ivar parameter, or an Ivar the world cannot reveal
};

struct StartResult {
  StartStatus status = StartStatus::kStarted;
  ExecutionId execution = 0;  // from 1 when kStarted; 0 is never an id
  std::size_t effector = 0;   // which effector took it, when kStarted
  std::string message;        // why, when not kStarted
  bool started() const { return status == StartStatus::kStarted; }
};

class Effector {
 public:
  virtual ~Effector() = default;

  // The current time: no observation still to come is earlier than this.
  virtual Time now() const = 0;
  // How many actions can run at once; the executive plans parallel
  // execution against this (paper 4: a second manipulator could proceed).
  virtual std::size_t effector_count() const = 0;
  virtual std::size_t free_effectors() const = 0;

  // Starts `action` now on a free effector. Never throws for a refusal: the
  // status says why, the message says it for a person.
  virtual StartResult start(const GroundAction& action) = 0;

  // How long after its start an execution of `action` may still produce
  // effects. Paper 3.3: every executed action must time out, whether it
  // succeeded or not; the executive declares a step timed out when it has
  // seen neither kFinished nor kFailed by start + timeout. An action that
  // hangs is only ever caught this way. Throws std::invalid_argument for an
  // unknown action.
  virtual Time timeout(blackboard::ActionId action) const = 0;

  // Gives up on a running execution (after its time-out, say): nothing more
  // comes from it and its effector is free. Returns false when it was not
  // running. What it already changed in the world stays changed.
  virtual bool cancel(ExecutionId execution) = 0;

  // The time of the next thing that will happen, or none when nothing will
  // unless the executive starts something. Lets an executive jump the clock
  // instead of polling.
  virtual std::optional<Time> next_event_time() const = 0;

  // Moves the clock to `until` and returns everything that happened up to
  // and including it, in time order (ties in a fixed, documented order).
  // Throws std::invalid_argument when `until` is before now().
  virtual std::vector<Observation> advance_until(Time until) = 0;

  // Why the effector can no longer be used, once it cannot (the process
  // behind sim/process_effector.h died or stopped answering); none while it
  // works. A failed effector refuses every start and observes nothing more.
  virtual std::optional<std::string> failure() const { return std::nullopt; }
};

}  // namespace ipem::sim

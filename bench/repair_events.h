#pragma once
// The world events bench/repair_latency measures repair after, and the
// simulated world that makes them happen while the executive executes the
// plan (docs/performance.md, "Repair latency").
//
// Four kinds of event:
//   move     a third party moves one object no running action uses
//            (ProblemFamily::third_party_move), while the plan is ready;
//   fail     an action in progress gives up half-way: none of its effects
//            land, the end is reported (kFailed) at once;
//   hang     an action in progress stalls half-way: no effect lands and no
//            end is reported; the executive times it out at its time-out;
//   partial  an action in progress lands some of its effects half-way (a
//            random non-empty subset of its positive effects, a proper one
//            when it has two or more; none of its deletions) and then
//            stalls like a hung one. The world keeps every fact it had
//            before the action, so a plan still exists (the project's
//            domains have no negative preconditions on fluents); the effects
//            that landed are reported as the execution's own.
// The repair is timed from the moment the event reaches the executive: the
// move's and the failure's observations, the time-out of a hung or partly
// successful action.

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "bench/problem_family.h"
#include "sim/simulator.h"

namespace ipem::bench {

enum class EventKind : std::uint8_t { kMove, kFail, kHang, kPartial };

std::string_view event_name(EventKind kind);  // "move", "fail", "hang", "partial"
std::optional<EventKind> event_named(std::string_view name);
std::span<const EventKind> all_event_kinds();
std::string event_names();  // "move, fail, hang, partial"

// sim::Simulator with the benchmark's hand in it: a third party's change
// (inject) or one fault on the n-th action started (arm_fault), and a stop
// signal that ends the executive's run (failure()), for a time limit or
// once the measurement is done. Everything else is the simulator's, with
// the settings it is given: effects at the end of an action, preconditions
// checked at its start.
class FaultyWorld final : public sim::Effector {
 public:
  // `on_event` is called when the event is handed to the executive: just
  // before advance_until returns the observations that carry it (for a
  // hang, the call that reaches its time-out), with the plan as it was
  // before the event.
  FaultyWorld(const blackboard::PlanningTask& task, sim::SimulationSettings settings,
              std::function<void()> on_event);

  sim::Time now() const override { return simulator_.now(); }
  std::size_t effector_count() const override { return simulator_.effector_count(); }
  std::size_t free_effectors() const override;
  sim::StartResult start(const sim::GroundAction& action) override;
  sim::Time timeout(blackboard::ActionId action) const override;
  bool cancel(sim::ExecutionId execution) override;
  std::optional<sim::Time> next_event_time() const override;
  std::vector<sim::Observation> advance_until(sim::Time until) override;
  std::optional<std::string> failure() const override;

  // The `nth` action started from now on (1-based, counting every start)
  // fails, hangs or partly succeeds (not kMove); `seed` draws the effects of
  // a partial success.
  void arm_fault(EventKind kind, std::uint64_t nth, std::uint32_t seed);
  // The third party's change, now. No action starts before the executive
  // has observed it (free_effectors() is 0 until then).
  void inject(const WorldEvent& event);
  // What the fault did, once it happened ("(stack b1 b2) hung after
  // landing (on b1 b2)"); empty before.
  const std::string& fault_text() const { return fault_text_; }
  std::uint64_t starts() const { return starts_; }
  // Whether the action the fault hits has started.
  bool fault_started() const { return target_ != 0; }
  // The true state, for the third party.
  const WorldState& state() const { return simulator_.world().atoms(); }

  // failure() says `why` from the moment `deadline` passes, or from now on
  // when it is unset.
  void stop_at(std::optional<std::chrono::steady_clock::time_point> deadline, std::string why);

 private:
  void apply_fault(std::vector<sim::Observation>& out);
  void deliver();

  const blackboard::PlanningTask& task_;
  sim::Simulator simulator_;
  std::function<void()> on_event_;
  std::uint64_t starts_ = 0;

  std::optional<EventKind> fault_;
  std::uint64_t fault_start_ = 0;  // which start (starts_ value) it hits
  std::uint32_t fault_seed_ = 0;
  sim::ExecutionId target_ = 0;  // 0: not started yet
  sim::GroundAction target_action_;
  std::vector<blackboard::ObjectId> target_args_;
  sim::Time fault_time_ = 0;
  sim::Time target_deadline_ = 0;
  bool fault_done_ = false;
  std::set<sim::ExecutionId> stalled_;  // hung: they hold their effector until cancelled

  bool move_pending_ = false;
  bool delivered_ = false;
  std::string fault_text_;

  std::optional<std::chrono::steady_clock::time_point> stop_deadline_;
  std::string stop_why_;
};

}  // namespace ipem::bench

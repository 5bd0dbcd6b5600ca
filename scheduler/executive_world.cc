// The executive's side facing the world (scheduler/executive.h): what it
// reports reaches the blackboard as CWD events and step states, the plan is
// made to agree again with what the executive believes after carry-on
// backtracking, and the executive waits for the world, in simulated or
// real time.

#include <cmath>
#include <thread>
#include <utility>

#include "scheduler/executive.h"

namespace ipem::scheduler {

namespace bb = ipem::blackboard;

namespace {

std::string atom_text(const bb::PlanningTask& task, const bb::GroundAtom& atom) {
  const bb::Domain& domain = task.domain;
  std::string out = "(" + domain.symbols.name(domain.predicates[atom.predicate].name);
  for (bb::ObjectId object : atom.args)
    out += " " + domain.symbols.name(task.problem.objects[object].name);
  return out + ")";
}

}  // namespace

void Executive::resync() {
  const std::size_t mark = plan_->mark();
  for (bb::CwdFactId fact = 0; fact < plan_->cwd_slot_count(); ++fact)
    if (plan_->cwd_fact_alive(fact) && !believed_.contains(plan_->cwd_fact(fact))) {
      const bb::GroundAtom atom = plan_->cwd_fact(fact);
      plan_->remove_cwd_fact(atom);
    }
  for (const bb::GroundAtom& atom : believed_)
    if (!plan_->in_cwd(atom)) plan_->add_cwd_fact(atom);
  // Backtracking may have undone an execution the world is still carrying
  // out: the step is executing whatever the search thinks.
  for (auto& [id, running] : running_) {
    if (running.step == bb::kNoStep || !plan_->alive(running.step)) {
      running.step = bb::kNoStep;
      continue;
    }
    if (plan_->state(running.step) == bb::StepState::kUnexecuted) {
      std::vector<bb::RangeId> consumed(plan_->ranges_consumed_by(running.step).begin(),
                                        plan_->ranges_consumed_by(running.step).end());
      for (bb::RangeId range : consumed) plan_->remove_range(range);
      plan_->set_step_state(running.step, bb::StepState::kExecuting);
    }
  }
  if (scheduler_ && plan_->mark() != mark) scheduler_->rebase(mark);
}

void Executive::take_in(const std::vector<sim::Observation>& observations) {
  const std::size_t mark = plan_->mark();
  // The decisions that made the plan so far, reported before the world's
  // changes become part of the root the search goes on from.
  bool path_emitted = false;
  const auto before_change = [&] {
    if (!path_emitted) emit_path();
    path_emitted = true;
  };
  const auto time_out = [&](std::map<sim::ExecutionId, Running>::iterator it, std::string why) {
    const bb::StepId step = it->second.step;
    TraceEvent event;
    event.kind = TraceEvent::Kind::kTimedOut;
    event.execution = it->first;
    event.step = step;
    event.text = it->second.action + " " + why;
    if (step != bb::kNoStep && plan_->alive(step) &&
        plan_->state(step) == bb::StepState::kExecuting) {
      before_change();
      start_repair_clock();
      plan_->set_step_state(step, bb::StepState::kTimedOut);
    }
    running_.erase(it);
    emit(std::move(event));
  };
  for (const sim::Observation& observation : observations) {
    TraceEvent event;
    event.observation = observation;
    event.execution = observation.execution;
    const auto running =
        observation.execution ? running_.find(*observation.execution) : running_.end();
    const std::string cause =
        running != running_.end() ? " (by " + running->second.action + ")" : " (exogenous)";
    switch (observation.kind) {
      case sim::Observation::Kind::kFactAdded:
      case sim::Observation::Kind::kFactDeleted: {
        const bool added = observation.kind == sim::Observation::Kind::kFactAdded;
        start_repair_clock();
        ++observation_serial_;
        ++result_.observations;
        before_change();
        if (added) {
          believed_.insert(observation.fact);
          plan_->add_cwd_fact(observation.fact);
        } else {
          believed_.erase(observation.fact);
          plan_->remove_cwd_fact(observation.fact);
        }
        event.kind = TraceEvent::Kind::kObserved;
        event.text = (added ? "+" : "-") + atom_text(*task_, observation.fact) + cause;
        emit(std::move(event));
        break;
      }
      case sim::Observation::Kind::kSensed: {
        event.kind = TraceEvent::Kind::kSensed;
        std::string values;
        for (bb::ObjectId object : observation.bindings)
          values += " " + task_->domain.symbols.name(task_->problem.objects[object].name);
        event.text = "sensed" + values + cause;
        // The world answered the step's Ivars: ordinary variables from now
        // on, which the range from the answer in the CWD will bind.
        if (running != running_.end() && running->second.step != bb::kNoStep &&
            plan_->alive(running->second.step)) {
          const bb::StepId step = running->second.step;
          const auto& ivars = task_->domain.actions[plan_->schema(step)].ivars;
          for (std::uint32_t parameter : ivars)
            if (parameter < plan_->args(step).size() &&
                plan_->bindings().declared_ivar(plan_->args(step)[parameter])) {
              before_change();
              plan_->settle_ivar(plan_->args(step)[parameter]);
            }
        }
        emit(std::move(event));
        break;
      }
      case sim::Observation::Kind::kFinished:
      case sim::Observation::Kind::kFailed: {
        const bool finished = observation.kind == sim::Observation::Kind::kFinished;
        event.kind = finished ? TraceEvent::Kind::kFinished : TraceEvent::Kind::kFailed;
        event.text = (running != running_.end() ? running->second.action : std::string("?")) +
                     (finished ? " finished" : " failed: " + observation.reason);
        if (running != running_.end()) event.step = running->second.step;
        emit(std::move(event));
        // Nothing more will come of it: it times out now (paper 3.3.3).
        if (running != running_.end())
          time_out(running, finished ? "timed out: it finished" : "timed out: it failed");
        break;
      }
    }
  }
  // Executions that outlived their time-out: whatever they did is done.
  for (auto it = running_.begin(); it != running_.end();) {
    auto next = std::next(it);
    if (it->second.deadline <= effector_->now()) {
      effector_->cancel(it->first);
      time_out(it, "timed out: no end reported by its time-out");
    }
    it = next;
  }
  if (plan_->mark() != mark) {
    scheduler_->rebase(mark);
    wait_for_holds_again();
  }
}

void Executive::wait_for_holds_again() {
  if (!holds_taken_) return;
  holds_taken_ = false;
  scheduler_->set_wait_when_only_held(true);
}

void Executive::advance_to(sim::Time until) {
  if (until < effector_->now()) until = effector_->now();
  if (options_.realtime) {
    const auto due =
        wall_start_ +
        std::chrono::duration_cast<std::chrono::steady_clock::duration>(
            std::chrono::duration<double>((until - clock_start_) / options_.realtime_speed));
    std::this_thread::sleep_until(due);
  }
  take_in(effector_->advance_until(until));
}

bool Executive::wait_for_world() {
  std::optional<sim::Time> next = effector_->next_event_time();
  for (const auto& [id, running] : running_)
    if (!next || running.deadline < *next) next = running.deadline;
  if (!next) return false;
  if (options_.horizon && *next > *options_.horizon) {
    // Nothing happens before the horizon: jump just past it to end there.
    advance_to(std::nextafter(*options_.horizon, *options_.horizon + 1));
    return true;
  }
  advance_to(*next);
  return true;
}

}  // namespace ipem::scheduler

#include "scheduler/executive.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace ipem::scheduler {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;
using knowledge_sources::SearchRegime;

namespace {

bool synthetic(const bb::Domain& domain, bb::ActionId action) {
  return action < domain.actions.size() &&
         domain.symbols.name(domain.actions[action].name).starts_with("__");
}

}  // namespace

Executive::Executive(const bb::PlanningTask& task, std::vector<ks::GuardedKnowledgeSource> sources,
                     StrategyHandle strategy, sim::Effector& effector, ExecutiveOptions options)
    : task_(&task),
      sources_(std::move(sources)),
      strategy_(std::move(strategy)),
      effector_(&effector),
      options_(std::move(options)) {
  if (sources_.empty()) throw std::invalid_argument("the executive needs a knowledge source");
  if (!strategy_.strategy) throw std::invalid_argument("the executive needs a strategy");
  options_.scheduler.pause_at_commitments = true;
  options_.scheduler.wait_when_only_held = true;
  options_.scheduler.describe_decisions = true;
  options_.scheduler.backtrack_over_commitments = options_.policy == BacktrackPolicy::kCarryOn;
  for (const bb::GroundAtom& atom : task.problem.init) believed_.insert(atom);
  plan_ = std::make_unique<bb::Plan>(task);
  make_scheduler();
}

Executive::~Executive() = default;

void Executive::make_scheduler() {
  scheduler_ = std::make_unique<Scheduler>(*plan_, sources_, strategy_, options_.scheduler);
  std::optional<std::chrono::steady_clock::time_point> deadline;
  if (options_.budget.time)
    deadline = wall_start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 *options_.budget.time);
  try {
    strategy_.strategy->begin_run(deadline);
  } catch (const std::exception& e) {
    stopped_message_ = "plugin '" + strategy_.plugin + "', strategy '" + strategy_.name +
                       "', begin_run: " + e.what();
  } catch (...) {
    stopped_message_ = "plugin '" + strategy_.plugin + "', strategy '" + strategy_.name +
                       "', begin_run: an exception that is not a std::exception";
  }
}

void Executive::emit(TraceEvent event) {
  event.time = effector_->now();
  event.cycle = cycle_;
  if (auto logger = spdlog::get("ipem"))
    logger->debug("t={} cycle {} {}: {}", event.time, event.cycle, to_string(event.kind),
                  event.text);
  if (options_.on_event) options_.on_event(event);
}

void Executive::emit(TraceEvent::Kind kind, std::string text) {
  TraceEvent event;
  event.kind = kind;
  event.text = std::move(text);
  emit(std::move(event));
}

void Executive::emit_path() {
  for (DecisionRecord& record : scheduler_->path()) {
    TraceEvent event;
    event.kind = TraceEvent::Kind::kDecision;
    event.text = record.flaw_class + " " + record.flaw + " -> " + record.fix_kind;
    event.decision = std::move(record);
    emit(std::move(event));
  }
}

std::string Executive::ground_action_text(const sim::GroundAction& action) const {
  const bb::Domain& domain = task_->domain;
  std::string out = "(" + domain.symbols.name(domain.actions[action.action].name);
  for (const std::optional<bb::ObjectId>& arg : action.args)
    out += " " + (arg ? domain.symbols.name(task_->problem.objects[*arg].name) : std::string("?"));
  return out + ")";
}

ExecutionResult Executive::finish(ExecutionOutcome outcome, std::string message) {
  emit_path();
  result_.outcome = outcome;
  result_.message = std::move(message);
  result_.time = effector_->now();
  result_.cycles = cycle_;
  emit(TraceEvent::Kind::kDone, std::string(to_string(outcome)) + ": " + result_.message);
  return result_;
}

std::optional<ExecutionResult> Executive::check_limits() {
  // The world's failure first: once it failed, whatever else went wrong
  // (a start refused, no effector free) is its consequence.
  if (auto failure = effector_->failure()) return finish(ExecutionOutcome::kWorldFailed, *failure);
  if (!stopped_message_.empty()) return finish(ExecutionOutcome::kStopped, stopped_message_);
  const Budget& budget = options_.budget;
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - wall_start_;
  if (budget.time && elapsed >= *budget.time) {
    std::ostringstream message;
    message << "the time limit of " << budget.time->count() << " s ran out";
    return finish(ExecutionOutcome::kBudget, message.str());
  }
  if (budget.cycles && cycle_ >= *budget.cycles)
    return finish(ExecutionOutcome::kBudget,
                  "the step limit of " + std::to_string(*budget.cycles) + " cycles ran out");
  if (budget.memory_bytes && cycle_ % 16 == 0 && current_resident_bytes() > *budget.memory_bytes)
    return finish(
        ExecutionOutcome::kBudget,
        "the memory limit of " + std::to_string(*budget.memory_bytes >> 20) + " MiB was reached");
  if (options_.horizon && effector_->now() > *options_.horizon) {
    std::ostringstream message;
    message << "the simulated time passed the horizon " << *options_.horizon
            << " before the goals were achieved";
    return finish(ExecutionOutcome::kHorizon, message.str());
  }
  return std::nullopt;
}

ExecutionResult Executive::run() {
  wall_start_ = std::chrono::steady_clock::now();
  clock_start_ = effector_->now();
  if (options_.budget.time) make_scheduler();  // begin_run needs the deadline from now
  take_in(effector_->advance_until(effector_->now()));
  while (true) {
    if (std::optional<ExecutionResult> done = check_limits()) return *done;
    if (options_.before_cycle) {
      options_.before_cycle(*plan_, effector_->now());
      take_in(effector_->advance_until(effector_->now()));
    }
    ++cycle_;
    const RunStatus status = scheduler_->step();
    if (scheduler_->take_crossed_commitment()) {
      emit(TraceEvent::Kind::kBacktracked,
           "backtracked past a commitment; the world's changes since are posted again");
      resync();
    }
    if (options_.after_cycle) options_.after_cycle(*plan_, cycle_, effector_->now());
    switch (status) {
      case RunStatus::kRunning:
        if (repair_deadline_ && cycle_ >= *repair_deadline_) {
          repair_deadline_.reset();
          if (result_.restarts < options_.max_restarts) {
            emit_path();
            emit(TraceEvent::Kind::kRestarted,
                 "starting afresh with the same goals: the repair after the world's change "
                 "reached no commitment within its cycle budget");
            restart();
            break;
          }
        }
        if (options_.realtime) {
          const std::chrono::duration<double> elapsed =
              std::chrono::steady_clock::now() - wall_start_;
          advance_to(
              std::max(effector_->now(), clock_start_ + elapsed.count() * options_.realtime_speed));
        } else if (options_.cycle_time > 0) {
          advance_to(effector_->now() + options_.cycle_time);
        }
        break;
      case RunStatus::kCommitment:
        // An execution means the repair got somewhere; an excision the
        // world caused is part of the repair, which goes on under its budget.
        if (scheduler_->pending_commitment()->record.flaw_class == kUnexecutedActionClass)
          repair_deadline_.reset();
        handle_commitment();
        break;
      case RunStatus::kSolved:
        repair_deadline_.reset();
        if (goals_achieved())
          return finish(ExecutionOutcome::kGoalsAchieved,
                        "the goals hold in the world and the plan is done");
        // A flawless plan none of whose steps can start, with nothing left
        // to happen in the world, is a dead end like any other: the search
        // may have kept a range the world had made unnecessary, leaving a
        // step no precondition grounds. A fresh plan from the CWD as it is
        // now may do without it.
        if (!wait_for_world())
          if (std::optional<ExecutionResult> done =
                  dead_end("the plan has no flaw left, but its actions can never be executed (is a "
                           "knowledge source of class unexecuted-action loaded?)"))
            return *done;
        break;
      case RunStatus::kWaiting:
        repair_deadline_.reset();
        if (running_.empty() && !holds_taken_) {
          // Only an execution can answer an Ivar (its sensing), and none is
          // running: no hold here is waiting for the world. They are the
          // strategy's postponements (a conflict that only possibly
          // clobbers, which execute also refuses to start a step in), so
          // the search works on them, as planning does, until the world or
          // a commitment changes the plan again.
          holds_taken_ = true;
          scheduler_->set_wait_when_only_held(false);
          break;
        }
        emit(TraceEvent::Kind::kWaiting, scheduler_->status_message());
        if (!wait_for_world())
          return finish(ExecutionOutcome::kUnreachable,
                        "every flaw left is on hold and nothing the world will still do can "
                        "release it (" +
                            scheduler_->status_message() + ")");
        break;
      case RunStatus::kNoSolution:
        if (std::optional<ExecutionResult> done = dead_end(scheduler_->status_message()))
          return *done;
        break;
      case RunStatus::kStopped:
        return finish(ExecutionOutcome::kStopped, scheduler_->status_message());
      case RunStatus::kTimeLimit:
      case RunStatus::kStepLimit:
      case RunStatus::kMemoryLimit:
        break;  // step() checks no budget; the loop does above
    }
  }
}

std::optional<ExecutionResult> Executive::dead_end(const std::string& why) {
  if (restarted_once_ && observation_serial_ == serial_at_restart_)
    return finish(ExecutionOutcome::kUnreachable,
                  "no plan reaches the goals from what is known of the world: " + why);
  if (result_.restarts >= options_.max_restarts)
    return finish(ExecutionOutcome::kUnreachable,
                  "no plan after " + std::to_string(result_.restarts) + " fresh starts: " + why);
  emit_path();  // the decisions that led to the dead end, before it is left
  emit(TraceEvent::Kind::kRestarted, "starting afresh with the same goals: " + why);
  restart();
  return std::nullopt;
}

void Executive::restart() {
  ++result_.restarts;
  restarted_once_ = true;
  serial_at_restart_ = observation_serial_;
  fresh_start_cycle_ = cycle_;
  repair_deadline_.reset();
  // The old scheduler refers to the old plan: it goes first. The running
  // executions' steps were the old plan's; the new one has none of them.
  scheduler_.reset();
  holds_taken_ = false;  // the new scheduler waits again (options_.scheduler)
  for (auto& [id, running] : running_) running.step = bb::kNoStep;
  plan_ = std::make_unique<bb::Plan>(*task_);
  resync();
  make_scheduler();
}

void Executive::start_repair_clock() {
  if (repair_deadline_) return;
  const std::uint64_t allowance = options_.repair_cycles.value_or(
      std::max(ExecutiveOptions::kMinimumRepairCycles, cycle_ - fresh_start_cycle_));
  if (allowance > 0) repair_deadline_ = cycle_ + allowance;
}

void Executive::handle_commitment() {
  if (effector_->failure()) return;  // the loop ends the run with it
  const PendingCommitment& pending = *scheduler_->pending_commitment();
  if (pending.record.flaw_class == kUnexecutedActionClass && effector_->free_effectors() == 0) {
    // Every effector is busy: the world moves first. If it cannot, the
    // action never will run.
    if (!wait_for_world()) stopped_message_ = "every effector is busy and nothing frees one";
    return;
  }
  if (options_.cycle_time > 0 && !options_.realtime) {
    // Deciding took a cycle too: the world may have changed before the
    // commitment is carried out, and then the plan is reconsidered first.
    const std::size_t mark = plan_->mark();
    advance_to(effector_->now() + options_.cycle_time);
    if (plan_->mark() != mark) return;
  }
  emit_path();
  const DecisionRecord record = pending.record;
  const std::size_t mark = plan_->mark();
  const RunStatus status = scheduler_->commit();
  wait_for_holds_again();
  if (status != RunStatus::kRunning) return;  // the loop reads it from the next step()
  ++result_.commitments;
  TraceEvent event;
  event.kind = TraceEvent::Kind::kCommitment;
  event.text = record.flaw_class + " " + record.flaw + " -> " + record.fix_kind;
  event.decision = record;
  emit(std::move(event));
  start_executions(mark);
}

void Executive::start_executions(std::size_t since_mark) {
  std::vector<bb::StepId> started;
  for (std::size_t i = since_mark; i < plan_->events().size(); ++i) {
    const bb::Event& event = plan_->events()[i];
    if (event.kind == bb::EventKind::kStepStateChanged &&
        event.new_state == bb::StepState::kExecuting)
      started.push_back(event.step);
  }
  const std::size_t mark = plan_->mark();
  for (bb::StepId step : started) {
    const bb::ActionId action = plan_->schema(step);
    if (synthetic(task_->domain, action)) {
      plan_->set_step_state(step, bb::StepState::kTimedOut);
      continue;
    }
    sim::GroundAction ground{action, {}};
    const bb::Codesignation& bindings = plan_->bindings();
    for (bb::VarId node : plan_->args(step)) {
      std::optional<bb::ObjectId> object = bindings.value(node);
      if (!object && !bindings.is_ivar(node) && bindings.domain_size(node) == 1)
        object = bindings.domain(node).front();
      ground.args.push_back(object);
    }
    const std::string text = ground_action_text(ground);
    const sim::StartResult result = effector_->start(ground);
    if (!result.started()) {
      stopped_message_ = "the effector refused to start " + text + ": " + result.message;
      return;
    }
    ++result_.executions;
    running_[result.execution] = Running{step, effector_->now() + effector_->timeout(action), text};
    TraceEvent event;
    event.kind = TraceEvent::Kind::kStarted;
    event.execution = result.execution;
    event.step = step;
    event.text = text + " on effector " + std::to_string(result.effector);
    emit(std::move(event));
  }
  if (plan_->mark() != mark) scheduler_->rebase(mark);
}

bool Executive::goals_achieved() const {
  const std::vector<bb::StepId> live = plan_->live_steps();
  if (live.size() != 2) return false;  // steps still to execute or to time out
  const std::size_t goals = plan_->preconditions(bb::kEndStep).size();
  std::vector<bool> supported(goals, false);
  for (bb::RangeId range : plan_->ranges_consumed_by(bb::kEndStep))
    if (plan_->range_alive(range) && plan_->range(range).producer == bb::kBeginStep &&
        !plan_->range_unsupported(range))
      supported[plan_->range(range).precondition] = true;
  return std::all_of(supported.begin(), supported.end(), [](bool s) { return s; });
}

}  // namespace ipem::scheduler

#include "bench/repair_phases.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "blackboard/method_preconditions.h"
#include "knowledge_sources/flaw_classes.h"
#include "pddl/reader.h"
#include "plugins/builtin/builtin_plugins.h"
#include "scheduler/executive.h"

namespace ipem::bench {

namespace bb = blackboard;
namespace ks = knowledge_sources;
namespace sch = scheduler;
using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

namespace {

// Checked before opening: opening a FIFO waits for its other end, and a
// plain file would take the commands and never answer.
const std::string& fifo(const std::string& path, const char* what) {
  std::error_code error;
  if (!std::filesystem::is_fifo(path, error))
    throw std::runtime_error("--profile-control: the profiler's " + std::string(what) + " '" +
                             path + "' is not a FIFO (make it with mkfifo, and start " +
                             "repair_latency under the profiler that reads it)");
  return path;
}

}  // namespace

ProfilerControl::ProfilerControl(const std::string& control, const std::string& ack)
    : control_(fifo(control, "control FIFO")), ack_(fifo(ack, "acknowledgement FIFO")) {
  if (!control_)
    throw std::runtime_error("cannot open the profiler's control FIFO '" + control + "'");
  if (!ack_)
    throw std::runtime_error("cannot open the profiler's acknowledgement FIFO '" + ack + "'");
}

void ProfilerControl::command(const char* text) {
  control_ << text << std::endl;
  // The profiler polls its control FIFO: without waiting for its answer, a
  // repair of a millisecond would be sampled late, over what comes after.
  std::string answer;
  std::getline(ack_, answer);
}

Planners::Planners() { plugins::register_builtin_plugins(registry_); }

Planners::Assembly Planners::assemble(const std::string& spec) const {
  // "best-first/serendipity=false": the name, then the strategy's options.
  std::vector<std::string> settings;
  std::stringstream parts(spec);
  std::string name;
  std::getline(parts, name, '/');
  for (std::string setting; std::getline(parts, setting, '/');) settings.push_back(setting);
  const std::optional<std::uint32_t> index = registry_.find_strategy(name);
  if (!index) throw std::invalid_argument("unknown strategy '" + name + "'");
  const ks::StrategyEntry& entry = registry_.strategies()[*index];
  const std::shared_ptr<ks::Strategy> strategy = registry_.create_strategy(*index, settings);
  std::vector<ks::GuardedKnowledgeSource> sources = ks::make_guarded_knowledge_sources(
      registry_, strategy->search_settings().knowledge_source_settings);
  return {std::move(sources),
          sch::StrategyHandle{strategy, entry.info.name, registry_.plugin_of(entry).name}};
}

std::unique_ptr<sch::Scheduler> Planners::make(bb::Plan& plan, const std::string& spec,
                                               int threads) const {
  Assembly assembly = assemble(spec);
  sch::SchedulerOptions options;
  options.threads = threads;
  options.pause_at_commitments = true;
  return std::make_unique<sch::Scheduler>(plan, std::move(assembly.sources),
                                          std::move(assembly.strategy), options);
}

namespace {

std::size_t action_count(const bb::Plan& plan) { return plan.live_steps().size() - 2; }

// Nothing left but executions: the scheduler stopped before starting an
// action (the strategies execute only when nothing else is left), or has
// nothing left to do at all.
bool ready(const sch::Scheduler& scheduler) {
  if (scheduler.status() == sch::RunStatus::kSolved) return true;
  return scheduler.status() == sch::RunStatus::kCommitment &&
         scheduler.pending_commitment()->record.flaw_class == sch::kUnexecutedActionClass;
}

std::vector<bb::GroundAtom> cwd_atoms(const bb::Plan& plan) {
  std::vector<bb::GroundAtom> atoms;
  for (bb::CwdFactId fact = 0; fact < plan.cwd_slot_count(); ++fact)
    if (plan.cwd_fact_alive(fact)) atoms.push_back(plan.cwd_fact(fact));
  std::sort(atoms.begin(), atoms.end());
  return atoms;
}

// The objects of the actions running now: the third party leaves them be.
std::set<bb::ObjectId> busy_objects(const bb::Plan& plan) {
  std::set<bb::ObjectId> busy;
  const bb::Codesignation& bindings = plan.bindings();
  for (bb::StepId step : plan.live_steps()) {
    if (plan.kind(step) != bb::StepKind::kPrimitive ||
        plan.state(step) != bb::StepState::kExecuting)
      continue;
    for (bb::VarId node : plan.args(step)) {
      if (const std::optional<bb::ObjectId> object = bindings.value(node))
        busy.insert(*object);
      else if (bindings.domain_size(node) == 1)
        busy.insert(bindings.domain(node).front());
    }
  }
  return busy;
}

void write_problem(const std::string& folder, const std::string& name, const std::string& text) {
  if (folder.empty()) return;
  std::filesystem::create_directories(folder);
  std::ofstream(std::filesystem::path(folder) / name) << text;
}

Phase run_until_ready(sch::Scheduler& scheduler, Clock::time_point started,
                      Clock::time_point deadline) {
  const std::uint64_t cycles_before = scheduler.statistics().cycles;
  Phase phase;
  while (true) {
    const Seconds left = deadline - Clock::now();
    sch::RunStatus status = sch::RunStatus::kTimeLimit;
    if (left.count() > 0) status = scheduler.run(sch::Budget{left, std::nullopt, std::nullopt});
    if (status == sch::RunStatus::kCommitment) {
      if (ready(scheduler)) {
        phase.ready = true;
        phase.status = "ready";
        break;
      }
      // An excision the world caused: committed on the way, as the
      // executive does.
      status = scheduler.commit();
      if (status == sch::RunStatus::kRunning) continue;
    }
    if (status == sch::RunStatus::kSolved) {
      phase.ready = true;
      phase.status = "solved";
      break;
    }
    phase.status = std::string(sch::to_string(status));
    // Which classes the search spent its fixes on says where it lost itself.
    std::cerr << "repair_latency:   scratch not ready (" << phase.status << "), fixes by class:";
    for (const auto& [flaw_class, count] : scheduler.statistics().fixed_by_class)
      std::cerr << " " << flaw_class << "=" << count;
    std::cerr << "\n";
    break;
  }
  phase.seconds = Seconds(Clock::now() - started).count();
  phase.cycles = scheduler.statistics().cycles - cycles_before;
  phase.steps = action_count(scheduler.plan());
  return phase;
}

// The executive over a FaultyWorld, followed cycle by cycle from its hooks:
// initial plan, execution up to the event, repair. Never changes what the
// executive does, only when the world strikes and when the run ends.
class ExecutedRun {
 public:
  ExecutedRun(const Planners& planners, const RunConfig& config, const bb::PlanningTask& task,
              const MeasureOptions& options, Clock::time_point started, Run& run)
      : profiler_(options.profiler),
        config_(config),
        task_(task),
        limit_(std::chrono::duration_cast<Clock::duration>(Seconds(options.time_limit))),
        max_started_(options.max_started),
        started_(started),
        run_(run),
        random_(static_cast<std::uint32_t>(config.seed * 104729 + config.size * 131 +
                                           config.effectors * 17 + static_cast<int>(config.event))),
        assembly_(planners.assemble(config.strategy)),
        world_(task, settings(config, task), [this] { on_event_delivered(); }) {
    deadline_ = started + limit_;
    world_.stop_at(deadline_, "time limit");
    sch::ExecutiveOptions executive;
    executive.scheduler.threads = options.threads;
    // The strategy's own work inside a cycle (the guide search) ends by the
    // phase's deadline too, not only the loop.
    executive.before_cycle = [this](const bb::Plan&, sim::Time) {
      assembly_.strategy.strategy->begin_run(deadline_);
    };
    executive.after_cycle = [this](const bb::Plan& plan, std::uint64_t cycle, sim::Time) {
      after_cycle(plan, cycle);
    };
    executive.on_event = [this](const sch::TraceEvent& event) {
      if (event.kind != sch::TraceEvent::Kind::kRestarted) return;
      if (stage_ == Stage::kRepair) afresh_ = true;
      // A fresh start while the faulty action runs: the new plan has no
      // step for it, so its failure breaks nothing; there is no repair to
      // time.
      if (stage_ == Stage::kExecuting && world_.fault_started()) target_forgotten_ = true;
    };
    executive_ = std::make_unique<sch::Executive>(task_, assembly_.sources, assembly_.strategy,
                                                  world_, std::move(executive));
  }

  // Runs the executive to the end of the repair or a limit; returns the
  // CWD the repair started from (empty when no event happened).
  std::vector<bb::GroundAtom> execute() {
    const sch::ExecutionResult result = executive_->run();
    const std::optional<std::string> stopped = world_.failure();
    const std::string why =
        stopped
            ? *stopped
            : std::string(sch::to_string(result.outcome)) +
                  (result.outcome == sch::ExecutionOutcome::kStopped ? ": " + result.message : "");
    const bb::Plan& plan = executive_->plan();
    switch (stage_) {
      case Stage::kInitial:
        run_.initial = {false, why, Seconds(Clock::now() - started_).count(), result.cycles,
                        action_count(plan)};
        run_.event = "none (no initial plan)";
        break;
      case Stage::kExecuting:
        if (run_.event == "-") run_.event = "none (" + why + ")";
        run_.execution_seconds = Seconds(Clock::now() - execution_start_).count();
        run_.started_before = world_.starts();
        break;
      case Stage::kRepair:
        if (profiler_) profiler_->command("disable");
        if (!captured_) changed_ = cwd_atoms(plan);
        repair_.status = why;
        repair_.seconds = Seconds(Clock::now() - event_time_).count();
        repair_.cycles = result.cycles - event_cycle_;
        repair_.steps = action_count(plan);
        repair_.afresh = afresh_;
        run_.repair = repair_;
        break;
      case Stage::kDone:
        if (run_.event_happened) run_.repair = repair_;
        break;
    }
    return changed_;
  }

 private:
  enum class Stage : std::uint8_t { kInitial, kExecuting, kRepair, kDone };

  // Every action takes 1 and times out at 1.75, off the grid of whole
  // durations: the time-out of a hung action never comes in the same
  // instant as other actions' ends, so its repair is not mixed with the
  // ordinary monitoring of those.
  static sim::SimulationSettings settings(const RunConfig& config, const bb::PlanningTask& task) {
    sim::SimulationSettings settings;
    settings.effectors = static_cast<std::size_t>(config.effectors);
    settings.seed = static_cast<std::uint64_t>(config.seed);
    for (bb::ActionId action = 0; action < task.domain.actions.size(); ++action) {
      settings.actions[action].duration = 1.0;
      settings.actions[action].timeout = 1.75;
    }
    return settings;
  }

  void after_cycle(const bb::Plan& plan, std::uint64_t cycle) {
    last_cycle_ = cycle;
    const bool now_ready = ready(executive_->scheduler());
    const bool solved = executive_->scheduler().status() == sch::RunStatus::kSolved;
    switch (stage_) {
      case Stage::kInitial: {
        if (!now_ready) return;
        run_.initial = {true, solved ? "solved" : "ready", Seconds(Clock::now() - started_).count(),
                        cycle, action_count(plan)};
        const std::size_t actions = action_count(plan);
        if (actions == 0) {
          run_.event = "none (the goals hold already)";
          world_.stop_at(std::nullopt, "nothing to execute");
          stage_ = Stage::kDone;
          return;
        }
        std::uint64_t latest = actions / 2;
        if (max_started_) latest = std::min<std::uint64_t>(latest, *max_started_);
        event_after_ = std::uniform_int_distribution<std::uint64_t>(0, latest)(random_);
        stage_ = Stage::kExecuting;
        execution_start_ = Clock::now();
        deadline_ = execution_start_ + limit_;
        world_.stop_at(deadline_, "time limit before the event");
        if (config_.event != EventKind::kMove) {
          world_.arm_fault(config_.event, event_after_ + 1, static_cast<std::uint32_t>(random_()));
          return;
        }
        [[fallthrough]];
      }
      case Stage::kExecuting:
        if (config_.event == EventKind::kMove && now_ready && !injected_ &&
            world_.starts() >= event_after_) {
          const std::optional<WorldEvent> event =
              config_.family->third_party_move(task_, world_.state(), busy_objects(plan), random_);
          // Everything movable is in use: the third party tries again at
          // the next ready plan.
          if (!event) return;
          injected_ = true;
          run_.event = event->text;
          world_.inject(*event);
        }
        return;
      case Stage::kRepair:
        if (!captured_) {
          changed_ = cwd_atoms(plan);
          captured_ = true;
        }
        if (!now_ready) return;
        repair_.ready = true;
        repair_.status = solved ? "solved" : "ready";
        repair_.seconds = Seconds(Clock::now() - event_time_).count();
        repair_.cycles = cycle - event_cycle_;
        repair_.steps = action_count(plan);
        repair_.afresh = afresh_;
        // A fresh start made a new plan: none of the old steps is in it.
        if (!afresh_)
          for (const auto& [step, schema] : unexecuted_before_)
            repair_.kept += plan.alive(step) && plan.schema(step) == schema;
        stage_ = Stage::kDone;
        if (profiler_) profiler_->command("disable");
        world_.stop_at(std::nullopt, "measured");
        return;
      case Stage::kDone:
        return;
    }
  }

  // The event is about to reach the executive; its plan is still the one
  // the event will break.
  void on_event_delivered() {
    if (target_forgotten_) {
      run_.event =
          "none (" + world_.fault_text() + ", but the executive had started afresh while it ran)";
      world_.stop_at(std::nullopt, "no event");
      return;
    }
    stage_ = Stage::kRepair;
    if (profiler_) profiler_->command("enable");
    run_.event_happened = true;
    if (config_.event != EventKind::kMove) run_.event = world_.fault_text();
    event_time_ = Clock::now();
    event_cycle_ = last_cycle_;
    run_.execution_seconds = Seconds(event_time_ - execution_start_).count();
    run_.started_before = world_.starts();
    const bb::Plan& plan = executive_->plan();
    for (bb::StepId step : plan.live_steps())
      if (plan.kind(step) == bb::StepKind::kPrimitive &&
          plan.state(step) == bb::StepState::kUnexecuted)
        unexecuted_before_.emplace_back(step, plan.schema(step));
    repair_.unexecuted = unexecuted_before_.size();
    deadline_ = event_time_ + limit_;
    world_.stop_at(deadline_, "time limit");
  }

  ProfilerControl* profiler_;
  const RunConfig& config_;
  const bb::PlanningTask& task_;
  const Clock::duration limit_;
  const std::optional<int> max_started_;
  const Clock::time_point started_;
  Run& run_;
  std::mt19937 random_;
  Planners::Assembly assembly_;
  FaultyWorld world_;
  std::unique_ptr<sch::Executive> executive_;

  Stage stage_ = Stage::kInitial;
  Clock::time_point deadline_;
  std::uint64_t last_cycle_ = 0;
  Clock::time_point execution_start_;
  std::uint64_t event_after_ = 0;  // actions started before the event
  bool injected_ = false;
  bool target_forgotten_ = false;
  Clock::time_point event_time_;
  std::uint64_t event_cycle_ = 0;
  std::vector<std::pair<bb::StepId, std::uint32_t>> unexecuted_before_;  // (step, schema)
  bool afresh_ = false;
  bool captured_ = false;
  std::vector<bb::GroundAtom> changed_;
  RepairPhase repair_;
};

}  // namespace

std::string with_init(const std::string& problem_text, const bb::PlanningTask& task,
                      const std::vector<bb::GroundAtom>& facts) {
  const std::size_t open = problem_text.find("(:init");
  if (open == std::string::npos) throw std::invalid_argument("the problem has no (:init ...)");
  std::size_t close = open;
  for (int depth = 0; close < problem_text.size(); ++close) {
    if (problem_text[close] == '(') ++depth;
    if (problem_text[close] == ')' && --depth == 0) break;
  }
  std::string init = "(:init";
  for (const bb::GroundAtom& atom : facts) {
    init += " (" + task.domain.symbols.name(task.domain.predicates[atom.predicate].name);
    for (bb::ObjectId object : atom.args) init += " " + object_name(task, object);
    init += ")";
  }
  return problem_text.substr(0, open) + init + ")" + problem_text.substr(close + 1);
}

Run measure(const Planners& planners, const RunConfig& config, const std::string& domain_text,
            const MeasureOptions& options) {
  Run run;
  run.config = config;
  const ProblemFamily& family = *config.family;
  const std::string problem_text = family.generate_problem(config.size, config.seed);
  const std::string stem = std::string(family.name()) + "-" + std::to_string(config.size) + "-" +
                           std::to_string(config.seed);
  write_problem(options.write_problems, stem + ".pddl", problem_text);
  const std::string domain_name(family.domain_file());
  const Clock::duration limit =
      std::chrono::duration_cast<Clock::duration>(Seconds(options.time_limit));

  // Initial plan, execution, event and repair, by the executive.
  Clock::time_point started = Clock::now();
  bb::PlanningTask task =
      pddl::read_strings(domain_text, problem_text, domain_name, stem + ".pddl");
  blackboard::prepare_hierarchical_task(task);
  std::vector<bb::GroundAtom> changed;
  {
    ExecutedRun executed(planners, config, task, options, started, run);
    changed = executed.execute();
  }
  if (!run.event_happened || changed.empty()) return run;

  // From scratch on the changed state.
  const std::string changed_text = with_init(problem_text, task, changed);
  write_problem(options.write_problems,
                stem + "-" + std::string(event_name(config.event)) + "-" +
                    std::to_string(config.effectors) + "-changed.pddl",
                changed_text);
  started = Clock::now();
  bb::PlanningTask fresh_task =
      pddl::read_strings(domain_text, changed_text, domain_name, stem + "-changed.pddl");
  blackboard::prepare_hierarchical_task(fresh_task);
  bb::Plan fresh(fresh_task);
  std::unique_ptr<sch::Scheduler> scheduler =
      planners.make(fresh, config.strategy, options.threads);
  run.scratch = run_until_ready(*scheduler, started, started + limit);
  return run;
}

}  // namespace ipem::bench

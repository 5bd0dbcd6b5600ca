#include "scheduler/scheduler.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace ipem::scheduler {

using knowledge_sources::AgendaEntry;
using knowledge_sources::ApplyStatus;
using knowledge_sources::Fix;
using knowledge_sources::Flaw;
using knowledge_sources::GuardedKnowledgeSource;
using knowledge_sources::OnPluginFailure;
using knowledge_sources::PluginFailure;
using knowledge_sources::SearchRegime;

std::string_view to_string(RunStatus status) {
  switch (status) {
    case RunStatus::kRunning:
      return "running";
    case RunStatus::kSolved:
      return "solved";
    case RunStatus::kNoSolution:
      return "no solution";
    case RunStatus::kTimeLimit:
      return "time limit";
    case RunStatus::kStepLimit:
      return "step limit";
    case RunStatus::kMemoryLimit:
      return "memory limit";
    case RunStatus::kStopped:
      return "stopped";
    case RunStatus::kCommitment:
      return "commitment";
    case RunStatus::kWaiting:
      return "waiting";
  }
  return "unknown";
}

namespace {

// A strategy is third-party code like a knowledge source: whatever it
// throws becomes a message instead of unwinding through the loop.
template <typename Call>
auto call_strategy(Call&& call, std::string& what) -> std::optional<decltype(call())> {
  try {
    return call();
  } catch (const std::exception& e) {
    what = e.what();
  } catch (...) {
    what = "an exception that is not a std::exception";
  }
  return std::nullopt;
}

}  // namespace

Scheduler::Scheduler(blackboard::Plan& plan, std::vector<GuardedKnowledgeSource> sources,
                     StrategyHandle strategy, SchedulerOptions options)
    : plan_(&plan),
      sources_(std::move(sources)),
      strategy_(std::move(strategy)),
      options_(std::move(options)),
      detector_(options_.threads, options_.detection_block_size) {
  if (sources_.empty()) throw std::invalid_argument("the scheduler needs a knowledge source");
  if (!strategy_.strategy) throw std::invalid_argument("the scheduler needs a strategy");
  for (const GuardedKnowledgeSource& source : sources_) {
    const std::uint32_t index = source.source_index();
    if (index >= sources_by_index_.size()) sources_by_index_.resize(index + 1, nullptr);
    if (sources_by_index_[index] != nullptr)
      throw std::invalid_argument("knowledge source '" + source.info().name +
                                  "' is given to the scheduler twice");
    sources_by_index_[index] = &source;
    source_list_.push_back(&source);
  }
  start_detection();
  std::string what;
  auto settings = call_strategy([&] { return strategy_.strategy->search_settings(); }, what);
  if (!settings) {
    strategy_failed("search_settings", what);
    return;
  }
  settings_ = std::move(*settings);
  step_bound_ = settings_.initial_step_bound;
  statistics_.step_bound = step_bound_;
  root_mark_ = plan_->mark();
  nodes_.push_back(Node{kNoNode, 0, 0, {}, {}, root_mark_, {}});
  open_at_root(0);
  statistics_.open_peak = 1;
  tell_new_root(knowledge_sources::RootChange::kStart);
}

RunStatus Scheduler::finish(RunStatus status, std::string message) {
  status_ = status;
  status_message_ = std::move(message);
  return status_;
}

RunStatus Scheduler::strategy_failed(std::string_view call, std::string what) {
  failure_ =
      PluginFailure{strategy_.plugin, strategy_.name, std::string(call), "", std::move(what)};
  // PluginFailure::message() says "knowledge source"; a strategy is named so.
  return finish(RunStatus::kStopped, "plugin '" + strategy_.plugin + "', strategy '" +
                                         strategy_.name + "', " + std::string(call) + ": " +
                                         failure_->what);
}

bool Scheduler::handle(PluginFailure failure) {
  auto logger = spdlog::get("ipem");
  if (options_.on_plugin_failure == OnPluginFailure::kSkipFix) {
    ++statistics_.plugin_failures;
    if (logger) logger->warn("{} (skipped)", failure.message());
    return true;
  }
  status_message_ = failure.message();
  failure_ = std::move(failure);
  status_ = RunStatus::kStopped;
  return false;
}

RunStatus Scheduler::step() {
  if (status_ == RunStatus::kSolved || status_ == RunStatus::kNoSolution ||
      status_ == RunStatus::kStopped || status_ == RunStatus::kCommitment)
    return status_;
  status_ = RunStatus::kRunning;
  ++statistics_.cycles;
  return settings_.regime == SearchRegime::kDepthFirst ? depth_first_cycle() : best_first_cycle();
}

RunStatus Scheduler::run(const Budget& budget) {
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start);
  };
  const std::chrono::duration<double> time_before = statistics_.time;
  RunStatus status = status_;
  if (status == RunStatus::kTimeLimit || status == RunStatus::kStepLimit ||
      status == RunStatus::kMemoryLimit)
    status = status_ = RunStatus::kRunning;
  if (status == RunStatus::kRunning) {
    std::optional<std::chrono::steady_clock::time_point> deadline;
    if (budget.time)
      deadline =
          start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(*budget.time);
    std::string what;
    const auto told = call_strategy(
        [&] {
          strategy_.strategy->begin_run(deadline);
          return true;
        },
        what);
    if (!told) status = strategy_failed("begin_run", what);
  }
  // Reading /proc costs a system call; the resident set moves slowly.
  constexpr std::uint64_t kMemoryCheckInterval = 16;
  for (std::uint64_t cycle = 0; status == RunStatus::kRunning; ++cycle) {
    statistics_.time = time_before + elapsed();
    if (budget.time && elapsed() >= *budget.time) {
      std::ostringstream message;
      message << "the time limit of " << budget.time->count() << " s ran out";
      status = finish(RunStatus::kTimeLimit, message.str());
      break;
    }
    if (budget.cycles && statistics_.cycles >= *budget.cycles) {
      status = finish(RunStatus::kStepLimit,
                      "the step limit of " + std::to_string(*budget.cycles) + " cycles ran out");
      break;
    }
    if (budget.memory_bytes && cycle % kMemoryCheckInterval == 0 &&
        current_resident_bytes() > *budget.memory_bytes) {
      status = finish(
          RunStatus::kMemoryLimit,
          "the memory limit of " + std::to_string(*budget.memory_bytes >> 20) + " MiB was reached");
      break;
    }
    status = step();
  }
  statistics_.time = time_before + elapsed();
  statistics_.peak_memory_bytes = peak_resident_bytes();
  return status;
}

const AgendaTask* Scheduler::choose(const Agenda& agenda, bool& chosen_ready) {
  const knowledge_sources::Strategy& strategy = *strategy_.strategy;
  std::string what;
  const AgendaTask* best = nullptr;
  bool best_ready = false;
  for (std::size_t i = 0; i < agenda.size(); ++i) {
    const AgendaTask& task = agenda[i];
    const auto ready = call_strategy([&] { return strategy.ready(*plan_, task); }, what);
    if (!ready) return strategy_failed("ready", what), nullptr;
    if (best != nullptr && best_ready && !*ready) continue;
    bool better = best == nullptr || (*ready && !best_ready);
    if (!better) {
      const auto preferred =
          call_strategy([&] { return strategy.prefer(*plan_, task, *best); }, what);
      if (!preferred) return strategy_failed("prefer", what), nullptr;
      better = *preferred;
    }
    if (better) {
      best = &task;
      best_ready = *ready;
    }
  }
  chosen_ready = best_ready;
  return best;
}

std::optional<std::vector<Fix>> Scheduler::ordered_fixes(const AgendaTask& task) {
  std::vector<Fix> fixes(task.fixes().begin(), task.fixes().end());
  if (task.failure() && !handle(*task.failure())) return std::nullopt;
  std::string what;
  const auto done = call_strategy(
      [&] {
        strategy_.strategy->order_fixes(*plan_, task, fixes);
        return true;
      },
      what);
  if (!done) return strategy_failed("order_fixes", what), std::nullopt;
  return fixes;
}

bool Scheduler::apply(std::uint32_t source, const Flaw& flaw, const Fix& fix) {
  knowledge_sources::ApplyOutcome outcome = sources_[source].apply(*plan_, flaw, fix);
  if (outcome.status == ApplyStatus::kApplied) return true;
  if (outcome.status == ApplyStatus::kNotApplicable)
    ++statistics_.fixes_not_applicable;
  else
    handle(std::move(*outcome.failure));
  return false;
}

bool Scheduler::accept(std::string& reason) {
  if (!options_.accept_solution) return true;
  if (options_.accept_solution(*plan_, reason)) return true;
  ++statistics_.rejected_solutions;
  if (auto logger = spdlog::get("ipem")) logger->debug("flawless plan refused: {}", reason);
  return false;
}

std::size_t Scheduler::plan_size() const { return plan_->live_steps().size() - 2; }

std::uint32_t Scheduler::position_of(const AgendaTask& task) const {
  return static_cast<std::uint32_t>(&task.source() - sources_.data());
}

DecisionRecord Scheduler::record_of(std::uint32_t source, const Flaw& flaw, const Fix& fix,
                                    std::string description) const {
  const GuardedKnowledgeSource& ks = sources_[source];
  const auto& kinds = ks.info().fix_kinds;
  return DecisionRecord{
      statistics_.cycles,     flaw.source,
      ks.info().name,         ks.info().flaw_class,
      std::move(description), fix.kind < kinds.size() ? kinds[fix.kind] : std::to_string(fix.kind),
      fix.backtrackable};
}

std::string Scheduler::describe_if_asked(std::uint32_t source, const Flaw& flaw) const {
  return options_.describe_decisions ? sources_[source].describe(*plan_, flaw) : std::string();
}

void Scheduler::report(std::uint32_t source, const Flaw& flaw, const Fix& fix) {
  const GuardedKnowledgeSource& ks = sources_[source];
  ++statistics_.plans_created;
  ++statistics_.fixed_by_class[ks.info().flaw_class];
  if (!options_.on_decision) return;
  options_.on_decision(record_of(source, flaw, fix, ks.describe(*plan_, flaw)));
}

std::string Scheduler::exhausted_message() const {
  if (statistics_.plugin_failures == 0)
    return "the search space is exhausted: the problem has no plan";
  // Skipped failures removed fixes or flaws: the space searched was smaller
  // than the problem's, so nothing is proven.
  return "the search space is exhausted, but " + std::to_string(statistics_.plugin_failures) +
         " plugin failure(s) were skipped, so a plan may have been missed";
}

// ---- depth-first: the decision list ----

RunStatus Scheduler::depth_first_cycle() {
  ++statistics_.plans_expanded;
  if (step_bound_ != 0 && plan_size() > step_bound_) {
    bound_cut_ = true;
    return backtrack();
  }
  const std::unique_ptr<Agenda> agenda = detect();
  if (!agenda) return status_;
  if (agenda->empty()) {
    std::string reason;
    if (accept(reason)) return finish(RunStatus::kSolved, "the plan has no flaw left");
    return backtrack();
  }
  bool ready = true;
  const AgendaTask* task = choose(*agenda, ready);
  if (task == nullptr) return status_;
  if (!ready && options_.wait_when_only_held)
    return finish(RunStatus::kWaiting, "every task left is on hold");
  std::optional<std::vector<Fix>> fixes = ordered_fixes(*task);
  if (!fixes) return status_;
  if (pause_before(*task, *fixes)) return status_;
  const std::uint32_t source = position_of(*task);
  Decision decision{source, task->flaw(),  std::move(*fixes),
                    0,      plan_->mark(), false,
                    0,      false,         describe_if_asked(source, task->flaw())};
  while (decision.next < decision.fixes.size()) {
    const Fix& fix = decision.fixes[decision.next++];
    if (apply(decision.source, decision.flaw, fix)) {
      decision.committed = !fix.backtrackable;
      decision.after_mark = plan_->mark();
      report(decision.source, decision.flaw, fix);
      decisions_.push_back(std::move(decision));
      return status_;
    }
    if (status_ == RunStatus::kStopped) return status_;
  }
  ++statistics_.dead_ends;
  return backtrack();
}

RunStatus Scheduler::backtrack() {
  ++statistics_.backtracks;
  while (!decisions_.empty()) {
    Decision& decision = decisions_.back();
    if (decision.committed) {
      // A deepening iteration restarts right after the newest commitment:
      // nothing before it can be taken back.
      if (bound_cut_ && settings_.step_bound_increment != 0) {
        plan_->undo_to(decision.after_mark);
        return deepen();
      }
      if (!options_.backtrack_over_commitments)
        return finish(RunStatus::kNoSolution,
                      decision.barrier
                          ? "every alternative after the world's last change failed"
                          : "every alternative after a commitment (a fix that cannot be taken "
                            "back) failed");
      // The paper's first policy (3.4.1): the commitment has one fix
      // anyway; carry on up to earlier choice points. The caller posts
      // again what the world did since (take_crossed_commitment).
      plan_->undo_to(decision.mark);
      crossed_commitment_ = true;
      decisions_.pop_back();
      continue;
    }
    plan_->undo_to(decision.mark);
    while (decision.next < decision.fixes.size()) {
      const Fix& fix = decision.fixes[decision.next++];
      if (apply(decision.source, decision.flaw, fix)) {
        decision.committed = !fix.backtrackable;
        decision.after_mark = plan_->mark();
        report(decision.source, decision.flaw, fix);
        return status_;
      }
      if (status_ == RunStatus::kStopped) return status_;
    }
    decisions_.pop_back();
  }
  plan_->undo_to(root_mark_);
  if (bound_cut_ && settings_.step_bound_increment != 0) return deepen();
  if (bound_cut_)
    return finish(RunStatus::kNoSolution,
                  "no plan of at most " + std::to_string(step_bound_) + " steps exists");
  return finish(RunStatus::kNoSolution, exhausted_message());
}

RunStatus Scheduler::deepen() {
  bound_cut_ = false;
  step_bound_ += settings_.step_bound_increment;
  statistics_.step_bound = step_bound_;
  ++statistics_.iterations;
  if (auto logger = spdlog::get("ipem"))
    logger->info("depth-first iteration {}: step bound {}", statistics_.iterations, step_bound_);
  return status_;
}

// ---- best-first: the search tree ----

bool Scheduler::switch_to(std::uint32_t target) {
  if (target == current_) return true;
  // The path from the common ancestor down to the target, found by walking
  // both up to equal depth and then together.
  std::vector<std::uint32_t> down;
  std::uint32_t a = current_, b = target;
  while (nodes_[b].depth > nodes_[a].depth) {
    down.push_back(b);
    b = nodes_[b].parent;
  }
  while (nodes_[a].depth > nodes_[b].depth) a = nodes_[a].parent;
  while (a != b) {
    down.push_back(b);
    a = nodes_[a].parent;
    b = nodes_[b].parent;
  }
  plan_->undo_to(nodes_[a].mark);
  for (auto it = down.rbegin(); it != down.rend(); ++it) {
    Node& node = nodes_[*it];
    const knowledge_sources::ApplyOutcome outcome =
        sources_[node.source].apply(*plan_, node.flaw, node.fix);
    if (outcome.status == ApplyStatus::kNotApplicable && world_moved_under_tree_) {
      // Made before the world moved under the tree: this plan is gone.
      plan_->undo_to(nodes_[a].mark);
      current_ = a;
      ++statistics_.pruned;
      return false;
    }
    if (outcome.status != ApplyStatus::kApplied)
      throw std::logic_error("knowledge source '" + sources_[node.source].info().name +
                             "' did not apply a fix again that it applied before: its apply "
                             "is not deterministic");
    node.mark = plan_->mark();
    ++statistics_.replayed_fixes;
  }
  current_ = target;
  return true;
}

std::optional<double> Scheduler::rate(const Agenda& agenda) {
  std::string what;
  const auto value =
      call_strategy([&] { return strategy_.strategy->evaluate(*plan_, agenda.entries()); }, what);
  if (!value) strategy_failed("evaluate", what);
  return value;
}

RunStatus Scheduler::best_first_cycle() {
  if (open_.empty())
    return finish(RunStatus::kNoSolution, "the search space is exhausted: the problem has no plan");
  const std::uint32_t node = open_.top().node;
  double value = open_.top().value;
  const bool evaluated = open_.top().evaluated;
  open_.pop();
  try {
    if (!switch_to(node)) return status_;
  } catch (const std::logic_error& e) {
    const GuardedKnowledgeSource& source = sources_[nodes_[node].source];
    failure_ = PluginFailure{source.plugin(), source.info().name, "apply", "", e.what()};
    return finish(RunStatus::kStopped, failure_->message());
  }
  const std::unique_ptr<Agenda> agenda = detect();
  if (!agenda) return status_;
  if (!evaluated && !agenda->empty()) {
    // A deferred child: its own value now; refined only if no open plan is
    // better (OpenOrder's "after": it would come after the best one).
    const std::optional<double> own_value = rate(*agenda);
    if (!own_value) return status_;
    if (std::isnan(*own_value) || std::isinf(*own_value)) {
      ++statistics_.pruned;
      return status_;
    }
    value = *own_value;
    const OpenEntry own{value, node, true};
    if (!open_.empty() && OpenOrder{}(own, open_.top())) {
      ++statistics_.put_back;
      open_.push(own);
      return status_;
    }
  }
  ++statistics_.plans_expanded;
  remember_current_flaws(*agenda);
  if (agenda->empty()) {
    std::string reason;
    if (accept(reason)) return finish(RunStatus::kSolved, "the plan has no flaw left");
    ++statistics_.dead_ends;
    return status_;
  }
  bool ready = true;
  const AgendaTask* task = choose(*agenda, ready);
  if (task == nullptr) return status_;
  if (!ready && options_.wait_when_only_held) {
    open_.push(OpenEntry{value, node});  // the same plan again once the world moved
    return finish(RunStatus::kWaiting, "every task left is on hold");
  }
  std::optional<std::vector<Fix>> fixes = ordered_fixes(*task);
  if (!fixes) return status_;
  if (pause_before(*task, *fixes)) return status_;
  const std::uint32_t source = position_of(*task);
  const std::string description = describe_if_asked(source, task->flaw());
  if (auto logger = spdlog::get("ipem"); logger && logger->should_log(spdlog::level::trace))
    logger->trace("expand plan {} (depth {}, value {}, {} steps): {} flaw(s), {} '{}', {} fix(es)",
                  node, nodes_[node].depth, value, plan_size(), agenda->size(),
                  sources_[source].info().flaw_class,
                  sources_[source].describe(*plan_, task->flaw()), fixes->size());
  bool any = false;
  // Deferred children are made last fix first, so that the newest, which
  // the open list takes first among equal values, is the strategy's first.
  const bool deferred =
      settings_.deferred_evaluation &&
      std::all_of(fixes->begin(), fixes->end(), [](const Fix& fix) { return fix.backtrackable; });
  if (deferred) std::reverse(fixes->begin(), fixes->end());
  for (const Fix& fix : *fixes) {
    const std::size_t mark = plan_->mark();
    if (!apply(source, task->flaw(), fix)) {
      if (status_ == RunStatus::kStopped) return status_;
      continue;
    }
    any = true;
    report(source, task->flaw(), fix);
    const auto child = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back(
        Node{node, nodes_[node].depth + 1, source, task->flaw(), fix, plan_->mark(), description});
    if (deferred) {
      open_.push(OpenEntry{value, child, false});
      plan_->undo_to(mark);
      continue;
    }
    current_ = child;
    const std::unique_ptr<Agenda> child_agenda = detect();
    if (!child_agenda) return status_;
    const std::optional<double> child_value = rate(*child_agenda);
    if (!child_value) return status_;
    // A flawless child is a solution now: testing it here saves expanding
    // the whole open list down to its value first.
    if (child_agenda->empty()) {
      std::string reason;
      if (accept(reason)) return finish(RunStatus::kSolved, "the plan has no flaw left");
    } else if (std::isnan(*child_value) || std::isinf(*child_value)) {
      ++statistics_.pruned;
    } else {
      if (!fix.backtrackable) open_ = {};  // a commitment: its alternatives are gone
      open_.push(OpenEntry{*child_value, child});
    }
    plan_->undo_to(mark);
    current_ = node;
    if (!fix.backtrackable) break;
  }
  if (!any) ++statistics_.dead_ends;
  statistics_.open_peak = std::max<std::uint64_t>(statistics_.open_peak, open_.size());
  return status_;
}

}  // namespace ipem::scheduler

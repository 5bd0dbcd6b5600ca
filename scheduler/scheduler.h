#pragma once
// The scheduler of paper section 3.4: the control loop that, cycle after
// cycle, finds the flaws of the partial plan (in parallel, FlawDetector),
// builds the agenda, lets the strategy pick a task and applies one of its
// fixes, recording each decision so that it can be taken back.
//
// One Plan is refined in place; every fix is undoable through the plan's
// event log, so no partial plan is ever copied. The search is a tree of
// decisions: a node is (parent, flaw, fix), and its plan is the root's plan
// with the fixes on the path applied. Depth-first search keeps the current
// path as the decision list and backtracks chronologically: undo to the
// newest decision with an untried fix and try that fix. Best-first search
// keeps the evaluated open nodes of the whole tree; moving to another node
// undoes to the common ancestor and replays the fixes down to it (fixes are
// deterministic, and the plan hands ids back on undo, so a replayed fix
// rebuilds exactly the same plan). A node costs the few dozen bytes of its
// (flaw, fix) pair, whatever the size of its plan.
//
// Decisions whose fix is not backtrackable (executing an action, excising
// what the world took away) are commitments: depth-first search cannot
// backtrack over them, and best-first search drops every alternative to
// them.

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <queue>
#include <string>
#include <utility>
#include <vector>

#include "blackboard/plan.h"
#include "knowledge_sources/guard.h"
#include "knowledge_sources/strategy.h"
#include "scheduler/agenda.h"
#include "scheduler/budget.h"
#include "scheduler/flaw_detector.h"
#include "scheduler/incremental_detector.h"

namespace ipem::scheduler {

enum class RunStatus : std::uint8_t {
  kRunning,     // more cycles to go
  kSolved,      // the plan has no flaw left and was accepted
  kNoSolution,  // the search space is exhausted (or the search reached a commitment)
  kTimeLimit,   // a budget ran out; run() may be called again with more
  kStepLimit,
  kMemoryLimit,
  kStopped,  // a plugin failed and the policy is to stop (failure())
  // Only with SchedulerOptions::pause_at_commitments: the chosen task's
  // first fix cannot be taken back (an execution, an excision the world
  // caused); pending_commitment() says which. The caller commits it (commit())
  // or changes the plan and rebases (rebase()).
  kCommitment,
  // Only with SchedulerOptions::wait_when_only_held: every task left is
  // held (Strategy::ready said no), e.g. on an Ivar nobody has sensed yet;
  // the plan can only move on once the world changes it (rebase()).
  kWaiting,
};

// "running", "solved", "no solution", "time limit", ...
std::string_view to_string(RunStatus status);

// What the scheduler did, for `ipem plan`'s report and the benchmarks.
struct Statistics {
  std::uint64_t cycles = 0;
  std::uint64_t plans_created = 0;   // fixes applied to make a new partial plan
  std::uint64_t plans_expanded = 0;  // partial plans whose task was worked on
  std::uint64_t dead_ends = 0;       // plans with an unfixable task, or all fixes refused
  std::uint64_t backtracks = 0;      // depth-first undos to an earlier decision
  std::uint64_t pruned = 0;          // best-first children evaluated as dead ends
  std::uint64_t fixes_not_applicable = 0;
  std::uint64_t plugin_failures = 0;     // failures skipped under kSkipFix
  std::uint64_t rejected_solutions = 0;  // flawless plans accept_solution refused
  std::uint64_t replayed_fixes = 0;      // best-first fixes re-applied to switch plans
  std::uint64_t open_peak = 0;           // best-first: the largest open list
  // Best-first with deferred evaluation: plans rated when taken and put
  // back behind a better open plan (each costs a cycle that refines
  // nothing; a strategy whose ordered fixes name the plan it will refine
  // keeps this low).
  std::uint64_t put_back = 0;
  std::uint64_t iterations = 1;                         // depth-first: deepening iterations
  std::uint64_t step_bound = 0;                         // depth-first: the last bound (0: none)
  std::map<std::string, std::uint64_t> fixed_by_class;  // fixes applied, by flaw class
  std::chrono::duration<double> time{0};
  std::uint64_t peak_memory_bytes = 0;
};

// One decision, as reported to SchedulerOptions::on_decision.
struct DecisionRecord {
  std::uint64_t cycle = 0;
  std::uint32_t source = 0;  // registry index of the knowledge source (Flaw::source)
  std::string knowledge_source;
  std::string flaw_class;
  std::string flaw;      // the knowledge source's describe()
  std::string fix_kind;  // the name in its info's fix_kinds
  bool backtrackable = true;
};

// The strategy with the names that reports use; its calls are guarded: an
// exception from it stops the run with a PluginFailure.
struct StrategyHandle {
  std::shared_ptr<const knowledge_sources::Strategy> strategy;
  std::string name;
  std::string plugin;
};

struct SchedulerOptions {
  int threads = 2;  // detection arena size
  std::size_t detection_block_size = 32;
  knowledge_sources::OnPluginFailure on_plugin_failure = knowledge_sources::OnPluginFailure::kStop;
  // Asked about a plan without flaws (e.g. extract and validate it); false,
  // with the reason in the string, makes that plan a dead end. Unset:
  // every flawless plan is a solution.
  std::function<bool(const blackboard::Plan&, std::string& reason)> accept_solution;
  // Called for every fix applied to make a new plan (costly: it describes
  // the flaw); unset by default.
  std::function<void(const DecisionRecord&)> on_decision;

  // For an executive (scheduler/executive.h), which interleaves the search
  // with a world that changes under it:
  // - stop before a commitment instead of applying it (kCommitment), so the
  //   executive can start the action on an effector first;
  // - stop when only held tasks are left (kWaiting) instead of working on
  //   one that cannot succeed yet;
  // - describe each decision when it is taken, for path();
  // - depth-first only: on a dead end, backtrack past commitments to
  //   earlier choice points (the paper's first policy, 3.4.1) instead of
  //   giving up there; crossed_commitment() then tells the caller that what
  //   the world did since must be posted again.
  bool pause_at_commitments = false;
  bool wait_when_only_held = false;
  bool describe_decisions = false;
  bool backtrack_over_commitments = false;

  // Detection driven by events (incremental_detector.h): every knowledge
  // source's flaws are kept from cycle to cycle and detected again only
  // after an event in its triggers, and only at the steps the events touch
  // for a source that declares anchored detection. The result is the same
  // as with it off (every source over every step on every cycle).
  bool incremental_detection = true;
  // Checks the above on every cycle: also detects over every step and
  // compares; a difference throws std::logic_error naming the source, the
  // flaws and the events since the last detection. Also switched on by the
  // environment variable IPEM_VERIFY_DETECTION (any value but empty or 0),
  // so that a whole test suite's runs are checked.
  bool verify_detection = false;
};

// A commitment the scheduler stopped before (kCommitment).
struct PendingCommitment {
  std::uint32_t source = 0;  // position in the scheduler's sources
  knowledge_sources::Flaw flaw;
  knowledge_sources::Fix fix;
  DecisionRecord record;  // with the flaw described
};

class Scheduler {
 public:
  // `plan` must outlive the scheduler; its present state is the root of the
  // search. Throws std::invalid_argument for no source, a null strategy or
  // a bad option.
  Scheduler(blackboard::Plan& plan, std::vector<knowledge_sources::GuardedKnowledgeSource> sources,
            StrategyHandle strategy, SchedulerOptions options = {});
  Scheduler(const Scheduler&) = delete;
  Scheduler& operator=(const Scheduler&) = delete;

  // One cycle: expand one partial plan (best-first) or take one decision or
  // backtrack (depth-first). Returns the status after it; a no-op once the
  // status is final (solved, no solution, stopped).
  RunStatus step();
  // Cycles until the status is not kRunning or `budget` runs out.
  RunStatus run(const Budget& budget);

  RunStatus status() const { return status_; }
  // Why the status is what it is, in a sentence (e.g. which budget ran out).
  const std::string& status_message() const { return status_message_; }
  const std::optional<knowledge_sources::PluginFailure>& failure() const { return failure_; }
  const Statistics& statistics() const { return statistics_; }

  // ---- for an executive ----
  // The commitment the scheduler stopped before, while kCommitment.
  const std::optional<PendingCommitment>& pending_commitment() const { return pending_; }
  // Applies the pending commitment to the current plan and makes the result
  // the root of the search (its alternatives are gone). kRunning after it;
  // kStopped if the knowledge source failed, kNoSolution if it refused.
  RunStatus commit();
  // The caller changed the plan itself (the world's changes, posted from
  // plan mark `changes_from` on). Depth-first keeps the decisions before
  // it, behind a barrier it does not backtrack over, and goes on. Best-first:
  // when the change breaks nothing (the current plan has exactly the flaws
  // it had before: the world only confirmed a prediction or touched facts
  // nothing relies on) and consists of world events only (CWD facts, step
  // states, settled Ivars), the search tree is kept: the change is moved
  // to the root (undone with the path, posted again there, the path
  // replayed), so every open plan now sees it, and the status (a pending
  // commitment, say) is what it was. Otherwise the current plan becomes the
  // root and the other open plans, made against the old world, are dropped.
  // Either way the strategy is told (Strategy::new_root).
  void rebase(std::size_t changes_from);
  // Whether the last rebase kept the search tree.
  bool last_rebase_kept_tree() const { return last_rebase_kept_tree_; }
  // The decisions that made the current plan from the last commitment or
  // rebase, oldest first (descriptions with describe_decisions).
  std::vector<DecisionRecord> path() const;
  // True once depth-first backtracking undid a commitment or a rebase
  // (backtrack_over_commitments); reading it clears it.
  bool take_crossed_commitment() { return std::exchange(crossed_commitment_, false); }
  // Switches SchedulerOptions::wait_when_only_held for the cycles to come:
  // an executive that knows no answer from the world is on its way lets the
  // search work on held tasks, as planning does, rather than wait for nothing.
  void set_wait_when_only_held(bool wait) { options_.wait_when_only_held = wait; }
  // The knowledge sources in scheduler order (PendingCommitment::source).
  const knowledge_sources::GuardedKnowledgeSource& source(std::uint32_t position) const {
    return sources_[position];
  }
  const knowledge_sources::SearchSettings& search_settings() const { return settings_; }
  // After kSolved, the solution; otherwise the plan of the current node.
  const blackboard::Plan& plan() const { return *plan_; }

 private:
  static constexpr std::uint32_t kNoNode = 0xffffffffu;

  struct Node {
    std::uint32_t parent = kNoNode;
    std::uint32_t depth = 0;
    std::uint32_t source = 0;  // position in sources_ of the fix's knowledge source
    knowledge_sources::Flaw flaw;
    knowledge_sources::Fix fix;
    std::size_t mark = 0;     // plan.mark() once applied; valid on the current path
    std::string description;  // describe_decisions: the flaw, when the fix was made
  };

  struct Decision {  // one entry of the depth-first decision list
    std::uint32_t source = 0;
    knowledge_sources::Flaw flaw;
    std::vector<knowledge_sources::Fix> fixes;
    std::size_t next = 0;    // the fix to try next
    std::size_t mark = 0;    // plan.mark() before any of its fixes
    bool committed = false;  // the applied fix was not backtrackable
    // Commitments: plan.mark() right after it, where a deepening iteration
    // restarts (it cannot go back further).
    std::size_t after_mark = 0;
    bool barrier = false;     // a rebase: the world changed the plan, no fix
    std::string description;  // describe_decisions
  };

  struct OpenEntry {
    double value = 0;
    std::uint32_t node = 0;
    // False for a child waiting at its parent's value
    // (SearchSettings::deferred_evaluation), and then for a new root too,
    // whose value is not known yet: it is rated when taken, so that its
    // children wait at a real value (at 0, the first child rated would be
    // worse than each of its siblings, and they would all be rated before
    // it is refined).
    bool evaluated = true;
  };
  struct OpenOrder {  // priority_queue is a max-heap: "a after b"
    bool operator()(const OpenEntry& a, const OpenEntry& b) const {
      if (a.value != b.value) return a.value > b.value;
      return a.node < b.node;  // ties: the newest node first
    }
  };

  // The open list holding only `node`, a new root (unrated under deferred
  // evaluation: OpenEntry::evaluated).
  void open_at_root(std::uint32_t node);
  // Tells the strategy the search goes on from the current plan.
  void tell_new_root(knowledge_sources::RootChange change);
  // rebase's best-first case that keeps the tree; false (plan unchanged)
  // when the change does not qualify.
  bool keep_tree_after(std::size_t changes_from);
  // The flaws of the current plan, as the last detection on it found them.
  void remember_current_flaws(const Agenda& agenda);

  RunStatus depth_first_cycle();
  RunStatus best_first_cycle();
  RunStatus backtrack();
  // Iterative deepening: the next iteration, with a larger step bound.
  RunStatus deepen();

  // Detection (scheduler_detection.cc): incremental, full, or both
  // compared.
  void start_detection();
  std::unique_ptr<Agenda> detect();
  DetectionResult detect_flaws();
  // The task to work on, or null after a failure that stops the run.
  const AgendaTask* choose(const Agenda& agenda, bool& ready);
  // pause_at_commitments: stops before `fixes` when the first is a
  // commitment; true when it did.
  bool pause_before(const AgendaTask& task, const std::vector<knowledge_sources::Fix>& fixes);
  DecisionRecord record_of(std::uint32_t source, const knowledge_sources::Flaw& flaw,
                           const knowledge_sources::Fix& fix, std::string description) const;
  std::string describe_if_asked(std::uint32_t source, const knowledge_sources::Flaw& flaw) const;
  // The task's fixes in the strategy's order; nullopt when the run stops.
  std::optional<std::vector<knowledge_sources::Fix>> ordered_fixes(const AgendaTask& task);
  // Applies one fix through its guard; true when the plan changed.
  bool apply(std::uint32_t source, const knowledge_sources::Flaw& flaw,
             const knowledge_sources::Fix& fix);
  bool accept(std::string& reason);
  // Moves the plan to `node`; false when a fix on the way no longer
  // applies because the world moved under the tree (the node is dropped).
  bool switch_to(std::uint32_t node);
  std::size_t plan_size() const;
  std::uint32_t position_of(const AgendaTask& task) const;
  // Counts a fix applied to make a new plan and tells on_decision.
  void report(std::uint32_t source, const knowledge_sources::Flaw& flaw,
              const knowledge_sources::Fix& fix);

  // Applies the policy to a failure; true when the run goes on.
  bool handle(knowledge_sources::PluginFailure failure);
  RunStatus strategy_failed(std::string_view call, std::string what);
  // The strategy's evaluate on the current plan with its agenda; nullopt,
  // the run stopped, when the strategy threw.
  std::optional<double> rate(const Agenda& agenda);
  RunStatus finish(RunStatus status, std::string message);
  std::string exhausted_message() const;

  blackboard::Plan* plan_;
  std::vector<knowledge_sources::GuardedKnowledgeSource> sources_;
  std::vector<const knowledge_sources::GuardedKnowledgeSource*> sources_by_index_;
  std::vector<const knowledge_sources::GuardedKnowledgeSource*> source_list_;
  StrategyHandle strategy_;
  knowledge_sources::SearchSettings settings_;
  SchedulerOptions options_;
  FlawDetector detector_;
  std::unique_ptr<IncrementalDetector> incremental_;
  bool verify_detection_ = false;

  RunStatus status_ = RunStatus::kRunning;
  std::string status_message_;
  std::optional<knowledge_sources::PluginFailure> failure_;
  Statistics statistics_;

  // Depth-first.
  std::vector<Decision> decisions_;
  std::size_t root_mark_ = 0;
  std::size_t step_bound_ = 0;
  bool bound_cut_ = false;

  // Best-first.
  std::vector<Node> nodes_;
  std::uint32_t current_ = 0;
  std::priority_queue<OpenEntry, std::vector<OpenEntry>, OpenOrder> open_;
  std::uint32_t root_ = 0;  // the node of the last commitment or rebase

  std::optional<PendingCommitment> pending_;
  bool crossed_commitment_ = false;

  // For rebase: the flaws of node current_ when it was last expanded, and
  // whether a world change was moved under the tree since it was built.
  std::vector<knowledge_sources::Flaw> current_flaws_;
  std::uint32_t current_flaws_node_ = kNoNode;
  bool world_moved_under_tree_ = false;
  bool last_rebase_kept_tree_ = false;
};

}  // namespace ipem::scheduler

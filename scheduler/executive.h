#pragma once
// The executive of paper sections 3.3 to 5: planning, execution and
// monitoring in one loop over one partial plan. The scheduler elaborates the
// plan cycle by cycle; when its strategy picks a fix that cannot be taken
// back (an execution, an excision the world caused) the scheduler stops
// before it and the executive commits it, starting the action on an
// effector (sim/effector.h) first. Between cycles the world's observations
// reach the blackboard as CWD events (a fact added or deleted), and an
// execution that finished, failed or outlived its time-out makes its step
// timed out; the knowledge sources then find and fix the flaws that creates
// (unsupported and unextended ranges, timed-out actions). The plan is
// repaired where it broke, not made again.
//
// The executive knows no flaw class but one: a commitment of class
// kUnexecutedActionClass waits for a free effector. Which action to start
// it reads from the plan: every step the commitment moved to kExecuting.
// Steps of synthetic actions (names starting with "__", e.g. a method's
// preconditions) are bookkeeping: they time out at once, no effector runs.
//
// Held tasks (Strategy::ready says no) make the executive wait for the
// world only while something runs: only an execution can answer an Ivar.
// With nothing running, the search works on them as planning does (a
// strategy may hold what it merely postpones, such as a conflict that only
// possibly codesignates) until a commitment or the world changes the plan.
//
// When the search below a commitment is exhausted, one of the paper's two
// policies (3.4.1) applies: carry on backtracking past the commitment to
// earlier choice points (depth-first strategies only; what the world did
// since is posted again), or start afresh on a new plan for the same goals
// from what is known of the world now. A flawless plan none of whose steps
// can ever start, with nothing left to happen in the world, is such a dead
// end too, and starts afresh. Either way a dead end with no new observation
// since the last fresh start means the goals cannot be reached.
//
// Time is the effector's. With cycle_time > 0 every planning cycle costs
// that much simulated time, so the world can change while the planner
// thinks, as the paper's mischievous baby does; with `realtime` the clock is
// the wall clock (scaled by realtime_speed) and the executive sleeps until
// the next thing is due.

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "blackboard/plan.h"
#include "blackboard/schema.h"
#include "knowledge_sources/guard.h"
#include "scheduler/budget.h"
#include "scheduler/scheduler.h"
#include "sim/effector.h"

namespace ipem::scheduler {

// The flaw class whose commitment starts an action (paper 3.3.2).
inline constexpr std::string_view kUnexecutedActionClass = "unexecuted-action";

enum class BacktrackPolicy : std::uint8_t {
  kCarryOn,  // past commitments to earlier choice points, then afresh
  kAfresh,   // a new plan with the same goals
};
std::string_view to_string(BacktrackPolicy policy);  // "carry-on", "afresh"
std::optional<BacktrackPolicy> parse_backtrack_policy(std::string_view text);

// One entry of the run's trace: what the planner decided, what was
// executed, what the world did. Enough, with the scenario, to follow the
// run decision by decision (`ipem run --trace`).
struct TraceEvent {
  enum class Kind : std::uint8_t {
    kDecision,     // a fix on the path to the plan the search went on with
    kCommitment,   // a fix that cannot be taken back, applied
    kStarted,      // an action started on an effector
    kObserved,     // the world added or deleted a fact (observation set)
    kSensed,       // an execution revealed its Ivars (observation set)
    kFinished,     // an execution ended as intended
    kFailed,       // an execution gave up
    kTimedOut,     // a step timed out: finished, failed, or past its time-out
    kBacktracked,  // carry-on: the search went back past a commitment
    kRestarted,    // afresh: a new plan for the same goals
    kWaiting,      // nothing to do until the world moves
    kDone,         // the run ended; text says how
  };
  Kind kind = Kind::kDecision;
  sim::Time time = 0;
  std::uint64_t cycle = 0;
  std::string text;  // one readable line
  std::optional<DecisionRecord> decision;
  std::optional<sim::Observation> observation;
  std::optional<sim::ExecutionId> execution;
  blackboard::StepId step = blackboard::kNoStep;
};
std::string_view to_string(TraceEvent::Kind kind);  // "decision", "commitment", ...

enum class ExecutionOutcome : std::uint8_t {
  kGoalsAchieved,  // the plan is down to BEGIN and END, END supported by the CWD
  kUnreachable,    // no plan from what is known of the world, or stuck
  kStopped,        // a plugin failed
  kWorldFailed,    // the effector failed (Effector::failure()): its world died, hung, babbled
  kHorizon,        // the simulated time ran past the horizon
  kBudget,         // a budget of the loop (wall time, cycles, memory) ran out
};
std::string_view to_string(ExecutionOutcome outcome);

struct ExecutionResult {
  ExecutionOutcome outcome = ExecutionOutcome::kUnreachable;
  std::string message;  // why, in a sentence
  sim::Time time = 0;   // the effector's clock at the end
  std::uint64_t cycles = 0;
  std::uint64_t executions = 0;    // actions started on an effector
  std::uint64_t observations = 0;  // fact changes posted to the CWD
  std::uint64_t restarts = 0;
  std::uint64_t commitments = 0;
};

struct ExecutiveOptions {
  // Threads, detection blocks and the plugin-failure policy; the executive
  // sets the flags it needs itself.
  SchedulerOptions scheduler;
  BacktrackPolicy policy = BacktrackPolicy::kAfresh;
  sim::Time cycle_time = 0;          // simulated time one planning cycle takes
  std::optional<sim::Time> horizon;  // give up once the clock passes it
  std::uint64_t max_restarts = 8;    // fresh starts in one run
  // How many cycles the search may spend after the world changed before it
  // reaches an execution again, or a plan with nothing left to do (the
  // excisions the world caused come on the way and do not count as
  // arriving); past that the executive
  // starts afresh, as after a dead end (at most max_restarts times; then the
  // repair goes on unbounded). A plan-space repair keeps every range it can,
  // and some changes leave the old ranges unrepairable without the search
  // proving it quickly (one arm, one `arm-empty` chain through the whole
  // plan). Unset: as many cycles as the plan took since its last fresh
  // start, and at least kMinimumRepairCycles, so giving up costs at most
  // about what planning again does. 0: never give up.
  std::optional<std::uint64_t> repair_cycles;
  static constexpr std::uint64_t kMinimumRepairCycles = 100;
  Budget budget;                // over the whole run
  bool realtime = false;        // the effector's clock follows the wall clock
  double realtime_speed = 1.0;  // simulated time units per wall-clock second
  // Told of every trace event as it happens.
  std::function<void(const TraceEvent&)> on_event;
  // Called before every cycle, e.g. to let a person change the world
  // (`ipem run --interactive`); what it changes in the world arrives as
  // observations like any other change.
  std::function<void(const blackboard::Plan&, sim::Time now)> before_cycle;
  // Called after every cycle with the plan the search goes on with.
  std::function<void(const blackboard::Plan&, std::uint64_t cycle, sim::Time now)> after_cycle;
};

class Executive {
 public:
  // `task`, `effector` and the sources' plugins must outlive the executive.
  // The effector's world must start in the problem's init (the CWD does).
  // Throws std::invalid_argument for no source or a null strategy.
  Executive(const blackboard::PlanningTask& task,
            std::vector<knowledge_sources::GuardedKnowledgeSource> sources, StrategyHandle strategy,
            sim::Effector& effector, ExecutiveOptions options = {});
  Executive(const Executive&) = delete;
  Executive& operator=(const Executive&) = delete;
  ~Executive();

  // Plans, executes and monitors until the goals are achieved or cannot be.
  ExecutionResult run();

  const blackboard::Plan& plan() const { return *plan_; }
  const Scheduler& scheduler() const { return *scheduler_; }

 private:
  struct Running {
    blackboard::StepId step = blackboard::kNoStep;  // kNoStep after a fresh start
    sim::Time deadline = 0;
    std::string action;  // "(move a b c)"
  };

  void make_scheduler();
  // The search below the last commitment or world change is at a dead end
  // (`why`): starts afresh, or ends the run when that cannot help (no new
  // observation since the last fresh start, or max_restarts reached).
  std::optional<ExecutionResult> dead_end(const std::string& why);
  void restart();
  // A world change arrived: starts the repair's cycle budget unless one runs.
  void start_repair_clock();
  // Posts observations and time-outs due by now; rebases when the plan changed.
  void take_in(const std::vector<sim::Observation>& observations);
  void advance_to(sim::Time until);
  // Advances to the next thing due; false when nothing ever will be.
  bool wait_for_world();
  void handle_commitment();
  // After a commitment or a world change: only held tasks make the
  // scheduler wait again (holds_taken_ undone).
  void wait_for_holds_again();
  void start_executions(std::size_t since_mark);
  bool goals_achieved() const;
  // The CWD made equal to what the executive believes the world to be, and
  // executions the plan forgot marked again (after carry-on backtracking).
  void resync();
  void emit_path();
  void emit(TraceEvent::Kind kind, std::string text);
  void emit(TraceEvent event);
  std::optional<ExecutionResult> check_limits();
  ExecutionResult finish(ExecutionOutcome outcome, std::string message);
  std::string ground_action_text(const sim::GroundAction& action) const;

  const blackboard::PlanningTask* task_;
  std::vector<knowledge_sources::GuardedKnowledgeSource> sources_;
  StrategyHandle strategy_;
  sim::Effector* effector_;
  ExecutiveOptions options_;

  std::unique_ptr<blackboard::Plan> plan_;
  std::unique_ptr<Scheduler> scheduler_;
  std::set<blackboard::GroundAtom> believed_;  // the world as observed so far
  std::map<sim::ExecutionId, Running> running_;
  std::uint64_t observation_serial_ = 0;  // observations taken in, ever
  std::uint64_t serial_at_restart_ = 0;
  bool restarted_once_ = false;
  std::string stopped_message_;  // set when something outside the scheduler stops the run
  ExecutionResult result_;
  std::chrono::steady_clock::time_point wall_start_;
  sim::Time clock_start_ = 0;
  std::uint64_t cycle_ = 0;
  std::uint64_t fresh_start_cycle_ = 0;  // cycle_ when the plan was last started afresh
  // While a repair is under way: the cycle by which it must reach a
  // commitment (ExecutiveOptions::repair_cycles).
  std::optional<std::uint64_t> repair_deadline_;
  // The scheduler was told to work on held tasks: it waited while nothing
  // was running, so nothing could release them.
  bool holds_taken_ = false;
};

}  // namespace ipem::scheduler

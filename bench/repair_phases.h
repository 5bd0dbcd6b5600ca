#pragma once
// The phases of one bench/repair_latency run (docs/performance.md, "Repair
// latency"): a generated problem is planned, executed and monitored by the
// project's executive (scheduler/executive.h) in a simulated world
// (bench/repair_events.h) until one world event; the repair after it is
// timed; then the changed state is planned again from scratch.
//
//   initial  from the problem's text (read, prepared) to the first plan with
//            nothing left but executions: the executive's first commitment
//            of class unexecuted-action, or a solved plan;
//   (execution) the executive executes that plan as it always does: it
//            commits executions up to the free effectors, takes in the
//            finished actions' effects, times their steps out, commits the
//            excisions the world caused, repairs what their observations
//            break; the event comes after k actions started, k drawn from
//            the seed between 0 and half the initial plan's actions (at
//            most MeasureOptions::max_started);
//   repair   from the event reaching the executive to the next plan with
//            nothing left but executions, under the executive's own rules:
//            the cycle budget (ExecutiveOptions::repair_cycles, unset: its
//            default) and the fresh start after it;
//   scratch  the project's planning from scratch on the changed state: the
//            problem written again with the CWD the repair started from as
//            its init, read, prepared, planned to ready by a new scheduler
//            and strategy (so grounding and the heuristic tables of the new
//            task are counted; loading plugins, the actions still running on
//            other effectors and their pending effects are left out, as the
//            executive's own fresh start leaves them out).
// Each phase (and the execution up to the event) has its own time limit.

#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bench/problem_family.h"
#include "bench/repair_events.h"
#include "blackboard/plan.h"
#include "knowledge_sources/guard.h"
#include "knowledge_sources/registry.h"
#include "scheduler/scheduler.h"

namespace ipem::bench {

// The planner as `ipem run` assembles it, from the statically linked
// built-in plugins.
class Planners {
 public:
  Planners();

  struct Assembly {
    std::vector<knowledge_sources::GuardedKnowledgeSource> sources;
    scheduler::StrategyHandle strategy;
  };
  // A fresh strategy and fresh instances of every knowledge source, each
  // given the settings the strategy requires (as apps::assemble does for
  // execution). `spec` is "NAME" or "NAME/KEY=VALUE/...". Throws
  // std::invalid_argument for an unknown strategy or a bad option.
  Assembly assemble(const std::string& spec) const;
  // A scheduler over `plan` (pause_at_commitments) with a fresh assembly.
  std::unique_ptr<scheduler::Scheduler> make(blackboard::Plan& plan, const std::string& spec,
                                             int threads) const;

 private:
  knowledge_sources::Registry registry_;
};

// How one phase ended.
struct Phase {
  bool ready = false;
  std::string status = "-";  // "ready", "solved", "time limit", "unreachable", ...
  double seconds = 0;
  std::uint64_t cycles = 0;
  std::size_t steps = 0;  // the plan's actions at the end (BEGIN and END left out)
};

struct RepairPhase : Phase {
  bool afresh = false;         // the executive started afresh on the way
  std::size_t unexecuted = 0;  // unexecuted steps just before the event
  std::size_t kept = 0;        // of those, alive in the repaired plan
};

struct RunConfig {
  const ProblemFamily* family = nullptr;
  int size = 0;
  int effectors = 1;
  int seed = 0;
  std::string strategy;
  EventKind event = EventKind::kMove;
};

struct Run {
  RunConfig config;
  Phase initial;
  bool event_happened = false;
  std::string event = "-";  // what happened, or why nothing did
  // From the initial plan to the event (or to the end, without one): the
  // executive's ordinary execution and monitoring, and the actions it
  // started meanwhile.
  double execution_seconds = 0;
  std::uint64_t started_before = 0;
  std::optional<RepairPhase> repair;  // set once the event happened
  std::optional<Phase> scratch;       // likewise
};

// A sampling profiler's control and acknowledgement FIFOs (`perf record
// -D -1 --control fifo:CTL,ACK`): it is enabled when the event reaches the
// executive and disabled when the repair ends, each command waited for, so
// that a profile holds the repairs and nothing else.
class ProfilerControl {
 public:
  ProfilerControl(const std::string& control, const std::string& ack);
  void command(const char* text);  // "enable", "disable"

 private:
  std::ofstream control_;
  std::ifstream ack_;
};

struct MeasureOptions {
  double time_limit = 60;  // seconds per phase
  int threads = 1;
  std::string write_problems;  // a folder, or empty
  // The event comes once k actions have started, k drawn between 0 and
  // half the initial plan's actions, and at most this many when set.
  std::optional<int> max_started;
  ProfilerControl* profiler = nullptr;  // none by default
};

// One run. `domain_text` is the family's domain file.
Run measure(const Planners& planners, const RunConfig& config, const std::string& domain_text,
            const MeasureOptions& options);

// The problem text with its (:init ...) replaced by `facts`.
std::string with_init(const std::string& problem_text, const blackboard::PlanningTask& task,
                      const std::vector<blackboard::GroundAtom>& facts);

}  // namespace ipem::bench

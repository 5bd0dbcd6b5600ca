// Names of the executive's enums, for traces and messages.

#include "scheduler/executive.h"

namespace ipem::scheduler {

std::string_view to_string(BacktrackPolicy policy) {
  return policy == BacktrackPolicy::kCarryOn ? "carry-on" : "afresh";
}

std::optional<BacktrackPolicy> parse_backtrack_policy(std::string_view text) {
  if (text == "carry-on") return BacktrackPolicy::kCarryOn;
  if (text == "afresh") return BacktrackPolicy::kAfresh;
  return std::nullopt;
}

std::string_view to_string(TraceEvent::Kind kind) {
  switch (kind) {
    case TraceEvent::Kind::kDecision:
      return "decision";
    case TraceEvent::Kind::kCommitment:
      return "commitment";
    case TraceEvent::Kind::kStarted:
      return "started";
    case TraceEvent::Kind::kObserved:
      return "observed";
    case TraceEvent::Kind::kSensed:
      return "sensed";
    case TraceEvent::Kind::kFinished:
      return "finished";
    case TraceEvent::Kind::kFailed:
      return "failed";
    case TraceEvent::Kind::kTimedOut:
      return "timed-out";
    case TraceEvent::Kind::kBacktracked:
      return "backtracked";
    case TraceEvent::Kind::kRestarted:
      return "restarted";
    case TraceEvent::Kind::kWaiting:
      return "waiting";
    case TraceEvent::Kind::kDone:
      return "done";
  }
  return "?";
}

std::string_view to_string(ExecutionOutcome outcome) {
  switch (outcome) {
    case ExecutionOutcome::kGoalsAchieved:
      return "goals achieved";
    case ExecutionOutcome::kUnreachable:
      return "unreachable";
    case ExecutionOutcome::kStopped:
      return "stopped";
    case ExecutionOutcome::kWorldFailed:
      return "world failed";
    case ExecutionOutcome::kHorizon:
      return "horizon";
    case ExecutionOutcome::kBudget:
      return "budget";
  }
  return "?";
}

}  // namespace ipem::scheduler

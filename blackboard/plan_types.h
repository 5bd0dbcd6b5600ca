#pragma once
// The vocabulary of the partial plan (paper section 3.2) that the plan, its
// events and every knowledge source share: step kinds and states, literals
// instantiated over codesignation nodes, protection ranges and the owners of
// the bindings the plan posts itself.

#include <cstdint>
#include <limits>
#include <span>
#include <string_view>

#include "blackboard/codesignation.h"
#include "blackboard/ordering.h"
#include "blackboard/schema.h"

namespace ipem::blackboard {

using RangeId = std::uint32_t;
// A slot of the current world description; a removed fact's slot stays dead.
using CwdFactId = std::uint32_t;

inline constexpr StepId kBeginStep = 0;
inline constexpr StepId kEndStep = 1;
inline constexpr StepId kNoStep = std::numeric_limits<StepId>::max();
// In the bindings passed to Plan::add_*_step: leave this argument a fresh
// variable instead of codesignating it with anything.
inline constexpr VarId kFreshVariable = std::numeric_limits<VarId>::max();

enum class StepKind : std::uint8_t { kBegin, kEnd, kPrimitive, kCompound };

// Execution state of a step (paper 3.3): executed-and-live actions keep
// predicting effects until they time out and are excised.
enum class StepState : std::uint8_t { kUnexecuted, kExecuting, kTimedOut };

constexpr std::string_view to_string(StepKind kind) {
  switch (kind) {
    case StepKind::kBegin:
      return "begin";
    case StepKind::kEnd:
      return "end";
    case StepKind::kPrimitive:
      return "primitive";
    case StepKind::kCompound:
      return "compound";
  }
  return "?";
}

constexpr std::string_view to_string(StepState state) {
  switch (state) {
    case StepState::kUnexecuted:
      return "unexecuted";
    case StepState::kExecuting:
      return "executing";
    case StepState::kTimedOut:
      return "timed-out";
  }
  return "?";
}

// A precondition or effect of one step, its arguments being codesignation
// nodes (a constant of the schema is the object's own node). The span points
// into storage the plan keeps stable for the step's lifetime.
struct PlanLiteral {
  PredicateId predicate = 0;
  bool positive = true;
  std::span<const VarId> args;
};

// A protection range: `producer`'s effect supports `consumer`'s precondition.
// When the producer is BEGIN, `effect` names a CWD slot instead of an effect.
struct Range {
  RangeId id = 0;
  StepId producer = 0;
  std::uint32_t effect = 0;
  StepId consumer = 0;
  std::uint32_t precondition = 0;
};

// Range::effect of a closed-world range (Plan::add_closed_world_range):
// BEGIN supports a negative precondition because its atom is absent from
// the CWD. PDDL's init is complete, so what it does not list is false.
inline constexpr std::uint32_t kClosedWorldEffect = std::numeric_limits<std::uint32_t>::max();

// Owners of the bindings the plan posts for its own structures, so removing
// a step or range withdraws exactly what it added. Knowledge sources choose
// their owners below kFirstStepOwner (0 is kNoOwner: never withdrawn).
inline constexpr ConstraintOwner kFirstStepOwner = ConstraintOwner{1} << 30;
inline constexpr ConstraintOwner kFirstRangeOwner = ConstraintOwner{1} << 31;
constexpr ConstraintOwner step_owner(StepId step) { return kFirstStepOwner + step; }
constexpr ConstraintOwner range_owner(RangeId range) { return kFirstRangeOwner + range; }

}  // namespace ipem::blackboard

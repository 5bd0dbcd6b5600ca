#pragma once
// Blackboard events: every mutation of a Plan is one Event in its log, so
// knowledge sources can declare the kinds that trigger them as an EventMask
// (HEARSAY-II style) and the plan can undo any suffix of its history exactly.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "blackboard/plan_types.h"

namespace ipem::blackboard {

enum class EventKind : std::uint8_t {
  kStepAdded,
  kStepRemoved,
  kOrderAdded,
  kOrderRemoved,
  kBindingAdded,
  kSeparationAdded,
  kBindingsWithdrawn,
  kRangeAdded,
  kRangeRemoved,
  kCwdFactAdded,
  kCwdFactRemoved,
  kStepStateChanged,
  kStepExpanded,
  kVariableAdded,
  kIvarSettled,
  kRangeKept,
};
inline constexpr std::size_t kEventKindCount = 16;

// A set of event kinds, one bit per kind.
using EventMask = std::uint32_t;

constexpr EventMask event_mask(EventKind kind) {
  return EventMask{1} << static_cast<unsigned>(kind);
}
constexpr EventMask operator|(EventKind a, EventKind b) { return event_mask(a) | event_mask(b); }
constexpr EventMask operator|(EventMask mask, EventKind kind) { return mask | event_mask(kind); }
constexpr bool mask_contains(EventMask mask, EventKind kind) {
  return (mask & event_mask(kind)) != 0;
}
inline constexpr EventMask kNoEvents = 0;
inline constexpr EventMask kAllEvents = (EventMask{1} << kEventKindCount) - 1;

// Every kind in declaration order, for listings.
std::span<const EventKind> all_event_kinds();
// The kind's name as the CLI lists it, e.g. "StepAdded".
std::string_view to_string(EventKind kind);
// Case-insensitive inverse of to_string.
std::optional<EventKind> parse_event_kind(std::string_view name);
// A mask from names separated by ',' or '|' (spaces allowed); "all" and
// "none" are accepted. Nullopt when a name is unknown.
std::optional<EventMask> parse_event_mask(std::string_view names);
// The names in `mask`, comma separated in declaration order.
std::string describe_event_mask(EventMask mask);

// One blackboard event. Which fields are meaningful depends on `kind`:
//   StepAdded, StepRemoved          step (StepAdded includes the step's own
//                                   variables and the bindings it owns; the
//                                   removal's ranges and bindings come first
//                                   as events of their own)
//   OrderAdded, OrderRemoved        step < other_step (an explicit edge)
//   BindingAdded, SeparationAdded   lhs, rhs, owner
//   BindingsWithdrawn               owner
//   RangeAdded, RangeRemoved        range
//   CwdFactAdded, CwdFactRemoved    fact
//   StepStateChanged                step, old_state, new_state
//   StepExpanded                    step (the compound), method; the children
//                                   are Plan::children(step)
//   VariableAdded                   lhs (the new node, of no step)
//   IvarSettled                     lhs (the Ivar the world answered)
//   RangeKept                       range (Plan::keep_range: producers that
//                                   reached the plan until now no longer
//                                   count as alternatives to it)
// Unused fields keep their defaults, so events compare field by field.
struct Event {
  EventKind kind = EventKind::kStepAdded;
  StepId step = kNoStep;
  StepId other_step = kNoStep;
  RangeId range = 0;
  VarId lhs = 0;
  VarId rhs = 0;
  ConstraintOwner owner = kNoOwner;
  CwdFactId fact = 0;
  StepState old_state = StepState::kUnexecuted;
  StepState new_state = StepState::kUnexecuted;
  MethodId method = 0;

  friend bool operator==(const Event&, const Event&) = default;
};

// Whether the event is the world's, not the planner's: a CWD fact added or
// removed, an Ivar settled, a step timed out. Each one moves the plan's world
// clock (Plan::world_epoch).
inline bool is_world_event(const Event& event) {
  return event.kind == EventKind::kCwdFactAdded || event.kind == EventKind::kCwdFactRemoved ||
         event.kind == EventKind::kIvarSettled ||
         (event.kind == EventKind::kStepStateChanged && event.new_state == StepState::kTimedOut);
}

// One line naming the event and its meaningful fields, for logs and traces.
std::string describe_event(const Event& event);

}  // namespace ipem::blackboard

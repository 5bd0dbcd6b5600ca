#pragma once
// What strategies may read from the flaws of the built-in knowledge
// sources: whose flaw a key names, and which flaws are not ripe yet. The
// classes' names are the SDK's (knowledge_sources/flaw_classes.h).

#include <optional>

#include "blackboard/plan.h"
#include "knowledge_sources/flaw_classes.h"
#include "knowledge_sources/knowledge_source.h"
#include "knowledge_sources/strategy.h"

namespace ipem::plugins::common {

// reduce's flaw (plugins/reduce/reduce.h): key {consumer, precondition}.
inline blackboard::StepId precondition_consumer(const knowledge_sources::Flaw& flaw) {
  return flaw.key[0];
}
// linearize's flaw (plugins/linearize/linearize.h): key {clobberer, effect,
// range}.
inline blackboard::StepId conflict_clobberer(const knowledge_sources::Flaw& flaw) {
  return flaw.key[0];
}

// retract-range's flaw (plugins/retract_range/retract_range.h): key
// {consumer, evidence, range, reason}; reason 0 when the range is
// threatened, evidence the lowest step that threatens it (1: its producer
// lost its support, evidence the producer).
inline blackboard::RangeId contested_range(const knowledge_sources::Flaw& flaw) {
  return flaw.key[2];
}
inline bool contested_by_a_threat(const knowledge_sources::Flaw& flaw) { return flaw.key[3] == 0; }
// retract-range's fixes: keep the range (made again, of the new world),
// retract it (its precondition open again), both data {range}; or relink
// it to another producer, data {range, producer, effect}.
inline constexpr std::uint32_t kContestedKeep = 0;
inline constexpr std::uint32_t kContestedRetract = 1;
inline constexpr std::uint32_t kContestedRelink = 2;

// reduce's fixes (plugins/reduce/reduce.h): prior and parallel link the
// precondition to an existing step (data {producer, effect}; BEGIN's effect
// is a CWD slot), new to a step it adds (data {action, effect}).
inline constexpr std::uint32_t kReducePrior = 0;
inline constexpr std::uint32_t kReduceParallel = 1;
inline constexpr std::uint32_t kReduceNew = 2;
// The producer a reduce prior or parallel fix links to.
inline std::optional<blackboard::StepId> precondition_fix_producer(
    const knowledge_sources::Fix& fix) {
  if (fix.kind != kReducePrior && fix.kind != kReduceParallel) return std::nullopt;
  return fix.data[0];
}
// The action of the step a reduce `new` fix adds.
inline std::optional<blackboard::ActionId> precondition_fix_action(
    const knowledge_sources::Fix& fix) {
  if (fix.kind != kReduceNew) return std::nullopt;
  return fix.data[0];
}

// An unsupported precondition (reduce's flaw) that a live compound step
// possibly before its consumer may still come to produce once expanded
// (its task's decompositions contain an action with an effect of the
// literal's predicate and sign, task_effects.h): its fixes are not all known
// yet. reduce does not report it then (plugins/reduce/reduce.h); with
// `any_compound`, strategies hold the ones it does report. A compound whose
// arguments codesignate with an Ivar counts only when it may produce the
// literal, whatever `any_compound` says: it cannot be expanded before
// sensing, and the sensing action may be what needs the precondition. In an HTN plan
// expansion is the only source of new steps, so a precondition no such
// compound can produce has every fix it will ever have.
// With `any_compound`, every live compound step possibly before the
// consumer counts, whatever it may produce: holding more flaws longer
// commits to fewer early links, which measured better on IPC 2020
// transport and rover, worse on blocksworld (docs/performance.md).
bool awaits_expansion(const blackboard::Plan& plan, const knowledge_sources::Flaw& flaw,
                      bool any_compound = true);

// A task to hold until sensing answers (paper section 5): an unexpanded
// compound step with an argument that codesignates with an Ivar. Planning
// must not bind an Ivar to a constant, and every expansion would (a method
// fixes the task's arguments); once the sensing action has run and the
// range from it is extended to its answer in the CWD, the argument is a
// constant and the task returns. Unsupported preconditions need no hold:
// their fixes that would bind an Ivar are refused by the codesignation
// store, and a link to the sensing action itself is what the paper wants.
bool awaits_sensing(const blackboard::Plan& plan, const knowledge_sources::AgendaEntry& task);

// An unresolved conflict whose clobbering effect only possibly, not
// necessarily, codesignates with the protected literal: it may never
// become real, so strategies postpone it (VHPOP's delayed separation).
bool conflict_is_possible_only(const blackboard::Plan& plan, const knowledge_sources::Flaw& flaw);

}  // namespace ipem::plugins::common

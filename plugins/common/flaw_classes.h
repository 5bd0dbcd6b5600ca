#pragma once
// The flaw classes of the paper (section 3) by the names the knowledge
// sources of this project declare in KnowledgeSourceInfo::flaw_class, and
// what strategies may read from the flaws of the built-in ones. A strategy
// must still accept classes it does not know: third parties add more.

#include <array>
#include <optional>
#include <string_view>

#include "blackboard/plan.h"
#include "knowledge_sources/knowledge_source.h"
#include "knowledge_sources/strategy.h"

namespace ipem::plugins::common {

inline constexpr std::string_view kUnsupportedRange = "unsupported-range";
inline constexpr std::string_view kUnextendedRange = "unextended-range";
inline constexpr std::string_view kTimedOutAction = "timed-out-action";
inline constexpr std::string_view kUnresolvedConflict = "unresolved-conflict";
inline constexpr std::string_view kUnsupportedPrecondition = "unsupported-precondition";
inline constexpr std::string_view kUnexpandedAction = "unexpanded-action";
inline constexpr std::string_view kUnexecutedAction = "unexecuted-action";
inline constexpr std::string_view kRedundantAction = "redundant-action";
// Not the paper's: a range made before the world changed that the plan now
// disputes (plugins/retract_range), which repair may take back.
inline constexpr std::string_view kContestedRange = "contested-range";

// The order of paper section 3.4 in which the ipem strategy fixes classes.
// Redundant actions, which the paper lists apart, come just before
// execution: a step nothing needs any more should be excised, not executed.
inline constexpr std::array<std::string_view, 8> kPaperClassOrder = {
    kUnsupportedRange,        kUnextendedRange,  kTimedOutAction,  kUnresolvedConflict,
    kUnsupportedPrecondition, kUnexpandedAction, kRedundantAction, kUnexecutedAction};

// The classes that only arise while executing (paper 3.3): a world that
// changes the CWD, executions that time out, actions ready to run. `ipem
// plan`, which has no world, leaves their knowledge sources out.
bool is_execution_class(std::string_view flaw_class);

// The position of `flaw_class` in kPaperClassOrder; nullopt for a class the
// paper does not have.
std::optional<std::size_t> paper_class_rank(std::string_view flaw_class);

// reduce's flaw (plugins/reduce/reduce.h): key {consumer, precondition}.
inline blackboard::StepId precondition_consumer(const knowledge_sources::Flaw& flaw) {
  return flaw.key[0];
}
// linearize's flaw (plugins/linearize/linearize.h): key {clobberer, effect,
// range}.
inline blackboard::StepId conflict_clobberer(const knowledge_sources::Flaw& flaw) {
  return flaw.key[0];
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

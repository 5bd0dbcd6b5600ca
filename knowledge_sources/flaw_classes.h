#pragma once
// The flaw classes of the paper (section 3), by the names the built-in
// knowledge sources declare in KnowledgeSourceInfo::flaw_class. Strategies
// rank by them and hosts choose sources by them (`ipem plan`, which has no
// world, leaves the execution classes out). A strategy must still accept
// classes it does not know: third parties add more.

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace ipem::knowledge_sources {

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

}  // namespace ipem::knowledge_sources

#pragma once
// `twin-steps`, a template knowledge source: its own flaw class,
// `unordered-twin-steps`, for two live unexecuted primitive steps of the
// same action whose arguments necessarily codesignate (the same action
// twice) and which the plan leaves unordered. Such twins would run in
// parallel; the fixes order them, one way or the other. Both orders are
// offered, so every linearization of the plan survives in one branch: the
// knowledge source never loses a plan, and plans without twins (the usual
// case) have no flaw of this class at all.
//
//   Flaw::key = {first, second, 0, 0}, first < second, anchored at first.
//   Fixes (Fix::kind indexes {"first-before-second", "second-before-first"}):
//     data {before, after}: add_order(before, after), backtrackable, cost
//     option `cost`; only while the two are still unordered twins.
//   Options: `match` (identical, or same-action: same action, any
//   arguments) and `cost`.

#include "knowledge_sources/plugin_api.h"

namespace twin_steps {

inline constexpr std::uint32_t kFirstBeforeSecond = 0;  // Fix::kind, as in the info
inline constexpr std::uint32_t kSecondBeforeFirst = 1;

ipem::knowledge_sources::KnowledgeSourceInfo twin_steps_info();
ipem::knowledge_sources::KnowledgeSourceFactory twin_steps_factory();

}  // namespace twin_steps

#pragma once
// `excise-range` (paper 3.3.1): the unsupported-range flaw, a range from
// BEGIN whose support the world took away, fixed by excising the range.
//
// Flaw: a live range R produced by BEGIN that Plan::range_unsupported()
// reports: its CWD fact was removed, or it is a closed-world range (a
// negative precondition supported because its atom was absent) whose atom a
// live CWD fact now necessarily codesignates with.
//   Flaw::key = {consumer, precondition index, range id, 0}, anchored at the
//   consumer (each range has one consumer, so each flaw is reported once).
//
// Fix (Fix::kind indexes {"excise"}, cost 0):
//   excise  data {range id}: remove_range(R), which also withdraws the
//           bindings R made, so new bindings may become possible; R's
//           consumer gets an unsupported precondition back, for reduce.
//           Fix::backtrackable = false: the flaw is caused by the world, and
//           going back over the excision would bring back a range on a fact
//           that is no longer there (paper 3.4.1).
// apply returns false when R is dead or supported again.
//
// Detection is anchored at the consumers of ranges added or removed, of
// ranges from CWD facts removed, of closed-world ranges when a fact comes,
// and at the steps whose arguments were regrouped (a closed-world literal
// grounded). Its triggers include StepAdded: a step bound as it comes may
// ground a literal.

#include "knowledge_sources/plugin_api.h"

namespace ipem::plugins::excise_range {

inline constexpr std::uint32_t kExcise = 0;  // Fix::kind, as in the info

knowledge_sources::KnowledgeSourceInfo excise_range_info();
knowledge_sources::KnowledgeSourceFactory excise_range_factory();

}  // namespace ipem::plugins::excise_range

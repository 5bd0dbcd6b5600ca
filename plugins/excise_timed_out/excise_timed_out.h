#pragma once
// `excise-timed-out` (paper 3.3.3): the timed-out-action flaw, an executed
// step from which no further effect is expected, fixed by excising it.
//
// Flaw: a live step in state StepState::kTimedOut. Every executed action
// times out, whether it achieved its effects or not; until then it stays in
// the plan and keeps predicting them.
//   Flaw::key = {step, 0, 0, 0}, anchored at the step.
//
// Fix (Fix::kind indexes {"excise"}, cost 0):
//   excise  data {step}: remove_step, which removes every range the step
//           produces or consumes and the bindings it owns. What it achieved
//           is in the CWD by now; ranges it supported become unsupported
//           preconditions unless extend-range moved them to BEGIN first.
//           Fix::backtrackable = false: the time-out happened in the world.
// apply returns false when the step is dead or not timed out.
// Detection is anchored at the steps changed themselves.

#include "knowledge_sources/plugin_api.h"

namespace ipem::plugins::excise_timed_out {

inline constexpr std::uint32_t kExcise = 0;  // Fix::kind, as in the info

knowledge_sources::KnowledgeSourceInfo excise_timed_out_info();
knowledge_sources::KnowledgeSourceFactory excise_timed_out_factory();

}  // namespace ipem::plugins::excise_timed_out

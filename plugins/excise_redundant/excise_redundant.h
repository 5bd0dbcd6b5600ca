#pragma once
// `excise-redundant` (paper 3.3.5): the redundant-action flaw, a step that
// produces for no range, fixed by excising it.
//
// Flaw: a live primitive step (so not BEGIN/END) in state
// StepState::kUnexecuted that produces no live range and that is
//   - not part of a task network: Plan::parent(step) == kNoStep and it is
//     not one of Plan::network_steps(). An HTN step is mandatory: the
//     decomposition put it there whether or not a range uses it;
//   - not synthetic: its schema name does not start with `__` (the
//     method-precondition steps of blackboard/method_preconditions.h, which
//     have no effects and exist to consume, never to produce).
// Executing steps are left alone on purpose: they have started in the world,
// excising one cannot take that back, and until they time out they still
// predict effects that other parts of the plan must reckon with (paper
// 3.3.3); excise-timed-out removes them once they time out. Timed-out steps
// are that knowledge source's flaw, not this one's.
//   Flaw::key = {step, 0, 0, 0}, anchored at the step.
//
// Fix (Fix::kind indexes {"excise"}, cost 0):
//   excise  data {step}: remove_step, with every range the step consumes
//           and the bindings it owns; its producers may become redundant in
//           turn. Fix::backtrackable = true: a planning decision.
// apply returns false when the step is no longer redundant.
// Detection is anchored at the steps changed themselves (an expansion's
// children among them) and the producers of ranges added or removed.

#include "knowledge_sources/plugin_api.h"

namespace ipem::plugins::excise_redundant {

inline constexpr std::uint32_t kExcise = 0;  // Fix::kind, as in the info

knowledge_sources::KnowledgeSourceInfo excise_redundant_info();
knowledge_sources::KnowledgeSourceFactory excise_redundant_factory();

}  // namespace ipem::plugins::excise_redundant

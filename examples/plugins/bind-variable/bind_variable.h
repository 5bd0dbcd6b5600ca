#pragma once
// `bind-variable`, the worked example of docs/writing-a-plugin.md: a
// flaw/fix pair the paper does not have. Its flaw class, `unbound-variable`,
// is a variable of a step that nothing in the plan will ever bind:
//
//   a live unexecuted primitive step S has an argument V (not an Ivar) whose
//   codesignation class holds no constant, and no precondition of any live
//   step that mentions V's class is still unsupported, and no unexpanded
//   compound step mentions it: every range that could bind V exists
//   already, so V stays open for ever.
//
// Such a variable is harmless to `ipem plan` (extracting the plan picks an
// object) but fatal to `ipem run`: `execute` starts only ground actions, so
// S is never ready and the run ends with "the plan has no flaw left, but its
// actions can never be executed". A parameter that appears only in effects
// is the usual cause (examples/plugins/bind-variable/paint.pddl: paint ?o
// with some colour ?c that the goal does not care about).
//
//   Flaw::key = {S, argument index, 0, 0}, anchored at S, and reported once
//   per class: at the first live unexecuted primitive step (lowest id,
//   then lowest argument index) whose argument is in the class.
//   Fixes (Fix::kind indexes {"bind"}): one per object V may denote
//   (Codesignation::domain, ascending), data {object}; backtrackable: a
//   choice the search may take back; cost 0. With option `values=first`
//   only the first object is offered (no branching). apply codesignates V
//   with the object, owned by step_owner(S) (withdrawn if S is ever
//   removed), only while the flaw still holds.
//   Options: `values` (enum all, first; default all).
//
// Every fix removes its flaw, and a flaw always has a fix unless V's
// domain is empty, which the codesignation never allows: so the
// knowledge source declares neither may_report_dead_ends nor
// fixes_may_keep_flaw, and `ipem conformance` checks exactly that.

#include "knowledge_sources/plugin_api.h"

namespace bind_variable {

inline constexpr std::uint32_t kBind = 0;  // Fix::kind, as in the info

ipem::knowledge_sources::KnowledgeSourceInfo bind_variable_info();
ipem::knowledge_sources::KnowledgeSourceFactory bind_variable_factory();

}  // namespace bind_variable

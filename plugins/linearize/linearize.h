#pragma once
// `linearize` (paper 3.2.2): the unresolved-conflict flaw, a step that may
// clobber a protection range, fixed by promotion or demotion.
//
// Flaw: a live range R protecting literal L (producer P, consumer C) and a
// live primitive step A, not P and not C, with an effect of L's predicate
// and the opposite sign whose atom NECESSARILY codesignates with L's (the
// paper's narrow definition; option `codesignation=possible` takes TWEAK's
// wider one, possible codesignation), A possibly after P and possibly
// before C. For a closed-world range (L = not p(...), supported by BEGIN
// because p(...) is absent from the CWD) the clobber is A's positive effect
// p(...). A step never threatens a range it produces or consumes (its own
// precondition/effect pairs are not threats). An executing step still
// threatens: it predicts effects (paper 3.3); a timed-out one does not, it
// expects nothing more and waits to be excised.
//   Flaw::key = {A, effect index, range id, 0}, anchored at A.
//
// Fixes (Fix::kind indexes {"promote", "demote", "separate"}, cost 1 each,
// every one adding one constraint):
//   promote   data {C, A}: add_order(C, A), A after the consumer; not when C
//             is END, and only if possibly_before(C, A), so that the order
//             stays acyclic.
//   demote    data {A, P}: add_order(A, P), A before the producer; not when
//             P is BEGIN, and only if possibly_before(A, P).
//   separate  only with codesignation=possible: data {position, A's
//             argument node, L's argument node}, one fix per argument
//             position where the two atoms possibly but not necessarily
//             codesignate: separate() those nodes, owned by range_owner(R),
//             so the separation goes when the range does (TWEAK's
//             separation).
// A threat with no fix (a range from BEGIN to END, say, under the narrow
// reading) is a dead end on purpose (may_report_dead_ends).
// apply returns false when the threat is gone or the constraint cannot be
// posted.
//
// Detection is anchored (DetectionScope::kAnchors): after a change it runs
// again at the steps that changed themselves, lost an order or had an
// argument rebound, at the clobberers of kept threats that gained an order,
// were rebound or lost their range or literal, and at the steps that
// threaten a range added or one whose literal was rebound
// (common::ClobberIndex). Read possibly, a rebound argument brings a new
// threat only if it is open now (two constants answer as they did; an Ivar
// settled is the exception, and then every rebound argument counts), which
// spares the steps and ranges a withdrawal reaches only through constants.
// Triggers: steps, orders, bindings, ranges, states, expansions and settled
// Ivars.

#include "knowledge_sources/plugin_api.h"

namespace ipem::plugins::linearize {

inline constexpr std::uint32_t kPromote = 0;  // Fix::kind values, as in the info
inline constexpr std::uint32_t kDemote = 1;
inline constexpr std::uint32_t kSeparate = 2;

knowledge_sources::KnowledgeSourceInfo linearize_info();
knowledge_sources::KnowledgeSourceFactory linearize_factory();

}  // namespace ipem::plugins::linearize

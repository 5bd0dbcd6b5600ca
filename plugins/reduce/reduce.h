#pragma once
// `reduce` (paper 3.2.1): the unsupported-precondition flaw and its three
// fixes, reduction prior, parallel and new.
//
// Flaw: a live step that is END, or primitive and not yet executing, with
// a precondition no live range consumes. An executing or timed-out step's
// preconditions mattered when it started, so they are not flaws any more.
// Without `new` fixes (an HTN problem) a precondition is not a flaw yet
// while an unexpanded compound step whose decompositions may produce it may
// come before its consumer (common::awaits_expansion with any_compound
// off): only expansions add producers there, so its fixes would not be all
// it will ever have, and a strategy committing to one, or taking none for
// a dead end, would lose plans.
//   Flaw::key = {consumer step, precondition index, 0, 0}, anchored at the
//   consumer.
//
// Fixes (Fix::kind indexes {"prior", "parallel", "new"}; costs 0, 1, 2, the
// paper's preference, which strategies may re-rank):
//   prior     a producer necessarily before the consumer whose effect has
//             the precondition's predicate and sign and arguments that
//             possibly codesignate pairwise: a primitive step (not timed
//             out: it is about to be excised) with data {producer, effect},
//             or BEGIN with data {0, CWD fact} for a positive precondition.
//             A negative precondition is supported by BEGIN under the closed
//             world: data {0, kClosedWorldEffect, fact, position}, see
//             closed_world.h. apply = add_range (add_closed_world_range).
//   parallel  a producer possibly but not necessarily before the consumer
//             (never END, never the consumer itself), data {producer,
//             effect}: apply = add_order(producer, consumer), then add_range.
//   new       for every action schema and each of its effects with the
//             predicate and sign, whose terms could match the precondition's
//             arguments, data {action, effect}: apply = add_primitive_step,
//             then add_range from the new step's effect. Not offered for
//             problems with an initial task network unless option
//             `new-in-htn` is on: an HTN solution holds only the actions its
//             decomposition yields. Synthetic `__` actions have no effects,
//             so they are never candidates.
//
// A precondition no producer and no action can establish has no fix: a
// dead end on purpose (KnowledgeSourceInfo::may_report_dead_ends).
//
// Detection is anchored: at the steps changed themselves and the consumers of
// ranges added or removed; without `new` fixes also at the consumers whose
// order to some step changed while a compound is live, at the kept flaws a
// compound added may come to hold, and at the open preconditions a
// compound expanded or removed held. Triggers: steps, ranges, states,
// orders and expansions; no bindings (the hold asks only about predicates).
//
// Options: `prune-unreachable` (bool, true) leaves out `new` fixes of
// actions no instance of which is reachable from the initial state when
// deletes are ignored (reachability.h: computed by grounding, once per
// PlanningTask, lazily and thread-safely); `new-in-htn` (bool, false).

#include "knowledge_sources/plugin_api.h"
#include "plugins/common/builtin_flaws.h"

namespace ipem::plugins::reduce {

// Fix::kind values, as in the info; strategies read them from
// plugins/common/builtin_flaws.h.
inline constexpr std::uint32_t kPrior = common::kReducePrior;
inline constexpr std::uint32_t kParallel = common::kReduceParallel;
inline constexpr std::uint32_t kNew = common::kReduceNew;

knowledge_sources::KnowledgeSourceInfo reduce_info();
knowledge_sources::KnowledgeSourceFactory reduce_factory();

}  // namespace ipem::plugins::reduce

#pragma once
// `retract-range`: the contested-range flaw, a protection range the
// planner made before the world's latest change that the plan now disputes,
// fixed by taking the range back (refinement retraction, after Hanks &
// Weld's SPA) or by keeping it as it is.
//
// Why: plan-space repair keeps every range it can, but a range that was the
// right choice for the old world may be the wrong one for the new. In the
// one-arm blocks world a block dropped on the first block to pick up needs
// a bridge (unstack it, put it down) before the first step; the bridge takes
// `arm-empty` from BEGIN, and the first step's range `arm-empty` from BEGIN
// must now come from the bridge's put-down instead. No promotion or
// demotion can make room for the bridge (it must come after BEGIN and before
// the step it serves), so without retraction the repair is a dead end. A
// range made after the change was made in the light of the new world and is
// left alone; so is every range of a plan the world never touched, so
// planning from scratch never sees this flaw.
//
// Flaw: a live range R (producer P, consumer C, C's precondition L) that is
// supported (not excise-range's unsupported range), whose consumer has not
// started (END counts), that was made before the world's latest change
// (Plan::made_before_world_change), and that is disputed:
//   - threatened: some step can clobber L between P and C (the threat test
//     of plugins/common/threats.h, read as option `codesignation` says,
//     which should match linearize's); or
//   - its producer lost its support: P is an unexecuted step with a
//     precondition no live range supports (a range the world broke was
//     excised), so P may itself have to go.
//   Flaw::key = {C, E, R, reason}, anchored at the consumer: reason 0,
//   threatened, E the lowest-numbered step that threatens R (the witness,
//   common::first_threat); reason 1, the producer lost its support, E = P.
//   L is R's precondition.
//
// Fixes (Fix::kind indexes {"keep", "retract", "relink"}; all backtrackable,
// so the search may take any and come back):
//   keep     cost 0, data {R}: the range is made again, identical (same
//            producer, effect or CWD fact, consumer and precondition, so the
//            same bindings), as a range of the new world: it is no longer
//            contested, and a conflict on it is linearize's to resolve.
//            apply = remove_range(R), then add_range (add_closed_world_range
//            for a closed-world range); false when that is refused.
//   retract  cost 1, data {R}: remove_range(R); C's precondition is open
//            again, for reduce to support anew (from another producer, or
//            the same one if that still serves).
//   relink   cost 1, data {R, Q, e}: retract, and in the same decision
//            support L from effect e of Q, a live primitive step other than
//            P that may come before C (ordered before it if it is not yet)
//            and whose effect may codesignate with L: what reduce's prior
//            or parallel would then do, one cycle sooner. Repair moves a
//            producer's ranges to a step a bridge added (a plane's landing
//            that the world's change put a detour before serves the loads
//            after the detour); each range otherwise takes a retraction and
//            a reduction of its own. BEGIN is not a Q: a range from BEGIN
//            is one the keep fix makes again.
// apply returns false when R is no longer contested.
//
// Detection is anchored at the consumer (DetectionScope::kAnchors): after
// the world's own change the whole plan is looked at, once per observation.
// Otherwise a range becomes contested only by a new threat (a step added,
// expanded, unordered or rebound that may now clobber it) or by its
// producer losing support (a range removed: what its consumer produces);
// each such range is tested alone, and its consumer is looked at whole only
// when the answer is not the flaw kept for it. A kept flaw's consumer is
// looked at again when its evidence no longer holds (the witness no longer
// threatens, the producer got its support back, the range or its consumer
// changed): without a new threat, threats only go.
//
// Option `codesignation` (`necessary` | `possible`, default `necessary`):
// which clobbers count as threats, as linearize's option of the same name.

#include "knowledge_sources/plugin_api.h"
#include "plugins/common/builtin_flaws.h"

namespace ipem::plugins::retract_range {

inline constexpr std::uint32_t kKeep = common::kContestedKeep;  // Fix::kind values, as in the info
inline constexpr std::uint32_t kRetract = common::kContestedRetract;
inline constexpr std::uint32_t kRelink = common::kContestedRelink;
inline constexpr std::uint32_t kThreatened = 0;  // Flaw::key[3]
inline constexpr std::uint32_t kProducerUnsupported = 1;

knowledge_sources::KnowledgeSourceInfo retract_range_info();
knowledge_sources::KnowledgeSourceFactory retract_range_factory();

}  // namespace ipem::plugins::retract_range

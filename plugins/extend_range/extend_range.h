#pragma once
// `extend-range` (paper 3.3.4): the unextended-range flaw, a range whose
// consumer the current world description can support directly, fixed by
// moving the range's producer end back to BEGIN.
//
// Flaw: a live range R from producer P (primitive, so not BEGIN) to consumer
// C for C's precondition L, such that a replacement R' from BEGIN exists:
//   - L positive: a live CWD fact f whose atom possibly codesignates with L
//     once R's own bindings are withdrawn (R' replaces R, so R's
//     codesignations do not count). This is the paper's Figure 2: the range
//     from `ask`, whose ?thing is an Ivar, to `dine`'s (likes ?p ?meal) is
//     extended to the CWD fact (likes sandy fondue), which then binds ?meal
//     to fondue; while R stands, ?meal is in the Ivar's class and can never
//     be bound to a constant.
//   - L negative: no live CWD fact possibly codesignates with L once R's
//     bindings are withdrawn, so the closed world supports it with no
//     separation to choose.
// and R' creates no unresolved conflict: no live step S other than C, not
// necessarily after C, that can clobber (common/threats.h) has an effect
// that possibly clobbers L as R' would bind it.
// Which producers count:
//   - P executing or timed out: the paper's special case, always on. The
//     fact's appearance is (at least partial) success of P's execution; a
//     timed-out P is about to be excised, and extending first keeps what it
//     achieved;
//   - P unexecuted: the serendipitous case, only with option `serendipitous`
//     (bool, default false), for a positive L, and only to facts the world
//     added after R was made (slots at or above Plan::cwd_horizon(R)). A
//     range made while its fact already stood in the CWD was the planner's
//     choice (BEGIN's fact may be clobbered before C); offering to extend
//     it would let the search undo and redo that choice without end. The
//     paper (3.3.4) warns that long ranges are more likely to interact;
//     extending also leaves P producing nothing, for excise-redundant.
//   Flaw::key = {C, precondition index, R, 0}, anchored at the consumer.
//
// The test is exact, not a heuristic: detect copies the plan's bindings
// once per call (only when some range is a candidate), and per candidate
// range withdraws R's constraints on the copy, tries each fact's bindings and
// runs the conflict test on the result, undoing the copy afterwards. So a
// reported flaw has at least one fix that applies.
//
// Fixes (Fix::kind indexes {"extend"}, cost 0, one per replacement):
//   extend  data {0 (BEGIN), CWD fact id} for a positive L, {0,
//           kClosedWorldEffect} for a negative one. apply = remove_range(R),
//           then add_range(BEGIN, fact, C, precondition) (positive) or
//           add_closed_world_range(C, precondition) (negative). Returns false
//           when R no longer qualifies, the fact is gone, a CWD fact
//           possibly codesignates with a negative L, the new range is
//           refused, or it is threatened. Fix::backtrackable = true: a
//           planning choice.
//
// Detection is anchored at the consumers of candidate ranges (producer
// executed; or, serendipity, a live fact of the predicate at or above the
// range's horizon) and of the kept flaws, after any trigger: candidates
// are few. Triggers: every kind but VariableAdded.

#include "knowledge_sources/plugin_api.h"

namespace ipem::plugins::extend_range {

inline constexpr std::uint32_t kExtend = 0;  // Fix::kind, as in the info

knowledge_sources::KnowledgeSourceInfo extend_range_info();
knowledge_sources::KnowledgeSourceFactory extend_range_factory();

}  // namespace ipem::plugins::extend_range

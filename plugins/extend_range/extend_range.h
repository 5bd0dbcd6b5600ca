#pragma once
// `extend-range` (paper 3.3.4): the unextended-range flaw, a range that
// could start at an earlier producer, fixed by moving the range's producer
// end back there: to BEGIN (the world now holds what the range protects) or
// to an executing step (it is about to produce it).
//
// Flaw: a live range R from producer P (primitive, so not BEGIN) to consumer
// C for C's precondition L, such that a replacement R' with the same
// consumer exists:
//   - from BEGIN, L positive: a live CWD fact f whose atom possibly
//     codesignates with L once R's own bindings are withdrawn (R' replaces
//     R, so R's codesignations do not count). This is the paper's Figure 2:
//     the range from `ask`, whose ?thing is an Ivar, to `dine`'s (likes ?p
//     ?meal) is extended to the CWD fact (likes sandy fondue), which then
//     binds ?meal to fondue; while R stands, ?meal is in the Ivar's class
//     and can never be bound to a constant;
//   - from BEGIN, L negative: no live CWD fact possibly codesignates with L
//     once R's bindings are withdrawn, so the closed world supports it with
//     no separation to choose;
//   - from an executing step E (not C, necessarily before C, so before P's
//     place too): an effect of E of L's predicate and sign that possibly
//     codesignates with L as the plan binds it now (so with R's bindings:
//     E must produce what R protects, not something C could be re-bound
//     to). E's execution
//     predicts it, and P then produces for nothing (excise-redundant takes
//     it out). A timed-out step is no replacement: it expects nothing more,
//     and what it achieved is in the CWD, where BEGIN's case finds it;
// and R' creates no unresolved conflict: no live step S other than C and
// R''s producer, possibly after that producer and possibly before C, that
// can clobber (common/threats.h), has an effect that possibly clobbers L as
// R' would bind it.
// Which ranges and replacements count:
//   - P executing or timed out: the paper's special case, always on, to
//     BEGIN only. The fact's appearance is (at least partial) success of P's
//     execution; a timed-out P is about to be excised, and extending first
//     keeps what it achieved. So the fact must be the effect P predicted
//     (each argument P has bound equal to f's; one it left open, such as an
//     Ivar it answers, matches anything): any other fact that fits C says
//     nothing of P, and taking it would re-bind C behind the planner's back;
//   - P unexecuted, to an executing step: option `executing-producers`
//     (bool, default true); to BEGIN, the serendipitous case: option
//     `serendipitous` (bool, default false), for a positive L only. Either
//     way only news counts: facts and executions that reached the plan
//     after Plan::range_news_after(R), i.e. after R was made or last kept.
//     A range made while its alternative was already there was the
//     planner's choice (BEGIN's fact may be clobbered before C, the
//     executing step may fail); offering to extend it would let the search
//     undo and redo that choice without end. The paper (3.3.4) warns that
//     long ranges are more likely to interact, so these extensions can be
//     declined (keep, below).
//   Flaw::key = {C, precondition index, R, 0}, anchored at the consumer.
//
// The test is exact, not a heuristic: detect copies the plan's bindings
// once per call (only when some range is a candidate), and per candidate
// range withdraws R's constraints on the copy, tries each replacement's
// bindings and runs the conflict test on the result, undoing the copy
// afterwards. So a reported flaw has at least one fix that applies.
//
// Fixes (Fix::kind indexes {"extend", "keep"}, cost 0, all backtrackable:
// planning choices), the extensions in ascending (producer, effect) order,
// then keep:
//   extend  data {producer, effect}: {0 (BEGIN), CWD fact id} for a
//           positive L, {0, kClosedWorldEffect} for a negative one, {E,
//           effect index} for an executing step. apply = remove_range(R),
//           then add_range(producer, effect, C, precondition), or
//           add_closed_world_range(C, precondition). Returns false when the
//           replacement is no longer one (R no longer qualifies, the fact is
//           gone, E stopped executing), the new range is refused, or it is
//           threatened.
//   keep    data {R}, only when P is unexecuted: the search declines every
//           extension offered now and R stays as it is. apply =
//           Plan::keep_range(R) (a RangeKept event): the alternatives that
//           reached the plan so far are no longer news to R, so the flaw is
//           not reported again until the world adds a fact (or a step starts
//           executing) that would extend R. Returns false when no
//           extension is offered any more.
//
// Detection is anchored at the consumers of candidate ranges (producer
// executed; or a live fact of the predicate at or above the range's
// horizon, for serendipity; or an executing step that started after
// range_news_after) and of the kept flaws, after any trigger: candidates
// are few. Triggers: every kind but VariableAdded.

#include "knowledge_sources/plugin_api.h"

namespace ipem::plugins::extend_range {

inline constexpr std::uint32_t kExtend = 0;  // Fix::kind values, as in the info
inline constexpr std::uint32_t kKeep = 1;

knowledge_sources::KnowledgeSourceInfo extend_range_info();
knowledge_sources::KnowledgeSourceFactory extend_range_factory();

}  // namespace ipem::plugins::extend_range

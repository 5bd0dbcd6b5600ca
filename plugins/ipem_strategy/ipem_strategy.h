#pragma once
// `ipem`: the strategy of the paper (section 3.4) as a search regime.
//
// Flaw selection: classes in the paper's order (unsupported range,
// unextended range, timed-out action, unresolved conflict, unsupported
// precondition, unexpanded action, unexecuted action; then redundant
// action, then classes the paper does not have, by name); within a class
// the flaw with the fewest fixes first; ties by flaw. An unsupported
// precondition that an unexpanded compound step may still come to produce
// is held until the expansions are done (common::awaits_expansion).
//
// Fix order: by cost, which for reduce is the paper's prior, parallel, new.
//
// Search: depth-first with chronological backtracking, as the paper's
// decision list. Depth-first search is incomplete on an infinite plan space
// (reduce new can always add one more step), so it is bounded: iterative
// deepening on the plan's size, starting at `initial-step-bound` steps and
// growing by `step-bound-increment` whenever the bound cut the search short;
// `step-bound-increment=0` makes one bounded pass, and `initial-step-bound=0`
// an unbounded (incomplete) search. Every deepening iteration repeats the
// ones before it, so the cost is that of the last iteration times a small
// factor, and the first plan found has at most the current bound of steps.
//
// Conflicts are the paper's: necessary codesignation, linearize's default
// and execute's, so the two read them alike (common::kConflictReadingAgreement)
// and the strategy needs to set neither. The option `serendipity` turns on
// extend-range's serendipitous case; each such extension can be declined.

#include "knowledge_sources/plugin_api.h"

namespace ipem::plugins::ipem_strategy {

knowledge_sources::StrategyInfo ipem_strategy_info();
knowledge_sources::StrategyFactory ipem_strategy_factory();

}  // namespace ipem::plugins::ipem_strategy

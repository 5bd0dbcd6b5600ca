#pragma once
// `best-first`: the default strategy, a heuristic partial-order planner
// after VHPOP (Younes & Simmons 2003) and RePOP (Nguyen & Kambhampati 2001),
// extended to HTN plan-space search.
//
// Search: best-first over partial plans on f = g + weight * h (`weight`,
// default 1; `htn-weight`, default 5, for problems with an initial task
// network, whose estimate is far below the work left), ties to the newest
// plan. g counts the plan's real primitive steps plus its expansions, so it
// grows with every step added and every method applied and the search is
// complete: for any bound on f only finitely many plans lie below it.
//
// Guide (`guide=state-space`, the default): before the first plan is
// rated, a search in the state space from the CWD looks for one plan: for
// PDDL greedy best-first search on h_FF with helpful actions
// (guides::forward_search), for HDDL progression search over states and
// task networks (guides::htn_search), both within `guide-expansions`
// states. Partial plans that follow it (plan_guide.h: the guide's causal
// links, and for HDDL its methods) are rated by the work they still lack
// and come first; all others keep the rating below plus a constant above
// any guided value, so they are searched, in their own order, only once
// the guided ones are used up. The plan-space search thus rebuilds the
// guide as a partial-order plan (a deordering: only the orderings its links
// and threats need) nearly without backtracking, and stays complete when
// the guide leads nowhere. With no guide found, or with `guide=none`, the
// search is the plain partial-order planner below. The guide is searched
// again when the CWD changes.
//
// h, estimated for every new plan from its flaws:
//   unsupported precondition  with `heuristic=relaxed-plan` (default) the
//                             open conditions together are priced as the
//                             number of distinct ground actions of one
//                             relaxed plan for them (RePOP, FF: a shared
//                             subgoal counts once; heuristics/relaxed_plan.h);
//                             with `heuristic=add` each costs its h_add
//                             under the plan's bindings (VHPOP's ADD). An
//                             open condition some live step possibly before
//                             its consumer could still supply costs 0
//                             (`reuse`, VHPOP's ADDR); an unreachable one is
//                             a dead end: the plan is dropped. In an HTN
//                             problem new steps come only from expansions,
//                             so each counts 1.
//   unexpanded action         the least number of primitive steps any
//                             decomposition of its task needs (the task
//                             decomposition graph; infinite: dead end).
//   unresolved conflict       0; any other class 1.
//
// Order of work, before flaw selection: what the world did (unsupported
// and unextended ranges, timed-out actions); planning; contested ranges
// whose producer lost its support, then threatened ones; redundant steps;
// planning work the adapted guide puts behind an excision (a step it drops
// and what only that step threatens); execution last.
//
// Flaw selection (`flaw-selection`):
//   lcfr   least-cost flaw repair: the task with the fewest fixes first
//          (a flaw with none is a dead end found at once, one with one fix
//          is forced); ties: conflicts, then open conditions, then
//          expansions, then the newest step's flaw.
//   zlifo  VHPOP's ZLIFO: dead ends and forced flaws first, then conflicts,
//          then the most recent open condition.
// Among expansions that are not forced, the compound step with the fewest
// compound steps necessarily before it goes first (`expansion-order`): the
// methods' preconditions then become checkable in network order, which on
// totally ordered HTN problems is what progression search gains.
// Held (Strategy::ready), while other work remains: conflicts whose
// clobbering effect only possibly codesignates with the protected literal
// (they may never become real: VHPOP's delayed separation); open
// conditions that an unexpanded compound step may still come to supply
// (`hold-open-conditions`).
//
// Knowledge sources: linearize with codesignation=possible (TWEAK's
// conflicts, so a finished plan is sound for every grounding), and execute
// with the same reading, so that no step starts inside a conflict that
// linearize still reports (a postponed possible-only one included); reduce
// keeps its reachability pruning of new steps.
//
// Limits: the plan space of a PDDL problem is infinite (reduce new can
// always add a step), so on a problem that is solvable under the delete
// relaxation but not really, the search ends only with a budget. The
// guide's search runs inside one call of the strategy, bounded by
// `guide-expansions` and by the run's deadline (Strategy::begin_run), so a
// time limit holds; a guide search cut short by it is not tried again in a
// later run on the same CWD.

#include "knowledge_sources/plugin_api.h"

namespace ipem::plugins::best_first {

knowledge_sources::StrategyInfo best_first_info();
knowledge_sources::StrategyFactory best_first_factory();

}  // namespace ipem::plugins::best_first

#pragma once
// `best-first`: the default strategy, a heuristic partial-order planner
// after VHPOP (Younes & Simmons 2003) and RePOP (Nguyen & Kambhampati 2001),
// extended to HTN plan-space search.
//
// Search: best-first over partial plans on f = g + weight * h, ties to the
// newest plan. g counts the plan's real primitive steps plus its
// expansions, so it grows with every step added and every method applied
// and the search is complete: for any bound on f only finitely many plans
// lie below it.
//
// h, estimated for every new plan from its flaws:
//   unsupported precondition  the additive relaxed cost h_add of the
//                             literal under the plan's bindings (VHPOP's
//                             ADD; common::RelaxedCosts), 0 if some live
//                             step possibly before the consumer could
//                             still supply it (reuse, VHPOP's ADDR); an
//                             infinite cost is a dead end: the plan is
//                             dropped. In an HTN problem new steps come
//                             only from expansions, so each counts 1.
//   unexpanded action         the least number of primitive steps any
//                             decomposition of its task needs (the task
//                             decomposition graph; infinite: dead end).
//   unresolved conflict       0; any other class 1.
//
// Flaw selection (`flaw-selection`):
//   lcfr   least-cost flaw repair: the task with the fewest fixes first
//          (a flaw with none is a dead end found at once, one with one fix
//          is forced); ties: conflicts, then open conditions, then
//          expansions, then the newest step's flaw.
//   zlifo  VHPOP's ZLIFO: dead ends and forced flaws first, then conflicts,
//          then the most recent open condition.
// Held (Strategy::ready), while other work remains: conflicts whose
// clobbering effect only possibly codesignates with the protected literal
// (they may never become real: VHPOP's delayed separation); open
// conditions that an unexpanded compound step may still come to supply.
//
// Knowledge sources: linearize with codesignation=possible (TWEAK's
// conflicts, so a finished plan is sound for every grounding); reduce
// keeps its reachability pruning of new steps.

#include "knowledge_sources/plugin_api.h"

namespace ipem::plugins::best_first {

knowledge_sources::StrategyInfo best_first_info();
knowledge_sources::StrategyFactory best_first_factory();

}  // namespace ipem::plugins::best_first

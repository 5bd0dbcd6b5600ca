#pragma once
// `fewest-fixes-first`, a template strategy: the task with the fewest fixes
// first (a flaw with none is a dead end, found at once; one with a single fix
// is a forced move), then by flaw class name, then by the flaw itself, so
// that the order is total and accepts flaw classes nobody told it about.
// Depth-first search with chronological backtracking, made complete by
// iterative deepening on the plan's size (options `initial-step-bound`,
// `step-bound-increment`); fixes cheapest first (the default order_fixes).

#include "knowledge_sources/plugin_api.h"

namespace fewest_fixes_first {

ipem::knowledge_sources::StrategyInfo fewest_fixes_first_info();
ipem::knowledge_sources::StrategyFactory fewest_fixes_first_factory();

}  // namespace fewest_fixes_first

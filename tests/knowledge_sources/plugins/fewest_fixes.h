#pragma once
// A well-behaved test strategy, `fewest-fixes`: the flaw with the fewest
// fixes first (the paper's "harder to fix" rule of 3.4), or the most with
// order=most; ties broken by flaw class, then by the flaw itself.

#include "knowledge_sources/plugin_api.h"

namespace ipem::knowledge_sources::test_plugins {

StrategyInfo fewest_fixes_info();
StrategyFactory fewest_fixes_factory();

}  // namespace ipem::knowledge_sources::test_plugins

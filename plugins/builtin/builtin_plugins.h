#pragma once
// The built-in plugins linked statically, for programs that run ipem
// without loading modules: benchmarks, examples, the conformance kit, tests.
// `ipem` itself loads the same plugins as modules (lib/ipem/plugins).

#include "knowledge_sources/registry.h"

namespace ipem::plugins {

// Registers the eight built-in knowledge sources (paper 3.2, then 3.3) and
// the two strategies, `best-first` then `ipem`, as the loader would from
// their modules. Library ipem_builtin_plugins.
void register_builtin_plugins(knowledge_sources::Registry& registry);

}  // namespace ipem::plugins

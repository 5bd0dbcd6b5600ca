// `ipem-test-good`: the well-behaved test plugin, one knowledge source and
// one strategy, built by ipem_add_plugin as a module and a static library.

#include "count_unexecuted.h"
#include "fewest_fixes.h"
#include "knowledge_sources/plugin_api.h"

namespace {

void register_good(ipem::knowledge_sources::Registrar& registrar) {
  using namespace ipem::knowledge_sources::test_plugins;
  registrar.add_knowledge_source(count_unexecuted_info(), count_unexecuted_factory());
  registrar.add_strategy(fewest_fixes_info(), fewest_fixes_factory());
}

}  // namespace

IPEM_PLUGIN("ipem-test-good", "1.2.0", &register_good)

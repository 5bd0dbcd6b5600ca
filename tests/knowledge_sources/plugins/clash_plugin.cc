// `ipem-test-clash`: a plugin of its own name whose knowledge source takes a
// name `ipem-test-good` already registered, to test that the registry
// refuses it and names both files.

#include "count_unexecuted.h"
#include "knowledge_sources/plugin_api.h"

namespace {

void register_clash(ipem::knowledge_sources::Registrar& registrar) {
  using namespace ipem::knowledge_sources::test_plugins;
  registrar.add_knowledge_source(count_unexecuted_info(), count_unexecuted_factory());
}

}  // namespace

IPEM_PLUGIN("ipem-test-clash", "0.1", &register_clash)

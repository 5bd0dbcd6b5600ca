// `ipem-execute`: the execute knowledge source as a plugin.

#include "knowledge_sources/plugin_api.h"
#include "plugins/execute/execute.h"

namespace {

void register_execute(ipem::knowledge_sources::Registrar& registrar) {
  registrar.add_knowledge_source(ipem::plugins::execute::execute_info(),
                                 ipem::plugins::execute::execute_factory());
}

}  // namespace

IPEM_PLUGIN("ipem-execute", "1.0", &register_execute)

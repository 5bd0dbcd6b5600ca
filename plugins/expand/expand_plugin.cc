// `ipem-expand`: the expand knowledge source as a plugin.

#include "knowledge_sources/plugin_api.h"
#include "plugins/expand/expand.h"

namespace {

void register_expand(ipem::knowledge_sources::Registrar& registrar) {
  registrar.add_knowledge_source(ipem::plugins::expand::expand_info(),
                                 ipem::plugins::expand::expand_factory());
}

}  // namespace

IPEM_PLUGIN("ipem-expand", "1.0", &register_expand)

// `ipem-excise-redundant`: the excise-redundant knowledge source as a plugin.

#include "knowledge_sources/plugin_api.h"
#include "plugins/excise_redundant/excise_redundant.h"

namespace {

void register_excise_redundant(ipem::knowledge_sources::Registrar& registrar) {
  registrar.add_knowledge_source(ipem::plugins::excise_redundant::excise_redundant_info(),
                                 ipem::plugins::excise_redundant::excise_redundant_factory());
}

}  // namespace

IPEM_PLUGIN("ipem-excise-redundant", "1.0", &register_excise_redundant)

// `ipem-excise-range`: the excise-range knowledge source as a plugin.

#include "knowledge_sources/plugin_api.h"
#include "plugins/excise_range/excise_range.h"

namespace {

void register_excise_range(ipem::knowledge_sources::Registrar& registrar) {
  registrar.add_knowledge_source(ipem::plugins::excise_range::excise_range_info(),
                                 ipem::plugins::excise_range::excise_range_factory());
}

}  // namespace

IPEM_PLUGIN("ipem-excise-range", "1.0", &register_excise_range)

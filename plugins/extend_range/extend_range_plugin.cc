// `ipem-extend-range`: the extend-range knowledge source as a plugin.

#include "knowledge_sources/plugin_api.h"
#include "plugins/extend_range/extend_range.h"

namespace {

void register_extend_range(ipem::knowledge_sources::Registrar& registrar) {
  registrar.add_knowledge_source(ipem::plugins::extend_range::extend_range_info(),
                                 ipem::plugins::extend_range::extend_range_factory());
}

}  // namespace

IPEM_PLUGIN("ipem-extend-range", "1.0", &register_extend_range)

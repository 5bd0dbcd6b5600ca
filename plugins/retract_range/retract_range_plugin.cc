// `ipem-retract-range`: the retract-range knowledge source as a plugin.

#include "knowledge_sources/plugin_api.h"
#include "plugins/retract_range/retract_range.h"

namespace {

void register_retract_range(ipem::knowledge_sources::Registrar& registrar) {
  registrar.add_knowledge_source(ipem::plugins::retract_range::retract_range_info(),
                                 ipem::plugins::retract_range::retract_range_factory());
}

}  // namespace

IPEM_PLUGIN("ipem-retract-range", "1.0", &register_retract_range)

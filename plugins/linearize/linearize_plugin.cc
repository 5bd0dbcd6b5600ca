// `ipem-linearize`: the linearize knowledge source as a plugin.

#include "knowledge_sources/plugin_api.h"
#include "plugins/linearize/linearize.h"

namespace {

void register_linearize(ipem::knowledge_sources::Registrar& registrar) {
  registrar.add_knowledge_source(ipem::plugins::linearize::linearize_info(),
                                 ipem::plugins::linearize::linearize_factory());
}

}  // namespace

IPEM_PLUGIN("ipem-linearize", "1.0", &register_linearize)

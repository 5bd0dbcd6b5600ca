// `ipem-strategy-best-first`: the default strategy as a plugin.

#include "knowledge_sources/plugin_api.h"
#include "plugins/best_first/best_first.h"

namespace {

void register_best_first(ipem::knowledge_sources::Registrar& registrar) {
  registrar.add_strategy(ipem::plugins::best_first::best_first_info(),
                         ipem::plugins::best_first::best_first_factory());
}

}  // namespace

IPEM_PLUGIN("ipem-strategy-best-first", "1.0", &register_best_first)

// `ipem-strategy-ipem`: the paper's strategy as a plugin.

#include "knowledge_sources/plugin_api.h"
#include "plugins/ipem_strategy/ipem_strategy.h"

namespace {

void register_ipem_strategy(ipem::knowledge_sources::Registrar& registrar) {
  registrar.add_strategy(ipem::plugins::ipem_strategy::ipem_strategy_info(),
                         ipem::plugins::ipem_strategy::ipem_strategy_factory());
}

}  // namespace

IPEM_PLUGIN("ipem-strategy-ipem", "1.0", &register_ipem_strategy)

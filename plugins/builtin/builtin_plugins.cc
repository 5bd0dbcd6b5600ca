#include "plugins/builtin/builtin_plugins.h"

#include "knowledge_sources/plugin_api.h"

IPEM_DECLARE_STATIC_PLUGIN(reduce);
IPEM_DECLARE_STATIC_PLUGIN(linearize);
IPEM_DECLARE_STATIC_PLUGIN(expand);
IPEM_DECLARE_STATIC_PLUGIN(excise_range);
IPEM_DECLARE_STATIC_PLUGIN(execute);
IPEM_DECLARE_STATIC_PLUGIN(excise_timed_out);
IPEM_DECLARE_STATIC_PLUGIN(extend_range);
IPEM_DECLARE_STATIC_PLUGIN(excise_redundant);
IPEM_DECLARE_STATIC_PLUGIN(retract_range);
IPEM_DECLARE_STATIC_PLUGIN(best_first);
IPEM_DECLARE_STATIC_PLUGIN(ipem_strategy);

namespace ipem::plugins {

void register_builtin_plugins(knowledge_sources::Registry& registry) {
  for (const knowledge_sources::PluginInfo& info :
       {IPEM_STATIC_PLUGIN_INFO(reduce)(), IPEM_STATIC_PLUGIN_INFO(linearize)(),
        IPEM_STATIC_PLUGIN_INFO(expand)(), IPEM_STATIC_PLUGIN_INFO(excise_range)(),
        IPEM_STATIC_PLUGIN_INFO(execute)(), IPEM_STATIC_PLUGIN_INFO(excise_timed_out)(),
        IPEM_STATIC_PLUGIN_INFO(extend_range)(), IPEM_STATIC_PLUGIN_INFO(excise_redundant)(),
        IPEM_STATIC_PLUGIN_INFO(retract_range)(), IPEM_STATIC_PLUGIN_INFO(best_first)(),
        IPEM_STATIC_PLUGIN_INFO(ipem_strategy)()})
    registry.register_static(info);
}

}  // namespace ipem::plugins

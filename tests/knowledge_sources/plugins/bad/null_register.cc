// A plugin whose PluginInfo has no register callback.

#include "knowledge_sources/plugin_api.h"

extern "C" BOOST_SYMBOL_EXPORT ipem::knowledge_sources::PluginInfo ipem_plugin_info() {
  return {ipem::knowledge_sources::kPluginApiVersion, "ipem-test-null-register", "1.0", nullptr};
}

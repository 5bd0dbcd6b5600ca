// A plugin whose PluginInfo has no name.

#include <stdexcept>

#include "knowledge_sources/plugin_api.h"

namespace {

void register_never_called(ipem::knowledge_sources::Registrar& /*registrar*/) {
  throw std::logic_error("register callback of a nameless plugin was called");
}

}  // namespace

extern "C" BOOST_SYMBOL_EXPORT ipem::knowledge_sources::PluginInfo ipem_plugin_info() {
  return {ipem::knowledge_sources::kPluginApiVersion, nullptr, "1.0", &register_never_called};
}

// A plugin built for a later plugin API: the host must refuse it from the
// version alone, before calling anything else of it.

#include <stdexcept>

#include "knowledge_sources/plugin_api.h"

namespace {

void register_never_called(ipem::knowledge_sources::Registrar& /*registrar*/) {
  // The host refuses the version first; a call would be the bug under test.
  throw std::logic_error("register callback of a wrong-version plugin was called");
}

}  // namespace

extern "C" BOOST_SYMBOL_EXPORT ipem::knowledge_sources::PluginInfo ipem_plugin_info() {
  return {99, "ipem-test-wrong-version", "1.0", &register_never_called};
}

// `ipem-template-twin-steps`: the plugin's entry point. IPEM_PLUGIN writes
// the exported C function ipem_plugin_info in the module (and a uniquely
// named C++ function in the static library ipem_add_plugin also builds).

#include "knowledge_sources/plugin_api.h"
#include "twin_steps.h"

namespace {

void register_twin_steps(ipem::knowledge_sources::Registrar& registrar) {
  registrar.add_knowledge_source(twin_steps::twin_steps_info(), twin_steps::twin_steps_factory());
}

}  // namespace

IPEM_PLUGIN("ipem-template-twin-steps", "1.0", &register_twin_steps)

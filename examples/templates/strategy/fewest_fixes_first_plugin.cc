// `ipem-template-fewest-fixes-first`: the plugin's entry point. IPEM_PLUGIN
// writes the exported C function ipem_plugin_info in the module (and a
// uniquely named C++ function in the static library ipem_add_plugin also
// builds).

#include "fewest_fixes_first.h"
#include "knowledge_sources/plugin_api.h"

namespace {

void register_fewest_fixes_first(ipem::knowledge_sources::Registrar& registrar) {
  registrar.add_strategy(fewest_fixes_first::fewest_fixes_first_info(),
                         fewest_fixes_first::fewest_fixes_first_factory());
}

}  // namespace

IPEM_PLUGIN("ipem-template-fewest-fixes-first", "1.0", &register_fewest_fixes_first)

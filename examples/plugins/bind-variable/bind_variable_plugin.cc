// `ipem-example-bind-variable`: the plugin's entry point (docs/plugins.md).

#include "bind_variable.h"
#include "knowledge_sources/plugin_api.h"

namespace {

void register_bind_variable(ipem::knowledge_sources::Registrar& registrar) {
  registrar.add_knowledge_source(bind_variable::bind_variable_info(),
                                 bind_variable::bind_variable_factory());
}

}  // namespace

IPEM_PLUGIN("ipem-example-bind-variable", "1.0", &register_bind_variable)

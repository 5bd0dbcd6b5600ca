// `ipem-excise-timed-out`: the excise-timed-out knowledge source as a plugin.

#include "knowledge_sources/plugin_api.h"
#include "plugins/excise_timed_out/excise_timed_out.h"

namespace {

void register_excise_timed_out(ipem::knowledge_sources::Registrar& registrar) {
  registrar.add_knowledge_source(ipem::plugins::excise_timed_out::excise_timed_out_info(),
                                 ipem::plugins::excise_timed_out::excise_timed_out_factory());
}

}  // namespace

IPEM_PLUGIN("ipem-excise-timed-out", "1.0", &register_excise_timed_out)

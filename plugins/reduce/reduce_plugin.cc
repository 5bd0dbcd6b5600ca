// `ipem-reduce`: the reduce knowledge source as a plugin.

#include "knowledge_sources/plugin_api.h"
#include "plugins/reduce/reduce.h"

namespace {

void register_reduce(ipem::knowledge_sources::Registrar& registrar) {
  registrar.add_knowledge_source(ipem::plugins::reduce::reduce_info(),
                                 ipem::plugins::reduce::reduce_factory());
}

}  // namespace

IPEM_PLUGIN("ipem-reduce", "1.0", &register_reduce)

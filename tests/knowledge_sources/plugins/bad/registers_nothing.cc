// A plugin whose register callback registers nothing: almost certainly a
// mistake, so the host refuses it rather than list an empty plugin.

#include "knowledge_sources/plugin_api.h"

namespace {

void register_nothing(ipem::knowledge_sources::Registrar& /*registrar*/) {}

}  // namespace

IPEM_PLUGIN("ipem-test-empty", "1.0", &register_nothing)

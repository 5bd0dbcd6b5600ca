#include "knowledge_sources/plugin_api.h"

namespace ipem::knowledge_sources {

Registrar::~Registrar() = default;

}  // namespace ipem::knowledge_sources

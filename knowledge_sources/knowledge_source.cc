#include "knowledge_sources/knowledge_source.h"

namespace ipem::knowledge_sources {

// Out of line so the vtable and type_info have one home in the API library.
KnowledgeSource::~KnowledgeSource() = default;

}  // namespace ipem::knowledge_sources

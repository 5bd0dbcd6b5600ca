#include "knowledge_sources/knowledge_source.h"

namespace ipem::knowledge_sources {

// Out of line so the vtable and type_info have one home in the API library.
KnowledgeSource::~KnowledgeSource() = default;

void KnowledgeSource::affected_anchors(const blackboard::Plan& /*plan*/,
                                       const blackboard::PlanChanges& /*changes*/,
                                       std::span<const Flaw> /*cached*/, AnchorSet& anchors) const {
  anchors.add_whole_plan();
}

}  // namespace ipem::knowledge_sources

#include "knowledge_sources/flaw_classes.h"

#include <algorithm>

namespace ipem::knowledge_sources {

std::optional<std::size_t> paper_class_rank(std::string_view flaw_class) {
  const auto it = std::find(kPaperClassOrder.begin(), kPaperClassOrder.end(), flaw_class);
  if (it == kPaperClassOrder.end()) return std::nullopt;
  return static_cast<std::size_t>(it - kPaperClassOrder.begin());
}

bool is_execution_class(std::string_view flaw_class) {
  return flaw_class == kUnsupportedRange || flaw_class == kUnextendedRange ||
         flaw_class == kTimedOutAction || flaw_class == kUnexecutedAction ||
         flaw_class == kRedundantAction || flaw_class == kContestedRange;
}

}  // namespace ipem::knowledge_sources

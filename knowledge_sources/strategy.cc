#include "knowledge_sources/strategy.h"

#include <algorithm>

namespace ipem::knowledge_sources {

Strategy::~Strategy() = default;

void Strategy::order_fixes(const blackboard::Plan& /*plan*/, const Flaw& /*flaw*/,
                           std::vector<Fix>& fixes) const {
  std::stable_sort(fixes.begin(), fixes.end(),
                   [](const Fix& a, const Fix& b) { return a.cost < b.cost; });
}

}  // namespace ipem::knowledge_sources

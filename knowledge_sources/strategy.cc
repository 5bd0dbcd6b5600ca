#include "knowledge_sources/strategy.h"

#include <algorithm>

namespace ipem::knowledge_sources {

AgendaEntry::~AgendaEntry() = default;
Strategy::~Strategy() = default;

void Strategy::begin_run(std::optional<std::chrono::steady_clock::time_point> /*deadline*/) const {}

void Strategy::new_root(const blackboard::Plan& /*plan*/, RootChange /*change*/) const {}

bool Strategy::ready(const blackboard::Plan& /*plan*/, const AgendaEntry& /*task*/) const {
  return true;
}

void Strategy::order_fixes(const blackboard::Plan& /*plan*/, const AgendaEntry& /*task*/,
                           std::vector<Fix>& fixes) const {
  std::stable_sort(fixes.begin(), fixes.end(),
                   [](const Fix& a, const Fix& b) { return a.cost < b.cost; });
}

double Strategy::evaluate(const blackboard::Plan& plan,
                          std::span<const AgendaEntry* const> agenda) const {
  return static_cast<double>(plan.live_steps().size() - 2 + agenda.size());
}

}  // namespace ipem::knowledge_sources

#include "solution/network_order.h"

#include <limits>

namespace ipem::solution {

std::vector<std::size_t> listing_order(
    std::size_t count, std::span<const std::pair<std::uint32_t, std::uint32_t>> orderings,
    std::span<const std::optional<std::size_t>> first_step) {
  std::vector<std::size_t> waiting(count, 0);
  for (const auto& [before, after] : orderings)
    if (before < count && after < count) ++waiting[after];
  auto key = [&](std::size_t s) {
    const std::optional<std::size_t> first = s < first_step.size() ? first_step[s] : std::nullopt;
    return std::pair{first.value_or(std::numeric_limits<std::size_t>::max()), s};
  };
  std::vector<bool> placed(count, false);
  std::vector<std::size_t> order;
  order.reserve(count);
  // Networks are small (a method's subtasks, the :htn block), so a scan per
  // choice costs less than keeping a heap.
  while (order.size() < count) {
    std::optional<std::size_t> next;
    for (std::size_t s = 0; s < count; ++s)
      if (!placed[s] && waiting[s] == 0 && (!next || key(s) < key(*next))) next = s;
    if (!next) break;  // a cycle; the reader refuses those, so never here
    placed[*next] = true;
    order.push_back(*next);
    for (const auto& [before, after] : orderings)
      if (before == *next && after < count) --waiting[after];
  }
  // Whatever a cycle left out keeps its index order, so every task is listed.
  for (std::size_t s = 0; s < count; ++s)
    if (!placed[s]) order.push_back(s);
  return order;
}

}  // namespace ipem::solution

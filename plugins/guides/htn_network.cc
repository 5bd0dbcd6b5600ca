#include <algorithm>

#include "plugins/guides/htn_network.h"

namespace ipem::plugins::guides::htn {

std::vector<std::uint32_t> remove_task(Network& net, std::uint32_t i) {
  std::vector<std::uint32_t> successors;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  auto renumber = [i](std::uint32_t x) { return x > i ? x - 1 : x; };
  for (const auto& [a, b] : net.edges) {
    if (a == i) {
      successors.push_back(renumber(b));
      continue;
    }
    edges.emplace_back(renumber(a), renumber(b));
  }
  net.edges = std::move(edges);
  net.tasks.erase(net.tasks.begin() + i);
  if (!net.tags.empty()) net.tags.erase(net.tags.begin() + i);
  return successors;
}

void normalize(Network& net) {
  std::sort(net.edges.begin(), net.edges.end());
  net.edges.erase(std::unique(net.edges.begin(), net.edges.end()), net.edges.end());
}

void decompose_task(Network& net, std::uint32_t i, const MethodInstance& instance,
                    std::span<const std::uint32_t> tags) {
  const std::vector<std::uint32_t> successors = remove_task(net, i);
  const auto base = static_cast<std::uint32_t>(net.tasks.size());
  net.tasks.insert(net.tasks.end(), instance.subtasks.begin(), instance.subtasks.end());
  if (!tags.empty()) net.tags.insert(net.tags.end(), tags.begin(), tags.end());
  for (const auto& [a, b] : instance.orderings) net.edges.emplace_back(base + a, base + b);
  for (std::uint32_t s : instance.sinks)
    for (std::uint32_t x : successors) net.edges.emplace_back(base + s, x);
  normalize(net);
}

}  // namespace ipem::plugins::guides::htn

#include "pddl/graph_cycle.h"

#include <cstdint>

namespace ipem::pddl {

std::optional<std::vector<std::size_t>> find_cycle(
    std::size_t nodes, const std::vector<std::pair<std::size_t, std::size_t>>& edges) {
  std::vector<std::vector<std::size_t>> out(nodes);
  for (std::size_t e = 0; e < edges.size(); ++e) out[edges[e].first].push_back(e);
  enum Color : std::uint8_t { kWhite, kGrey, kBlack };
  std::vector<Color> color(nodes, kWhite);
  for (std::size_t root = 0; root < nodes; ++root) {
    if (color[root] != kWhite) continue;
    // Frames of (node, next out-edge to try); path[i] is the edge that
    // entered frame i + 1.
    std::vector<std::pair<std::size_t, std::size_t>> stack{{root, 0}};
    std::vector<std::size_t> path;
    color[root] = kGrey;
    while (!stack.empty()) {
      const std::size_t node = stack.back().first;
      if (stack.back().second == out[node].size()) {
        color[node] = kBlack;
        stack.pop_back();
        if (!path.empty()) path.pop_back();
        continue;
      }
      const std::size_t e = out[node][stack.back().second++];
      const std::size_t target = edges[e].second;
      if (color[target] == kGrey) {
        std::size_t frame = 0;
        while (stack[frame].first != target) ++frame;
        std::vector<std::size_t> cycle(path.begin() + static_cast<std::ptrdiff_t>(frame),
                                       path.end());
        cycle.push_back(e);
        return cycle;
      }
      if (color[target] == kWhite) {
        color[target] = kGrey;
        path.push_back(e);
        stack.emplace_back(target, 0);
      }
    }
  }
  return std::nullopt;
}

}  // namespace ipem::pddl

#include "blackboard/topological_order.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>

namespace ipem::blackboard {

namespace {

// Kahn's bookkeeping: the successors of each node in compressed rows (in the
// order of the edges) and, per node, its predecessors not yet placed.
class Kahn {
 public:
  Kahn(std::span<const OrderNode> nodes, std::span<const std::pair<OrderNode, OrderNode>> edges) {
    std::size_t bound = 0;
    for (OrderNode node : nodes) bound = std::max<std::size_t>(bound, std::size_t{node} + 1);
    waiting_.assign(bound, kNotANode);
    for (OrderNode node : nodes) waiting_[node] = 0;
    // As many distinct nodes as ids up to the largest: every id is a node,
    // and no edge needs the membership test.
    const bool every_id = nodes.size() == bound;
    auto inside = [&](const std::pair<OrderNode, OrderNode>& edge) {
      if (every_id) return edge.first < bound && edge.second < bound;
      return edge.first < bound && edge.second < bound && waiting_[edge.first] != kNotANode &&
             waiting_[edge.second] != kNotANode;
    };
    // Counted into first_[node + 1], summed, filled (first_[node] walking
    // up to the next node's start) and shifted back.
    first_.assign(bound + 1, 0);
    for (const auto& edge : edges) {
      if (!inside(edge)) continue;
      ++first_[edge.first + 1];
      ++waiting_[edge.second];
    }
    for (std::size_t i = 0; i < bound; ++i) first_[i + 1] += first_[i];
    successors_.resize(first_[bound]);
    for (const auto& edge : edges)
      if (inside(edge)) successors_[first_[edge.first]++] = edge.second;
    for (std::size_t i = bound; i > 0; --i) first_[i] = first_[i - 1];
    first_[0] = 0;
    order_.reserve(nodes.size());
  }

  bool ready_at_start(OrderNode node) const { return waiting_[node] == 0; }

  // Appends `node` to the order and hands each successor it frees to
  // `make_ready`.
  template <typename MakeReady>
  void place(OrderNode node, MakeReady&& make_ready) {
    order_.push_back(node);
    for (std::uint32_t i = first_[node]; i < first_[node + 1]; ++i)
      if (--waiting_[successors_[i]] == 0) make_ready(successors_[i]);
  }

  std::vector<OrderNode> take_order() { return std::move(order_); }

 private:
  // waiting_ of an id below the largest node that is not one of the nodes.
  static constexpr std::uint32_t kNotANode = std::numeric_limits<std::uint32_t>::max();

  std::vector<std::uint32_t> first_;  // node -> its first index in successors_
  std::vector<OrderNode> successors_;
  std::vector<std::uint32_t> waiting_;
  std::vector<OrderNode> order_;
};

}  // namespace

std::vector<OrderNode> topological_order(std::span<const OrderNode> nodes,
                                         std::span<const std::pair<OrderNode, OrderNode>> edges,
                                         TieBreak tie_break) {
  Kahn kahn(nodes, edges);
  if (tie_break == TieBreak::kFirstReady) {
    std::vector<OrderNode> queue;  // every node once, in the order it became ready
    queue.reserve(nodes.size());
    for (OrderNode node : nodes)
      if (kahn.ready_at_start(node)) queue.push_back(node);
    for (std::size_t head = 0; head < queue.size(); ++head)
      kahn.place(queue[head], [&](OrderNode next) { queue.push_back(next); });
    return kahn.take_order();
  }
  std::priority_queue<OrderNode, std::vector<OrderNode>, std::greater<>> ready;
  for (OrderNode node : nodes)
    if (kahn.ready_at_start(node)) ready.push(node);
  while (!ready.empty()) {
    const OrderNode node = ready.top();
    ready.pop();
    kahn.place(node, [&](OrderNode next) { ready.push(next); });
  }
  return kahn.take_order();
}

std::vector<OrderNode> topological_order(std::span<const OrderNode> nodes,
                                         std::span<const std::pair<OrderNode, OrderNode>> edges,
                                         const ReadyChoice& choose) {
  Kahn kahn(nodes, edges);
  std::set<OrderNode> ready;
  for (OrderNode node : nodes)
    if (kahn.ready_at_start(node)) ready.insert(node);
  while (!ready.empty()) {
    const OrderNode node = choose(ready);
    if (ready.erase(node) == 0)
      throw std::invalid_argument("topological_order: the choice " + std::to_string(node) +
                                  " is not a ready node");
    kahn.place(node, [&](OrderNode next) { ready.insert(next); });
  }
  return kahn.take_order();
}

}  // namespace ipem::blackboard

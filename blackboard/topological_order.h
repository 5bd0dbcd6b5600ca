#pragma once
// Topological orders by Kahn's algorithm with a deterministic tie-break,
// the one the tree uses: a plan's linearization (plan_graph.h), a ground
// solution's execution order (solution/linearization.h) and the total
// orders of the progression HTN search, which need the smallest step first
// (the order plans are printed and validated in) or a rule of their own,
// and the order graph's closure rebuild (ordering.h), which any order suits
// and which takes the linear-time one. Boost.Graph's topological_sort gives
// a reverse depth-first finishing order and no say in ties.

#include <cstdint>
#include <functional>
#include <set>
#include <span>
#include <utility>
#include <vector>

namespace ipem::blackboard {

// A node of a topological order: a step id (StepId), or any index the
// caller numbers its own things by.
using OrderNode = std::uint32_t;

// How topological_order breaks ties among the ready nodes (those not yet
// placed whose predecessors all are).
enum class TieBreak {
  // The smallest ready node first: the lexicographically smallest
  // topological order, the one plans are printed and validated in.
  kSmallestFirst,
  // In the order the nodes became ready, those ready from the start in the
  // order of `nodes`, the successors of a placed node in the order of
  // `edges`: linear time, for callers that any topological order suits.
  kFirstReady,
};

// A caller's own tie-break: given the ready nodes (never empty, in
// ascending order), it returns the one to place next, which must be one of
// them. It is called once per node placed, in the order they are placed,
// so it may keep its own record of what was placed (and of the ties seen).
using ReadyChoice = std::function<OrderNode(const std::set<OrderNode>& ready)>;

// A topological order of `nodes` (distinct ids, in any order) under
// `edges`, each (before, after), by Kahn's algorithm with the tie-break
// given (the smallest ready node first unless told otherwise). Edges with
// an end outside `nodes` are ignored; an edge given twice counts twice,
// which changes nothing.
//
// Returns the nodes in that order. On a cycle the order stops where no node
// is ready: the result is then shorter than `nodes` and holds the nodes
// placed up to there, none of them on a cycle nor after one. Callers that
// need a total order compare the sizes.
std::vector<OrderNode> topological_order(std::span<const OrderNode> nodes,
                                         std::span<const std::pair<OrderNode, OrderNode>> edges,
                                         TieBreak tie_break = TieBreak::kSmallestFirst);

// The same with the caller's tie-break. Throws std::invalid_argument if
// `choose` returns a node that is not ready.
std::vector<OrderNode> topological_order(std::span<const OrderNode> nodes,
                                         std::span<const std::pair<OrderNode, OrderNode>> edges,
                                         const ReadyChoice& choose);

}  // namespace ipem::blackboard

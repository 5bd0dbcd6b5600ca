#pragma once
// Cycle search for the two orders the reader must keep acyclic: the type
// hierarchy and the orderings of a task network. Internal to pddl.

#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

namespace ipem::pddl {

// Edges are (from, to) over nodes 0..nodes-1. Returns the indices (into
// `edges`) of one cycle, in order, so that edge k's `to` is edge k+1's
// `from` and the last edge returns to the first; nothing if acyclic.
// Iterative, so deep graphs cannot exhaust the stack.
std::optional<std::vector<std::size_t>> find_cycle(
    std::size_t nodes, const std::vector<std::pair<std::size_t, std::size_t>>& edges);

}  // namespace ipem::pddl

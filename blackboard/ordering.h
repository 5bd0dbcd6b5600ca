#pragma once
// The order constraints of a partial plan with a maintained transitive
// closure, so that "necessarily before" is one bit test. Knowledge sources ask
// it millions of times per second; updates are rarer and pay for it.

#include <cstdint>
#include <cstddef>
#include <utility>
#include <vector>

namespace ipem::blackboard {

using StepId = std::uint32_t;

// A DAG over step ids with closure rows kept as bitsets (one row of
// successors and one of predecessors per node, so both directions of an
// update are word-parallel). Node ids are dense and never reused; a removed
// node keeps its id but has no edges and answers false to every query.
//
// Every mutation is recorded on an internal trail: mark() returns a position
// and undo_to(mark) restores the exact state at that position (LIFO).
class OrderGraph {
 public:
  StepId add_node();
  // Removes `node` and every explicit edge touching it; orders that held only
  // through it are gone afterwards (the closure is recomputed).
  void remove_node(StepId node);

  // Adds the explicit constraint `before < after`. Returns false, changing
  // nothing, if it would close a cycle (after is necessarily before `before`,
  // or they are the same node) or either node is not alive.
  bool add_edge(StepId before, StepId after);
  // Removes one explicit edge (not an implied order). Returns false if absent.
  bool remove_edge(StepId before, StepId after);

  // O(1): before < after in every linearization.
  bool necessarily_before(StepId before, StepId after) const;
  // O(1): before < after in some linearization (distinct live nodes, and
  // `after` is not necessarily before `before`).
  bool possibly_before(StepId before, StepId after) const;
  bool alive(StepId node) const { return node < alive_.size() && alive_[node]; }

  std::size_t node_count() const { return alive_.size(); }  // including removed ones
  // Explicit edges in insertion order.
  const std::vector<std::pair<StepId, StepId>>& edges() const { return edges_; }
  bool has_edge(StepId before, StepId after) const;
  // Live nodes necessarily after / before `node`, ascending.
  std::vector<StepId> successors(StepId node) const;
  std::vector<StepId> predecessors(StepId node) const;

  std::size_t mark() const { return trail_.size(); }
  void undo_to(std::size_t mark);

 private:
  // Implementation state (closure bit rows, alive flags, edges, undo trail)
  // is the implementer's choice; the public interface above is the contract.
  std::vector<bool> alive_;
  std::vector<std::pair<StepId, StepId>> edges_;
  std::vector<int> trail_;
};

}  // namespace ipem::blackboard

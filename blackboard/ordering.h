#pragma once
// The order constraints of a partial plan with a maintained transitive
// closure, so that "necessarily before" is one bit test. Knowledge sources ask
// it millions of times per second; updates are rarer and pay for it.

#include <cstddef>
#include <cstdint>
#include <span>
#include <unordered_map>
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
//
// Explicit edges are a multiset: every successful add_edge appends one entry
// to edges() (even when the order was already implied or the same edge is
// present), has_edge is true while any copy remains and remove_edge removes
// the most recent copy. Keeping one entry per call is what lets undo simply
// pop, and lets two knowledge sources post and retract the same order
// independently.
//
// Undo of every kind of mutation restores closure words from a log of the
// words that the mutation changed (old values), so it never recomputes: an
// add_edge logs only the words its ORs changed; remove_edge / remove_node
// recompute the rows that may have changed and log the words that differ.
//
// Const members only read, so concurrent readers are safe without locks.
class OrderGraph {
 public:
  StepId add_node();
  // Removes `node` and every explicit edge touching it; orders that held only
  // through it are gone afterwards (the closure is recomputed). Does nothing
  // (and records nothing) when `node` is not alive.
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

  // The closure rows themselves, for word-parallel scans (e.g. the steps
  // possibly between a producer and a consumer): bit i of word i / 64 is set
  // when node i is necessarily after (successor_bits) or before
  // (predecessor_bits) `node`. Both spans hold (node_count() + 63) / 64 words
  // and stay valid until the next mutation. `node` must be < node_count().
  std::span<const std::uint64_t> successor_bits(StepId node) const;
  std::span<const std::uint64_t> predecessor_bits(StepId node) const;

  std::size_t mark() const { return trail_.size(); }
  void undo_to(std::size_t mark);

  // One closure word that differs from what it was at a trail mark: bit i
  // of `before` / `now` is node word * 64 + i, necessarily after
  // (successors) or before `node`.
  struct WordDiff {
    StepId node = 0;
    bool successors = true;
    std::uint32_t word = 0;
    std::uint64_t before = 0;
    std::uint64_t now = 0;
  };
  // What the mutations since trail mark `mark` changed in the closure, net:
  // every word that differs now, once, ordered by (successors first, node,
  // word). Read from the trail's word log, so the cost is that of the
  // changes, not of the graph; an order that was already implied changes
  // nothing.
  std::vector<WordDiff> changes_since(std::size_t mark) const;

 private:
  enum class Direction : std::uint8_t { kSuccessors = 0, kPredecessors = 1 };
  enum class Change : std::uint8_t { kAddNode, kAddEdge, kRemoveEdge, kRemoveNode };

  // One mutation. Its closure words are word_log_[word_log_begin, next
  // record's begin); a removed node's edges are removed_edges_[removed_begin,
  // end) with their former positions in edges_.
  struct TrailRecord {
    Change change;
    StepId before = 0;  // the edge, or the node for kRemoveNode
    StepId after = 0;
    std::uint32_t edge_position = 0;  // kRemoveEdge: where the edge was
    std::size_t word_log_begin = 0;
    std::size_t removed_begin = 0;
  };
  // A closure word as it was before a mutation. The word is named by
  // (direction, node, word index) rather than by buffer offset because the
  // buffer is re-laid out when capacity grows.
  struct WordChange {
    std::uint64_t key;
    std::uint64_t old_value;
  };
  struct PositionedEdge {
    std::uint32_t position;
    std::pair<StepId, StepId> edge;
  };

  static std::uint64_t edge_key(StepId before, StepId after) {
    return (std::uint64_t{before} << 32) | after;
  }
  std::size_t words_in_use() const { return (alive_.size() + 63) / 64; }
  std::uint64_t* row(Direction direction, StepId node) {
    return rows_.data() + (static_cast<std::size_t>(direction) * capacity_ + node) * stride_;
  }
  const std::uint64_t* row(Direction direction, StepId node) const {
    return rows_.data() + (static_cast<std::size_t>(direction) * capacity_ + node) * stride_;
  }
  static bool test_bit(const std::uint64_t* words, StepId bit) {
    return (words[bit >> 6] >> (bit & 63)) & 1;
  }
  std::vector<StepId> bits_of(const std::uint64_t* words) const;

  void grow();
  // Writes `value` into word `word` of a row, logging the old value if it
  // differs.
  void set_word(Direction direction, StepId node, std::size_t word, std::uint64_t value);
  // ORs (closure row of `source` plus `source` itself) into the `direction`
  // rows of every node in (the opposite closure row of `target` plus
  // `target`); the half of add_edge for one direction.
  void propagate(Direction direction, StepId target, StepId source);
  // Recomputes from edges_ the successor rows of the nodes whose bit is set
  // in `stale_successors` and the predecessor rows of those set in
  // `stale_predecessors`, logging every word that changes. The other rows
  // must already be exact.
  void recompute_rows(const std::vector<std::uint64_t>& stale_successors,
                      const std::vector<std::uint64_t>& stale_predecessors);
  // Whether before < after still holds through another explicit edge out of
  // `before` once the edge itself is gone, so no row changes.
  bool implied_without_edge(StepId before, StepId after) const;
  void restore_words(std::size_t begin);
  void insert_edge(std::size_t position, std::pair<StepId, StepId> edge);
  void erase_edge(std::size_t position);

  // Successor rows [0, capacity_) then predecessor rows [capacity_,
  // 2 * capacity_), each stride_ = capacity_ / 64 words; capacity_ doubles.
  std::vector<std::uint64_t> rows_;
  std::size_t capacity_ = 0;
  std::size_t stride_ = 0;
  std::vector<bool> alive_;
  std::vector<std::pair<StepId, StepId>> edges_;
  std::unordered_map<std::uint64_t, std::uint32_t> edge_multiplicity_;
  std::vector<TrailRecord> trail_;
  std::vector<WordChange> word_log_;
  std::vector<PositionedEdge> removed_edges_;
  std::vector<std::uint64_t> scratch_;  // one row, reused by mutators
};

}  // namespace ipem::blackboard

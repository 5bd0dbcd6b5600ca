#include "blackboard/ordering.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <numeric>

#include "blackboard/topological_order.h"

namespace ipem::blackboard {

namespace {

// A WordChange key: direction in bit 63, node in bits 32-62, word in 0-31.
std::uint64_t word_key(int direction, StepId node, std::size_t word) {
  return (std::uint64_t(direction) << 63) | (std::uint64_t{node} << 32) | word;
}

// Compressed adjacency of the explicit edges, rebuilt for a recomputation.
struct Adjacency {
  std::vector<std::uint32_t> begin;  // node -> first index in `targets`
  std::vector<StepId> targets;

  Adjacency(std::size_t nodes, const std::vector<std::pair<StepId, StepId>>& edges, bool forward)
      : begin(nodes + 1, 0), targets(edges.size()) {
    for (const auto& [from, to] : edges) ++begin[(forward ? from : to) + 1];
    for (std::size_t i = 0; i < nodes; ++i) begin[i + 1] += begin[i];
    std::vector<std::uint32_t> fill(begin.begin(), begin.end() - 1);
    for (const auto& [from, to] : edges) {
      StepId source = forward ? from : to;
      targets[fill[source]++] = forward ? to : from;
    }
  }
  std::span<const StepId> of(StepId node) const {
    return {targets.data() + begin[node], targets.data() + begin[node + 1]};
  }
};

}  // namespace

StepId OrderGraph::add_node() {
  if (alive_.size() == capacity_) grow();
  const auto node = static_cast<StepId>(alive_.size());
  alive_.push_back(true);
  trail_.push_back({Change::kAddNode, node, node, 0, word_log_.size(), removed_edges_.size()});
  return node;
}

void OrderGraph::grow() {
  const std::size_t new_capacity = std::max<std::size_t>(64, capacity_ * 2);
  const std::size_t new_stride = new_capacity / 64;
  std::vector<std::uint64_t> new_rows(2 * new_capacity * new_stride, 0);
  for (std::size_t direction = 0; direction < 2; ++direction)
    for (std::size_t node = 0; node < capacity_; ++node)
      std::copy_n(rows_.data() + (direction * capacity_ + node) * stride_, stride_,
                  new_rows.data() + (direction * new_capacity + node) * new_stride);
  rows_.swap(new_rows);
  capacity_ = new_capacity;
  stride_ = new_stride;
  scratch_.assign(stride_, 0);
}

void OrderGraph::set_word(Direction direction, StepId node, std::size_t word, std::uint64_t value) {
  std::uint64_t& slot = row(direction, node)[word];
  if (slot == value) return;
  word_log_.push_back({word_key(static_cast<int>(direction), node, word), slot});
  slot = value;
}

void OrderGraph::propagate(Direction direction, StepId target, StepId source) {
  const Direction opposite =
      direction == Direction::kSuccessors ? Direction::kPredecessors : Direction::kSuccessors;
  const std::size_t words = words_in_use();
  const std::uint64_t* source_row = row(direction, source);
  std::copy_n(source_row, words, scratch_.data());
  scratch_[source >> 6] |= std::uint64_t{1} << (source & 63);

  auto merge_into = [&](StepId node) {
    // A node already ordered with `source` has its whole closure already.
    if (test_bit(row(direction, node), source)) return;
    const std::uint64_t* current = row(direction, node);
    for (std::size_t w = 0; w < words; ++w)
      if ((current[w] | scratch_[w]) != current[w])
        set_word(direction, node, w, current[w] | scratch_[w]);
  };
  // The opposite row of `target` is not written in this pass, so it can be
  // walked while the rows it names are updated.
  const std::uint64_t* targets = row(opposite, target);
  for (std::size_t w = 0; w < words; ++w)
    for (std::uint64_t bits = targets[w]; bits != 0; bits &= bits - 1)
      merge_into(static_cast<StepId>(w * 64 + std::countr_zero(bits)));
  merge_into(target);
}

bool OrderGraph::add_edge(StepId before, StepId after) {
  if (!alive(before) || !alive(after) || before == after) return false;
  if (necessarily_before(after, before)) return false;
  trail_.push_back({Change::kAddEdge, before, after, 0, word_log_.size(), removed_edges_.size()});
  edges_.emplace_back(before, after);
  ++edge_multiplicity_[edge_key(before, after)];
  if (!necessarily_before(before, after)) {
    propagate(Direction::kSuccessors, before, after);
    propagate(Direction::kPredecessors, after, before);
  }
  return true;
}

bool OrderGraph::remove_edge(StepId before, StepId after) {
  auto found = edge_multiplicity_.find(edge_key(before, after));
  if (found == edge_multiplicity_.end()) return false;
  const auto last = std::find(edges_.rbegin(), edges_.rend(), std::make_pair(before, after));
  const auto position = static_cast<std::size_t>(edges_.rend() - last) - 1;
  const bool last_copy = found->second == 1;

  // The rows that can lose bits are those whose paths may use this edge.
  const std::size_t words = words_in_use();
  std::vector<std::uint64_t> stale_successors(row(Direction::kPredecessors, before),
                                              row(Direction::kPredecessors, before) + words);
  stale_successors[before >> 6] |= std::uint64_t{1} << (before & 63);
  std::vector<std::uint64_t> stale_predecessors(row(Direction::kSuccessors, after),
                                                row(Direction::kSuccessors, after) + words);
  stale_predecessors[after >> 6] |= std::uint64_t{1} << (after & 63);

  trail_.push_back({Change::kRemoveEdge, before, after, static_cast<std::uint32_t>(position),
                    word_log_.size(), removed_edges_.size()});
  erase_edge(position);
  if (last_copy && !implied_without_edge(before, after))
    recompute_rows(stale_successors, stale_predecessors);
  return true;
}

bool OrderGraph::implied_without_edge(StepId before, StepId after) const {
  // Another direct successor that reaches `after` carries every path the
  // removed edge carried (its path cannot use the edge without a cycle).
  for (const auto& [from, to] : edges_)
    if (from == before && necessarily_before(to, after)) return true;
  return false;
}

void OrderGraph::remove_node(StepId node) {
  if (!alive(node)) return;
  const std::size_t words = words_in_use();
  std::vector<std::uint64_t> stale_successors(row(Direction::kPredecessors, node),
                                              row(Direction::kPredecessors, node) + words);
  stale_successors[node >> 6] |= std::uint64_t{1} << (node & 63);
  std::vector<std::uint64_t> stale_predecessors(row(Direction::kSuccessors, node),
                                                row(Direction::kSuccessors, node) + words);
  stale_predecessors[node >> 6] |= std::uint64_t{1} << (node & 63);

  trail_.push_back({Change::kRemoveNode, node, node, 0, word_log_.size(), removed_edges_.size()});
  std::size_t kept = 0;
  for (std::size_t i = 0; i < edges_.size(); ++i) {
    const auto edge = edges_[i];
    if (edge.first == node || edge.second == node) {
      removed_edges_.push_back({static_cast<std::uint32_t>(i), edge});
      auto count = edge_multiplicity_.find(edge_key(edge.first, edge.second));
      if (--count->second == 0) edge_multiplicity_.erase(count);
    } else {
      edges_[kept++] = edge;
    }
  }
  edges_.resize(kept);
  alive_[node] = false;
  recompute_rows(stale_successors, stale_predecessors);
}

void OrderGraph::recompute_rows(const std::vector<std::uint64_t>& stale_successors,
                                const std::vector<std::uint64_t>& stale_predecessors) {
  const std::size_t nodes = alive_.size();
  const std::size_t words = words_in_use();
  const Adjacency out(nodes, edges_, /*forward=*/true);
  const Adjacency in(nodes, edges_, /*forward=*/false);

  // Every node, removed ones too (their rows are cleared here); the edges
  // are acyclic by construction. Any topological order gives the same rows,
  // so the linear-time one.
  std::vector<StepId> all(nodes);
  std::iota(all.begin(), all.end(), StepId{0});
  const std::vector<StepId> order = topological_order(all, edges_, TieBreak::kFirstReady);
  assert(order.size() == nodes);

  // A node's successor row is the union over its direct successors, which
  // come later in topological order, so those rows are final when it is read;
  // symmetrically for predecessors in forward order.
  auto rebuild = [&](Direction direction, StepId node, const Adjacency& neighbours) {
    std::fill_n(scratch_.data(), words, 0);
    for (StepId next : neighbours.of(node)) {
      const std::uint64_t* next_row = row(direction, next);
      for (std::size_t w = 0; w < words; ++w) scratch_[w] |= next_row[w];
      scratch_[next >> 6] |= std::uint64_t{1} << (next & 63);
    }
    for (std::size_t w = 0; w < words; ++w) set_word(direction, node, w, scratch_[w]);
  };
  for (auto it = order.rbegin(); it != order.rend(); ++it)
    if (test_bit(stale_successors.data(), *it)) rebuild(Direction::kSuccessors, *it, out);
  for (StepId node : order)
    if (test_bit(stale_predecessors.data(), node)) rebuild(Direction::kPredecessors, node, in);
}

void OrderGraph::insert_edge(std::size_t position, std::pair<StepId, StepId> edge) {
  edges_.insert(edges_.begin() + static_cast<std::ptrdiff_t>(position), edge);
  ++edge_multiplicity_[edge_key(edge.first, edge.second)];
}

void OrderGraph::erase_edge(std::size_t position) {
  const auto edge = edges_[position];
  edges_.erase(edges_.begin() + static_cast<std::ptrdiff_t>(position));
  auto count = edge_multiplicity_.find(edge_key(edge.first, edge.second));
  if (--count->second == 0) edge_multiplicity_.erase(count);
}

void OrderGraph::restore_words(std::size_t begin) {
  while (word_log_.size() > begin) {
    const WordChange change = word_log_.back();
    word_log_.pop_back();
    const auto direction = static_cast<Direction>(change.key >> 63);
    const auto node = static_cast<StepId>((change.key >> 32) & 0x7fffffff);
    row(direction, node)[change.key & 0xffffffff] = change.old_value;
  }
}

void OrderGraph::undo_to(std::size_t mark) {
  while (trail_.size() > mark) {
    const TrailRecord record = trail_.back();
    trail_.pop_back();
    restore_words(record.word_log_begin);
    switch (record.change) {
      case Change::kAddNode:
        alive_.pop_back();
        break;
      case Change::kAddEdge:
        erase_edge(edges_.size() - 1);
        break;
      case Change::kRemoveEdge:
        insert_edge(record.edge_position, {record.before, record.after});
        break;
      case Change::kRemoveNode:
        alive_[record.before] = true;
        // Ascending former positions, so each insert lands where it was.
        for (std::size_t i = record.removed_begin; i < removed_edges_.size(); ++i)
          insert_edge(removed_edges_[i].position, removed_edges_[i].edge);
        removed_edges_.resize(record.removed_begin);
        break;
    }
  }
}

std::vector<OrderGraph::WordDiff> OrderGraph::changes_since(std::size_t mark) const {
  std::vector<WordDiff> diffs;
  if (mark >= trail_.size()) return diffs;
  // The first logged old value of a word is its value at the mark; stable
  // sorting by key keeps that one first among the word's entries.
  std::vector<WordChange> changes(
      word_log_.begin() + static_cast<std::ptrdiff_t>(trail_[mark].word_log_begin),
      word_log_.end());
  std::stable_sort(changes.begin(), changes.end(),
                   [](const WordChange& a, const WordChange& b) { return a.key < b.key; });
  for (std::size_t i = 0; i < changes.size(); ++i) {
    if (i > 0 && changes[i].key == changes[i - 1].key) continue;
    const auto direction = static_cast<Direction>(changes[i].key >> 63);
    const auto node = static_cast<StepId>((changes[i].key >> 32) & 0x7fffffff);
    const auto word = static_cast<std::uint32_t>(changes[i].key & 0xffffffff);
    const std::uint64_t now = row(direction, node)[word];
    if (now != changes[i].old_value)
      diffs.push_back({node, direction == Direction::kSuccessors, word, changes[i].old_value, now});
  }
  return diffs;
}

bool OrderGraph::necessarily_before(StepId before, StepId after) const {
  const std::size_t nodes = alive_.size();
  if (before >= nodes || after >= nodes) return false;
  return test_bit(row(Direction::kSuccessors, before), after);
}

bool OrderGraph::possibly_before(StepId before, StepId after) const {
  return before != after && alive(before) && alive(after) && !necessarily_before(after, before);
}

bool OrderGraph::has_edge(StepId before, StepId after) const {
  return edge_multiplicity_.contains(edge_key(before, after));
}

std::vector<StepId> OrderGraph::bits_of(const std::uint64_t* words) const {
  std::vector<StepId> nodes;
  for (std::size_t w = 0, n = words_in_use(); w < n; ++w)
    for (std::uint64_t bits = words[w]; bits != 0; bits &= bits - 1)
      nodes.push_back(static_cast<StepId>(w * 64 + std::countr_zero(bits)));
  return nodes;
}

std::vector<StepId> OrderGraph::successors(StepId node) const {
  if (node >= alive_.size()) return {};
  return bits_of(row(Direction::kSuccessors, node));
}

std::vector<StepId> OrderGraph::predecessors(StepId node) const {
  if (node >= alive_.size()) return {};
  return bits_of(row(Direction::kPredecessors, node));
}

std::span<const std::uint64_t> OrderGraph::successor_bits(StepId node) const {
  assert(node < alive_.size());
  return {row(Direction::kSuccessors, node), words_in_use()};
}

std::span<const std::uint64_t> OrderGraph::predecessor_bits(StepId node) const {
  assert(node < alive_.size());
  return {row(Direction::kPredecessors, node), words_in_use()};
}

}  // namespace ipem::blackboard

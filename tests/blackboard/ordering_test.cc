#include "blackboard/ordering.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <random>
#include <thread>
#include <tuple>
#include <vector>

namespace ipem::blackboard {
namespace {

// ---------------------------------------------------------------------------
// Unit tests

TEST(OrderGraph, EmptyGraphAnswersFalse) {
  OrderGraph graph;
  EXPECT_EQ(graph.node_count(), 0u);
  EXPECT_FALSE(graph.alive(0));
  EXPECT_FALSE(graph.necessarily_before(0, 1));
  EXPECT_FALSE(graph.possibly_before(0, 1));
  EXPECT_FALSE(graph.has_edge(0, 1));
  EXPECT_FALSE(graph.add_edge(0, 1));
  EXPECT_FALSE(graph.remove_edge(0, 1));
  EXPECT_TRUE(graph.successors(3).empty());
}

TEST(OrderGraph, NodesAreDenseAndAlive) {
  OrderGraph graph;
  EXPECT_EQ(graph.add_node(), 0u);
  EXPECT_EQ(graph.add_node(), 1u);
  EXPECT_EQ(graph.node_count(), 2u);
  EXPECT_TRUE(graph.alive(0));
  EXPECT_TRUE(graph.alive(1));
  EXPECT_FALSE(graph.alive(2));
  // Unordered distinct nodes can go either way, a node never precedes itself.
  EXPECT_TRUE(graph.possibly_before(0, 1));
  EXPECT_TRUE(graph.possibly_before(1, 0));
  EXPECT_FALSE(graph.possibly_before(0, 0));
  EXPECT_FALSE(graph.necessarily_before(0, 0));
}

TEST(OrderGraph, ClosureIsTransitive) {
  OrderGraph graph;
  for (int i = 0; i < 4; ++i) graph.add_node();
  ASSERT_TRUE(graph.add_edge(0, 1));
  ASSERT_TRUE(graph.add_edge(2, 3));
  ASSERT_TRUE(graph.add_edge(1, 2));
  EXPECT_TRUE(graph.necessarily_before(0, 3));
  EXPECT_TRUE(graph.necessarily_before(1, 3));
  EXPECT_FALSE(graph.necessarily_before(3, 0));
  EXPECT_FALSE(graph.possibly_before(3, 0));
  EXPECT_TRUE(graph.possibly_before(0, 3));
  EXPECT_EQ(graph.successors(0), (std::vector<StepId>{1, 2, 3}));
  EXPECT_EQ(graph.predecessors(3), (std::vector<StepId>{0, 1, 2}));
  EXPECT_EQ(graph.predecessors(0), std::vector<StepId>{});
  EXPECT_FALSE(graph.has_edge(0, 3));  // implied, not explicit
  EXPECT_TRUE(graph.has_edge(1, 2));
}

TEST(OrderGraph, RefusesCyclesAndSelfLoopsWithoutChange) {
  OrderGraph graph;
  for (int i = 0; i < 3; ++i) graph.add_node();
  ASSERT_TRUE(graph.add_edge(0, 1));
  ASSERT_TRUE(graph.add_edge(1, 2));
  const std::size_t mark = graph.mark();
  EXPECT_FALSE(graph.add_edge(2, 0));
  EXPECT_FALSE(graph.add_edge(1, 0));
  EXPECT_FALSE(graph.add_edge(1, 1));
  EXPECT_EQ(graph.mark(), mark);
  EXPECT_EQ(graph.edges().size(), 2u);
  EXPECT_FALSE(graph.necessarily_before(2, 0));
}

TEST(OrderGraph, RemovedNodeAnswersFalseAndRefusesEdges) {
  OrderGraph graph;
  for (int i = 0; i < 4; ++i) graph.add_node();
  ASSERT_TRUE(graph.add_edge(0, 1));
  ASSERT_TRUE(graph.add_edge(1, 2));
  ASSERT_TRUE(graph.add_edge(0, 3));
  ASSERT_TRUE(graph.add_edge(3, 2));
  graph.remove_node(1);
  EXPECT_FALSE(graph.alive(1));
  EXPECT_EQ(graph.node_count(), 4u);  // ids are not reused
  EXPECT_FALSE(graph.necessarily_before(0, 1));
  EXPECT_FALSE(graph.necessarily_before(1, 2));
  EXPECT_FALSE(graph.possibly_before(1, 2));
  EXPECT_FALSE(graph.possibly_before(0, 1));
  EXPECT_FALSE(graph.add_edge(1, 3));
  EXPECT_FALSE(graph.add_edge(3, 1));
  // 0 < 2 still holds through 3.
  EXPECT_TRUE(graph.necessarily_before(0, 2));
  EXPECT_EQ(graph.edges(), (std::vector<std::pair<StepId, StepId>>{{0, 3}, {3, 2}}));
  EXPECT_TRUE(graph.successors(1).empty());
  EXPECT_EQ(graph.successors(0), (std::vector<StepId>{2, 3}));
  graph.remove_node(1);  // already gone: a no-op
  EXPECT_EQ(graph.edges().size(), 2u);
}

TEST(OrderGraph, RemovingANodeDropsOrdersThatHeldOnlyThroughIt) {
  OrderGraph graph;
  for (int i = 0; i < 3; ++i) graph.add_node();
  ASSERT_TRUE(graph.add_edge(0, 1));
  ASSERT_TRUE(graph.add_edge(1, 2));
  graph.remove_node(1);
  EXPECT_FALSE(graph.necessarily_before(0, 2));
  EXPECT_TRUE(graph.possibly_before(2, 0));
  EXPECT_TRUE(graph.add_edge(2, 0));
}

TEST(OrderGraph, RemoveEdgeKeepsOrdersImpliedOtherwise) {
  OrderGraph graph;
  for (int i = 0; i < 3; ++i) graph.add_node();
  ASSERT_TRUE(graph.add_edge(0, 1));
  ASSERT_TRUE(graph.add_edge(1, 2));
  ASSERT_TRUE(graph.add_edge(0, 2));
  EXPECT_TRUE(graph.remove_edge(0, 2));
  EXPECT_TRUE(graph.necessarily_before(0, 2));
  EXPECT_TRUE(graph.remove_edge(1, 2));
  EXPECT_FALSE(graph.necessarily_before(0, 2));
  EXPECT_FALSE(graph.necessarily_before(1, 2));
  EXPECT_TRUE(graph.necessarily_before(0, 1));
  EXPECT_FALSE(graph.remove_edge(1, 2));
  EXPECT_FALSE(graph.remove_edge(0, 2));  // was implied only, never explicit now
}

TEST(OrderGraph, DuplicateEdgesAreCountedPerCall) {
  OrderGraph graph;
  for (int i = 0; i < 2; ++i) graph.add_node();
  ASSERT_TRUE(graph.add_edge(0, 1));
  ASSERT_TRUE(graph.add_edge(0, 1));
  EXPECT_EQ(graph.edges().size(), 2u);
  EXPECT_TRUE(graph.remove_edge(0, 1));
  EXPECT_TRUE(graph.has_edge(0, 1));
  EXPECT_TRUE(graph.necessarily_before(0, 1));
  EXPECT_TRUE(graph.remove_edge(0, 1));
  EXPECT_FALSE(graph.has_edge(0, 1));
  EXPECT_FALSE(graph.necessarily_before(0, 1));
  EXPECT_FALSE(graph.remove_edge(0, 1));
}

TEST(OrderGraph, RemoveEdgeTakesTheMostRecentCopy) {
  OrderGraph graph;
  for (int i = 0; i < 3; ++i) graph.add_node();
  ASSERT_TRUE(graph.add_edge(0, 1));
  ASSERT_TRUE(graph.add_edge(1, 2));
  ASSERT_TRUE(graph.add_edge(0, 1));
  ASSERT_TRUE(graph.remove_edge(0, 1));
  EXPECT_EQ(graph.edges(), (std::vector<std::pair<StepId, StepId>>{{0, 1}, {1, 2}}));
}

TEST(OrderGraph, UndoRestoresEveryKindOfMutation) {
  OrderGraph graph;
  for (int i = 0; i < 4; ++i) graph.add_node();
  ASSERT_TRUE(graph.add_edge(0, 1));
  ASSERT_TRUE(graph.add_edge(1, 2));
  ASSERT_TRUE(graph.add_edge(2, 3));
  const auto edges_before = graph.edges();
  const std::size_t mark = graph.mark();

  graph.remove_node(2);
  EXPECT_FALSE(graph.necessarily_before(0, 3));
  ASSERT_TRUE(graph.add_edge(3, 0));
  const StepId extra = graph.add_node();
  ASSERT_TRUE(graph.add_edge(extra, 3));
  ASSERT_TRUE(graph.remove_edge(0, 1));

  graph.undo_to(mark);
  EXPECT_EQ(graph.node_count(), 4u);
  EXPECT_TRUE(graph.alive(2));
  EXPECT_EQ(graph.edges(), edges_before);
  EXPECT_TRUE(graph.necessarily_before(0, 3));
  EXPECT_FALSE(graph.necessarily_before(3, 0));
  EXPECT_EQ(graph.successors(0), (std::vector<StepId>{1, 2, 3}));
  EXPECT_EQ(graph.mark(), mark);
  // The restored graph is fully usable.
  EXPECT_FALSE(graph.add_edge(3, 0));
  EXPECT_TRUE(graph.add_edge(0, 2));
}

TEST(OrderGraph, UndoOfRemoveNodeRestoresEdgePositions) {
  OrderGraph graph;
  for (int i = 0; i < 4; ++i) graph.add_node();
  ASSERT_TRUE(graph.add_edge(1, 0));
  ASSERT_TRUE(graph.add_edge(2, 3));
  ASSERT_TRUE(graph.add_edge(1, 3));
  ASSERT_TRUE(graph.add_edge(0, 2));
  ASSERT_TRUE(graph.add_edge(1, 2));
  const auto edges_before = graph.edges();
  const std::size_t mark = graph.mark();
  graph.remove_node(1);
  EXPECT_EQ(graph.edges(), (std::vector<std::pair<StepId, StepId>>{{2, 3}, {0, 2}}));
  graph.undo_to(mark);
  EXPECT_EQ(graph.edges(), edges_before);
}

TEST(OrderGraph, GrowsPastSeveralWordsAndUndoes) {
  OrderGraph graph;
  constexpr StepId kNodes = 300;
  for (StepId i = 0; i < kNodes; ++i) graph.add_node();
  const std::size_t mark = graph.mark();
  for (StepId i = 0; i + 1 < kNodes; ++i) ASSERT_TRUE(graph.add_edge(i, i + 1));
  EXPECT_TRUE(graph.necessarily_before(0, kNodes - 1));
  EXPECT_TRUE(graph.necessarily_before(63, 64));
  EXPECT_TRUE(graph.necessarily_before(5, 200));
  EXPECT_EQ(graph.successors(kNodes - 3), (std::vector<StepId>{kNodes - 2, kNodes - 1}));
  EXPECT_EQ(graph.predecessors(kNodes - 1).size(), kNodes - 1);
  EXPECT_FALSE(graph.add_edge(kNodes - 1, 0));
  // Nodes added after orders exist force the rows to be re-laid out.
  for (StepId i = 0; i < kNodes; ++i) graph.add_node();
  EXPECT_TRUE(graph.add_edge(kNodes - 1, kNodes + 10));
  EXPECT_TRUE(graph.necessarily_before(0, kNodes + 10));
  graph.undo_to(mark);
  EXPECT_EQ(graph.node_count(), kNodes);
  EXPECT_TRUE(graph.edges().empty());
  for (StepId i = 0; i < kNodes; i += 7)
    for (StepId j = 0; j < kNodes; j += 5) EXPECT_FALSE(graph.necessarily_before(i, j));
}

TEST(OrderGraph, BitRowsMatchTheQueries) {
  OrderGraph graph;
  for (int i = 0; i < 70; ++i) graph.add_node();
  ASSERT_TRUE(graph.add_edge(3, 66));
  ASSERT_TRUE(graph.add_edge(66, 69));
  const auto successors = graph.successor_bits(3);
  ASSERT_EQ(successors.size(), 2u);
  EXPECT_EQ(successors[0], 0u);
  EXPECT_EQ(successors[1], (std::uint64_t{1} << 2) | (std::uint64_t{1} << 5));
  const auto predecessors = graph.predecessor_bits(69);
  EXPECT_EQ(predecessors[0], std::uint64_t{1} << 3);
  EXPECT_EQ(predecessors[1], std::uint64_t{1} << 2);
}

// ---------------------------------------------------------------------------
// Property tests against a naive reference: the same multiset of explicit
// edges, with reachability recomputed by depth-first search on every query.

struct NaiveOrder {
  std::vector<char> alive;
  std::vector<std::pair<StepId, StepId>> edges;

  std::vector<std::vector<char>> reachability() const {
    const std::size_t n = alive.size();
    std::vector<std::vector<StepId>> out(n);
    for (const auto& [from, to] : edges) out[from].push_back(to);
    std::vector<std::vector<char>> reach(n, std::vector<char>(n, 0));
    for (StepId start = 0; start < n; ++start) {
      std::vector<StepId> stack{start};
      while (!stack.empty()) {
        const StepId node = stack.back();
        stack.pop_back();
        for (StepId next : out[node])
          if (!reach[start][next]) {
            reach[start][next] = true;
            stack.push_back(next);
          }
      }
    }
    return reach;
  }
  bool is_alive(StepId node) const { return node < alive.size() && alive[node]; }
  bool add_edge(StepId before, StepId after) {
    if (!is_alive(before) || !is_alive(after) || before == after) return false;
    if (reachability()[after][before]) return false;
    edges.emplace_back(before, after);
    return true;
  }
  bool remove_edge(StepId before, StepId after) {
    for (std::size_t i = edges.size(); i-- > 0;)
      if (edges[i] == std::make_pair(before, after)) {
        edges.erase(edges.begin() + static_cast<std::ptrdiff_t>(i));
        return true;
      }
    return false;
  }
  void remove_node(StepId node) {
    if (!is_alive(node)) return;
    alive[node] = false;
    std::erase_if(edges, [&](const auto& e) { return e.first == node || e.second == node; });
  }
};

void expect_same(const OrderGraph& graph, const NaiveOrder& reference) {
  const std::size_t n = reference.alive.size();
  ASSERT_EQ(graph.node_count(), n);
  ASSERT_EQ(graph.edges(), reference.edges);
  const auto reach = reference.reachability();
  std::vector<std::vector<char>> explicit_edges(n, std::vector<char>(n, 0));
  for (const auto& [from, to] : reference.edges) explicit_edges[from][to] = true;
  // One id past the end checks that unknown nodes answer false.
  for (StepId a = 0; a <= n; ++a) {
    ASSERT_EQ(graph.alive(a), reference.is_alive(a)) << a;
    std::vector<StepId> successors;
    std::vector<StepId> predecessors;
    for (StepId b = 0; b <= n; ++b) {
      const bool before = a < n && b < n && reach[a][b];
      // Plain comparisons first: a gtest assertion per pair would dominate.
      if (graph.necessarily_before(a, b) != before) FAIL() << "necessarily " << a << " < " << b;
      const bool possibly = a != b && reference.is_alive(a) && reference.is_alive(b) &&
                            !(a < n && b < n && reach[b][a]);
      if (graph.possibly_before(a, b) != possibly) FAIL() << "possibly " << a << " < " << b;
      const bool explicit_edge = a < n && b < n && explicit_edges[a][b];
      if (graph.has_edge(a, b) != explicit_edge) FAIL() << "has_edge " << a << " -> " << b;
      if (before) successors.push_back(b);
      if (a < n && b < n && reach[b][a]) predecessors.push_back(b);
    }
    ASSERT_EQ(graph.successors(a), successors) << a;
    ASSERT_EQ(graph.predecessors(a), predecessors) << a;
    if (a < n) {
      const auto row = graph.successor_bits(a);
      ASSERT_EQ(row.size(), (n + 63) / 64);
      std::size_t bits = 0;
      for (std::uint64_t word : row) bits += static_cast<std::size_t>(std::popcount(word));
      ASSERT_EQ(bits, successors.size());
    }
  }
}

// Starts from `initial_nodes` nodes with about two random orders each, then
// runs `steps` random operations; `max_nodes` bounds the graph.
void run_random_order_sequence(unsigned seed, int steps, std::size_t initial_nodes,
                               std::size_t max_nodes) {
  std::mt19937 random(seed);
  auto chance = [&](int percent) { return static_cast<int>(random() % 100) < percent; };
  OrderGraph graph;
  NaiveOrder reference;
  for (std::size_t i = 0; i < initial_nodes; ++i) {
    graph.add_node();
    reference.alive.push_back(true);
  }
  for (std::size_t i = 0; i < 2 * initial_nodes; ++i) {
    const auto a = static_cast<StepId>(random() % initial_nodes);
    const auto b = static_cast<StepId>(random() % initial_nodes);
    ASSERT_EQ(graph.add_edge(std::min(a, b), std::max(a, b)),
              reference.add_edge(std::min(a, b), std::max(a, b)));
  }
  ASSERT_NO_FATAL_FAILURE(expect_same(graph, reference));
  struct Saved {
    std::size_t mark;
    NaiveOrder reference;
  };
  std::vector<Saved> marks;

  for (int step = 0; step < steps; ++step) {
    const std::size_t n = reference.alive.size();
    auto any_node = [&] { return static_cast<StepId>(random() % (n + 1)); };  // may be unknown
    const int op = static_cast<int>(random() % 100);
    if (op < 12 || n < 2) {
      if (n < max_nodes) {
        ASSERT_EQ(graph.add_node(), n);
        reference.alive.push_back(true);
      }
    } else if (op < 70) {
      StepId a = any_node();
      StepId b = any_node();
      // Orienting most pairs by id keeps the graph deep instead of refusing
      // every other edge as a cycle.
      if (chance(70) && a > b) std::swap(a, b);
      SCOPED_TRACE(testing::Message() << "add_edge " << a << " " << b);
      ASSERT_EQ(graph.add_edge(a, b), reference.add_edge(a, b));
    } else if (op < 82) {
      StepId a = any_node();
      StepId b = any_node();
      if (!reference.edges.empty() && chance(80))
        std::tie(a, b) = reference.edges[random() % reference.edges.size()];
      SCOPED_TRACE(testing::Message() << "remove_edge " << a << " " << b);
      ASSERT_EQ(graph.remove_edge(a, b), reference.remove_edge(a, b));
    } else if (op < 85) {
      const StepId node = any_node();
      graph.remove_node(node);
      reference.remove_node(node);
    } else if (op < 92) {
      marks.push_back({graph.mark(), reference});
    } else if (!marks.empty() && chance(70)) {
      // Mostly back to a recent mark (as a search backtracks), sometimes far.
      std::size_t back = 0;
      while (back + 1 < marks.size() && chance(40)) ++back;
      const std::size_t keep = marks.size() - 1 - back;
      graph.undo_to(marks[keep].mark);
      reference = marks[keep].reference;
      marks.resize(chance(50) ? keep + 1 : keep);
    }
    SCOPED_TRACE(testing::Message() << "seed " << seed << " step " << step);
    ASSERT_NO_FATAL_FAILURE(expect_same(graph, reference));
  }
  // Unwinding everything leaves the empty graph.
  graph.undo_to(0);
  ASSERT_NO_FATAL_FAILURE(expect_same(graph, NaiveOrder{}));
}

TEST(OrderGraphProperty, RandomSequencesMatchNaiveReachability) {
  for (unsigned seed : {1u, 2u, 3u}) run_random_order_sequence(seed, 1500, 40, 60);
}

TEST(OrderGraphProperty, RandomSequencesOnWideGraphs) {
  // Past two words per row and past a capacity doubling mid-sequence.
  run_random_order_sequence(11, 1000, 120, 150);
}

TEST(OrderGraphProperty, CopiesAreIndependentSnapshots) {
  std::mt19937 random(7);
  OrderGraph graph;
  for (int i = 0; i < 40; ++i) graph.add_node();
  for (int i = 0; i < 120; ++i) {
    StepId a = random() % 40;
    StepId b = random() % 40;
    if (a > b) std::swap(a, b);
    graph.add_edge(a, b);
  }
  const OrderGraph snapshot = graph;
  const std::size_t mark = graph.mark();
  for (int i = 0; i < 200; ++i) {
    switch (random() % 3) {
      case 0:
        graph.add_edge(random() % 40, random() % 40);
        break;
      case 1:
        if (!graph.edges().empty()) {
          const auto edge = graph.edges()[random() % graph.edges().size()];
          graph.remove_edge(edge.first, edge.second);
        }
        break;
      default:
        if (random() % 10 == 0) graph.remove_node(random() % 40);
    }
  }
  graph.undo_to(mark);
  ASSERT_EQ(graph.edges(), snapshot.edges());
  for (StepId a = 0; a < 40; ++a) {
    ASSERT_EQ(graph.alive(a), snapshot.alive(a));
    const auto row = graph.successor_bits(a);
    const auto expected = snapshot.successor_bits(a);
    ASSERT_TRUE(std::equal(row.begin(), row.end(), expected.begin(), expected.end())) << a;
    const auto back = graph.predecessor_bits(a);
    const auto expected_back = snapshot.predecessor_bits(a);
    ASSERT_TRUE(std::equal(back.begin(), back.end(), expected_back.begin(), expected_back.end()));
  }
}

TEST(OrderGraphProperty, ConcurrentReadersSeeTheSameAnswers) {
  std::mt19937 random(5);
  constexpr StepId kNodes = 200;
  OrderGraph graph;
  for (StepId i = 0; i < kNodes; ++i) graph.add_node();
  for (int i = 0; i < 400; ++i) {
    const StepId a = random() % kNodes;
    const StepId b = random() % kNodes;
    graph.add_edge(std::min(a, b), std::max(a, b));
  }
  graph.remove_node(17);
  auto answers = [&graph] {
    std::vector<char> result;
    for (StepId a = 0; a < kNodes; ++a) {
      for (StepId b = 0; b < kNodes; ++b) {
        result.push_back(graph.necessarily_before(a, b));
        result.push_back(graph.possibly_before(a, b));
      }
      result.push_back(static_cast<char>(graph.successors(a).size()));
    }
    return result;
  };
  const std::vector<char> expected = answers();
  std::vector<std::vector<char>> seen(4);
  std::vector<std::thread> readers;
  for (auto& out : seen) readers.emplace_back([&out, &answers] { out = answers(); });
  for (auto& reader : readers) reader.join();
  for (const auto& out : seen) EXPECT_EQ(out, expected);
}

}  // namespace
}  // namespace ipem::blackboard

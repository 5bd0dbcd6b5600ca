// topological_order (blackboard/topological_order.h): the smallest ready
// node first, the first ready first, a caller's choice among the ready
// nodes, and what is left of the order on a cycle.

#include "blackboard/topological_order.h"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

namespace ipem::blackboard {
namespace {

using Nodes = std::vector<OrderNode>;
using Edges = std::vector<std::pair<OrderNode, OrderNode>>;

TEST(TopologicalOrder, AnEmptyGraphHasAnEmptyOrder) {
  EXPECT_TRUE(topological_order(Nodes{}, Edges{}).empty());
  EXPECT_TRUE(topological_order(Nodes{}, Edges{{0, 1}}).empty());
  int calls = 0;
  auto count = [&calls](const std::set<OrderNode>& ready) {
    ++calls;
    return *ready.begin();
  };
  EXPECT_TRUE(topological_order(Nodes{}, Edges{}, count).empty());
  EXPECT_EQ(calls, 0);
}

TEST(TopologicalOrder, NodesWithoutEdgesComeInAscendingOrder) {
  EXPECT_EQ(topological_order(Nodes{4, 0, 2}, Edges{}), (Nodes{0, 2, 4}));
}

TEST(TopologicalOrder, TiesGoToTheSmallestReadyNode) {
  // 3 -> 1, 3 -> 0, 2 -> 0: 2 and 3 are ready first; after 2, 3 is the only
  // one; then 0 and 1, smallest first.
  EXPECT_EQ(topological_order(Nodes{0, 1, 2, 3}, Edges{{3, 1}, {3, 0}, {2, 0}}),
            (Nodes{2, 3, 0, 1}));
  // A node released later still comes before a larger one ready since the
  // start: 0 -> 1, with 4 ready from the beginning.
  EXPECT_EQ(topological_order(Nodes{0, 1, 4}, Edges{{0, 1}}), (Nodes{0, 1, 4}));
}

TEST(TopologicalOrder, TheOrderOfEdgesAndNodesDoesNotMatter) {
  const Edges edges{{0, 3}, {1, 3}, {3, 4}, {2, 4}, {0, 1}};
  const Nodes expected{0, 1, 2, 3, 4};
  EXPECT_EQ(topological_order(Nodes{0, 1, 2, 3, 4}, edges), expected);
  EXPECT_EQ(topological_order(Nodes{4, 3, 2, 1, 0}, Edges(edges.rbegin(), edges.rend())), expected);
}

TEST(TopologicalOrder, RepeatedEdgesAndEdgesOutsideTheNodesAreHarmless) {
  // 7 is not a node: its edges are ignored, so 1 is ready at once.
  EXPECT_EQ(topological_order(Nodes{1, 3}, Edges{{3, 1}, {3, 1}, {7, 1}, {1, 9}}), (Nodes{3, 1}));
  EXPECT_EQ(topological_order(Nodes{1, 3}, Edges{{7, 3}, {1, 3}}), (Nodes{1, 3}));
}

TEST(TopologicalOrder, ACycleLeavesTheNodesBeforeIt) {
  // 0 -> 1 -> 2 -> 1, 2 -> 3, and 4 on its own: 0 and 4 are placed, the
  // cycle and what follows it are not.
  const Nodes order =
      topological_order(Nodes{0, 1, 2, 3, 4}, Edges{{0, 1}, {1, 2}, {2, 1}, {2, 3}});
  EXPECT_EQ(order, (Nodes{0, 4}));
  // A node ordered before itself is a cycle too.
  EXPECT_EQ(topological_order(Nodes{0, 1}, Edges{{1, 1}}), (Nodes{0}));
  // With a choice as well.
  auto first = [](const std::set<OrderNode>& ready) { return *ready.begin(); };
  EXPECT_EQ(topological_order(Nodes{0, 1, 2}, Edges{{0, 1}, {1, 0}}, first), (Nodes{2}));
}

TEST(TopologicalOrder, TheCallersChoiceBreaksTies) {
  // The largest ready node first, and every set of ready nodes recorded.
  std::vector<std::set<OrderNode>> seen;
  auto largest = [&seen](const std::set<OrderNode>& ready) {
    seen.push_back(ready);
    return *ready.rbegin();
  };
  EXPECT_EQ(topological_order(Nodes{0, 1, 2, 3}, Edges{{3, 1}, {3, 0}, {2, 0}}, largest),
            (Nodes{3, 2, 1, 0}));
  EXPECT_EQ(seen, (std::vector<std::set<OrderNode>>{{2, 3}, {1, 2}, {0, 1}, {0}}));
  // Choosing the smallest gives the default order.
  auto smallest = [](const std::set<OrderNode>& ready) { return *ready.begin(); };
  const Edges edges{{5, 1}, {4, 2}, {0, 2}};
  EXPECT_EQ(topological_order(Nodes{0, 1, 2, 4, 5}, edges, smallest),
            topological_order(Nodes{0, 1, 2, 4, 5}, edges));
}

TEST(TopologicalOrder, FirstReadyPlacesNodesInTheOrderTheyBecameReady) {
  // 4 and 0 are ready from the start, in the order of the nodes; 0 frees 3
  // then 1 (the order of its edges), and 3 frees 2.
  const Nodes nodes{4, 0, 1, 2, 3};
  const Edges edges{{0, 3}, {3, 2}, {0, 1}};
  EXPECT_EQ(topological_order(nodes, edges, TieBreak::kFirstReady), (Nodes{4, 0, 3, 1, 2}));
  EXPECT_EQ(topological_order(nodes, edges, TieBreak::kSmallestFirst), (Nodes{0, 1, 3, 2, 4}));
  EXPECT_EQ(topological_order(nodes, edges), (Nodes{0, 1, 3, 2, 4}));
  // A cycle stops it the same way.
  EXPECT_EQ(topological_order(Nodes{0, 1, 2}, Edges{{1, 2}, {2, 1}}, TieBreak::kFirstReady),
            (Nodes{0}));
  EXPECT_TRUE(topological_order(Nodes{}, Edges{}, TieBreak::kFirstReady).empty());
}

TEST(TopologicalOrder, AChoiceThatIsNotReadyIsRefused) {
  auto blocked = [](const std::set<OrderNode>&) { return OrderNode{1}; };
  EXPECT_THROW(topological_order(Nodes{0, 1}, Edges{{0, 1}}, blocked), std::invalid_argument);
}

}  // namespace
}  // namespace ipem::blackboard

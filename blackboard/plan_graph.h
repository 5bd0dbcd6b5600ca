#pragma once
// The plan's steps and orders as a Boost.Graph, for the Graphviz picture of
// a plan (`ipem plan --dot`, debugging), and the plan's deterministic
// linearization (topological_order.h's order over its live steps).

#include <ostream>
#include <vector>

#include <boost/graph/adjacency_list.hpp>

#include "blackboard/plan.h"

namespace ipem::blackboard {

// Bundled properties of PlanBoostGraph: which step a vertex is, and whether
// an edge is an explicit order or a range.
struct PlanGraphVertex {
  StepId step = 0;
};
struct PlanGraphEdge {
  bool is_range = false;  // else an explicit order
  RangeId range = 0;
};
// Vertices are the live steps in ascending id order (vertex i is the i-th
// live step); edges the explicit orders between them and, on request, the
// live ranges.
using PlanBoostGraph = boost::adjacency_list<boost::vecS, boost::vecS, boost::bidirectionalS,
                                             PlanGraphVertex, PlanGraphEdge>;

PlanBoostGraph make_plan_graph(const Plan& plan, bool with_ranges = false);

// A linearization of the live steps: among the steps whose predecessors are
// all placed, the smallest id comes first, so the answer is deterministic.
// Throws std::logic_error if the orders are cyclic (an ill-formed plan).
std::vector<StepId> topological_order(const Plan& plan);

// Graphviz text: steps labelled `s3 move(a, ?x12)` with their kind and
// state, solid edges for explicit orders, dashed edges labelled with the
// protected literal for ranges.
void write_dot(const Plan& plan, std::ostream& out);

}  // namespace ipem::blackboard

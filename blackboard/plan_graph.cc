#include "blackboard/plan_graph.h"

#include <stdexcept>
#include <string>

#include <boost/graph/graphviz.hpp>
#include <boost/property_map/function_property_map.hpp>

#include "blackboard/plan_names.h"
#include "blackboard/topological_order.h"

namespace ipem::blackboard {
namespace {

using Vertex = boost::graph_traits<PlanBoostGraph>::vertex_descriptor;
using Edge = boost::graph_traits<PlanBoostGraph>::edge_descriptor;

// DOT string literal: write_graphviz leaves attribute values to the writers.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

PlanBoostGraph make_plan_graph(const Plan& plan, bool with_ranges) {
  const std::vector<StepId> live = plan.live_steps();
  // Sized up front rather than add_vertex(property): that path trips a GCC
  // maybe-uninitialized false positive inside Boost's named_graph at -O2.
  PlanBoostGraph graph(live.size());
  std::vector<Vertex> vertex_of(plan.step_count(),
                                boost::graph_traits<PlanBoostGraph>::null_vertex());
  for (Vertex v = 0; v < live.size(); ++v) {
    graph[v].step = live[v];
    vertex_of[live[v]] = v;
  }
  auto both_live = [&](StepId a, StepId b) {
    return a < vertex_of.size() && b < vertex_of.size() && plan.alive(a) && plan.alive(b);
  };
  for (const auto& [before, after] : plan.orders().edges())
    if (both_live(before, after))
      boost::add_edge(vertex_of[before], vertex_of[after], PlanGraphEdge{false, 0}, graph);
  if (with_ranges) {
    for (RangeId r = 0; r < plan.range_count(); ++r) {
      const Range& range = plan.range(r);
      if (plan.range_alive(r) && both_live(range.producer, range.consumer))
        boost::add_edge(vertex_of[range.producer], vertex_of[range.consumer],
                        PlanGraphEdge{true, r}, graph);
    }
  }
  return graph;
}

std::vector<StepId> topological_order(const Plan& plan) {
  const std::vector<StepId> live = plan.live_steps();
  std::vector<StepId> order = topological_order(live, plan.orders().edges());
  if (order.size() != live.size())
    throw std::logic_error("topological_order: the plan's orders are cyclic");
  return order;
}

void write_dot(const Plan& plan, std::ostream& out) {
  const PlanBoostGraph graph = make_plan_graph(plan, true);
  const PlanNamer names(plan);
  auto vertex_writer = [&](std::ostream& os, Vertex v) {
    const StepId s = graph[v].step;
    std::string label = names.labelled_step(s);
    const char* shape = "box";
    switch (plan.kind(s)) {
      case StepKind::kBegin:
      case StepKind::kEnd:
        shape = "doubleoctagon";
        break;
      case StepKind::kCompound:
        shape = "ellipse";
        break;
      case StepKind::kPrimitive:
        break;
    }
    if (plan.state(s) != StepState::kUnexecuted)
      label += " [" + std::string(to_string(plan.state(s))) + "]";
    os << "[label=" << quoted(label) << ", shape=" << shape;
    if (plan.state(s) == StepState::kExecuting) os << ", style=filled, fillcolor=lightgrey";
    if (plan.state(s) == StepState::kTimedOut) os << ", style=dotted";
    os << "]";
  };
  auto edge_writer = [&](std::ostream& os, Edge e) {
    const PlanGraphEdge& edge = graph[e];
    if (!edge.is_range) {
      os << "[style=solid]";
      return;
    }
    os << "[style=dashed, label="
       << quoted("r" + std::to_string(edge.range) + " " +
                 names.literal(plan.produced_literal(edge.range)))
       << (plan.range_unsupported(edge.range) ? ", color=red" : "") << "]";
  };
  auto graph_writer = [](std::ostream& os) { os << "rankdir=LR;\n"; };
  auto vertex_id = boost::make_function_property_map<Vertex, std::string>(
      [&](Vertex v) { return "s" + std::to_string(graph[v].step); });
  boost::write_graphviz(out, graph, vertex_writer, edge_writer, graph_writer, vertex_id);
}

}  // namespace ipem::blackboard

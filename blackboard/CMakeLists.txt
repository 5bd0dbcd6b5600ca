# The blackboard: symbols, schemas, the partial plan and its events.
add_library(ipem_blackboard STATIC
  symbols.cc
  schema.cc
  method_preconditions.cc
  ordering.cc
  codesignation.cc
  events.cc
  plan.cc
  plan_changes.cc
  plan_decomposition.cc
  plan_dump.cc
  plan_events.cc
  plan_names.cc
  plan_ranges.cc
  well_formed.cc
  plan_graph.cc
  topological_order.cc
)
target_link_libraries(ipem_blackboard PUBLIC ipem_options Boost::boost)


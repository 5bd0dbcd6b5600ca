# Solution plans: IPC plan text, the independent validator and the
# extraction of a ground solution from a finished partial plan.
add_library(ipem_solution STATIC
  solution_plan.cc
  plan_text.cc
  plan_reader.cc
  htn_plan_reader.cc
  plan_writer.cc
  ground_state.cc
  validation_text.cc
  decomposition_tree.cc
  network_matcher.cc
  network_order.cc
  hierarchy_check.cc
  validator.cc
  grounding_search.cc
  grounding.cc
  linearization.cc
  extract.cc
)
target_link_libraries(ipem_solution PUBLIC ipem_pddl ipem_blackboard)

# The PDDL/HDDL reader: text to a checked blackboard::PlanningTask.
add_library(ipem_pddl STATIC
  diagnostic.cc
  lexer.cc
  sexpr.cc
  syntax.cc
  graph_cycle.cc
  domain_index.cc
  body_reader.cc
  network_reader.cc
  requirements.cc
  domain_reader.cc
  schema_reader.cc
  problem_reader.cc
  reader.cc
)
target_link_libraries(ipem_pddl PUBLIC ipem_blackboard)

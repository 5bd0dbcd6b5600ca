# The PDDL/HDDL reader: text to a checked blackboard::PlanningTask.
add_library(ipem_pddl STATIC
  lexer.cc
  sexpr.cc
  reader.cc
)
target_link_libraries(ipem_pddl PUBLIC ipem_blackboard)

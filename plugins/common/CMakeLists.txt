# What the plugins share, and what the planner calls before planning
# (prepare_hierarchical_task). Static and position-independent, so each
# plugin module carries its own copy.
add_library(ipem_plugins_common STATIC
  literal_match.cc
  method_preconditions.cc
)
target_link_libraries(ipem_plugins_common PUBLIC ipem_blackboard)

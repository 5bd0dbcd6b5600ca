# The plan-elaboration knowledge sources of paper section 3.2, one plugin
# each (a module in lib/ipem/plugins and a static library for unit tests),
# and the small library they and the planner share.
add_subdirectory(common)
add_subdirectory(reduce)
add_subdirectory(linearize)
add_subdirectory(expand)
add_subdirectory(ipem_strategy)
add_subdirectory(best_first)

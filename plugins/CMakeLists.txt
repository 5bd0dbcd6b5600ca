# The plan-elaboration knowledge sources of paper section 3.2 and the
# execution and monitoring ones of section 3.3, one plugin each (a module in
# lib/ipem/plugins and a static library for unit tests), the strategies, and
# the small library they and the planner share.
add_subdirectory(common)
add_subdirectory(heuristics)
add_subdirectory(guides)
add_subdirectory(reduce)
add_subdirectory(linearize)
add_subdirectory(expand)
add_subdirectory(excise_range)
add_subdirectory(execute)
add_subdirectory(excise_timed_out)
add_subdirectory(extend_range)
add_subdirectory(excise_redundant)
add_subdirectory(retract_range)
add_subdirectory(ipem_strategy)
add_subdirectory(best_first)
add_subdirectory(builtin)

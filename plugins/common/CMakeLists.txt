# What the plugins share, and what the planner calls before planning
# (prepare_hierarchical_task). Static and position-independent, so each
# plugin module carries its own copy.
add_library(ipem_plugins_common STATIC
  flaw_classes.cc
  literal_match.cc
  method_preconditions.cc
  grounding.cc
  forward_search.cc
  ground_search.cc
  ff_heuristic.cc
  invariants.cc
  landmarks.cc
  landmark_count.cc
  ground_task.cc
  search_space.cc
  htn_search.cc
  per_task_cache.cc
  relaxed_costs.cc
  relaxed_estimate.cc
  relaxed_plan.cc
  task_costs.cc
  task_effects.cc
  step_excision.cc
  threats.cc
  heuristics.cc
)
# ipem_plugin_api: step_excision.cc defines a KnowledgeSource.
target_link_libraries(ipem_plugins_common PUBLIC ipem_blackboard ipem_plugin_api)

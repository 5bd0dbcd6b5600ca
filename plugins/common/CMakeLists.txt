# What several knowledge sources and strategies share. Static and position-independent, so each
# plugin module carries its own copy.
add_library(ipem_plugins_common STATIC
  builtin_flaws.cc
  literal_match.cc
  grounding.cc
  per_task_cache.cc
  task_effects.cc
  step_excision.cc
  threats.cc
)
# ipem_plugin_api: step_excision.cc defines a KnowledgeSource.
target_link_libraries(ipem_plugins_common PUBLIC ipem_blackboard ipem_plugin_api)

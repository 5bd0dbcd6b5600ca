# The built-in plugins linked statically (builtin_plugins.h), for the
# programs that do not load modules.
add_library(ipem_builtin_plugins STATIC builtin_plugins.cc)
target_link_libraries(ipem_builtin_plugins
  PUBLIC ipem_knowledge_sources
  PRIVATE ipem_options
    ipem_plugin_reduce_static ipem_plugin_linearize_static ipem_plugin_expand_static
    ipem_plugin_excise_range_static ipem_plugin_execute_static
    ipem_plugin_excise_timed_out_static ipem_plugin_extend_range_static
    ipem_plugin_excise_redundant_static ipem_plugin_retract_range_static
    ipem_plugin_best_first_static
    ipem_plugin_ipem_strategy_static)
target_include_directories(ipem_builtin_plugins PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)

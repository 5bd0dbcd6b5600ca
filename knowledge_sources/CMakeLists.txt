# The plugin system. Two libraries: what a plugin links (the interfaces and
# options, nothing of the host) and the host's side (registry, loader, guard).
add_library(ipem_plugin_api STATIC
  options.cc
  knowledge_source.cc
  strategy.cc
  plugin_api.cc
)
target_link_libraries(ipem_plugin_api PUBLIC ipem_blackboard Boost::boost)

add_library(ipem_knowledge_sources STATIC
  registry.cc
  loader.cc
  guard.cc
)
target_link_libraries(ipem_knowledge_sources PUBLIC ipem_plugin_api ${CMAKE_DL_LIBS})
target_compile_definitions(ipem_knowledge_sources PRIVATE
  IPEM_BUILD_PLUGIN_DIR="${IPEM_PLUGIN_OUTPUT_DIR}"
  IPEM_PLUGIN_SUFFIX="${CMAKE_SHARED_MODULE_SUFFIX}")

# The plugin system. Two libraries: what a plugin links (the interfaces and
# options, nothing of the host) and the host's side (registry, loader, guard).
add_library(ipem_plugin_api STATIC
  options.cc
  flaw_classes.cc
  knowledge_source.cc
  strategy.cc
  plugin_api.cc
)
target_link_libraries(ipem_plugin_api PUBLIC ipem_blackboard Boost::boost)

# What a plugin links, in the tree and in the installed SDK (as ipem::sdk,
# see cmake/IpemInstall.cmake): the plugin API and, through it, the
# blackboard, their compile definitions and sanitizer flags; installed, also
# the headers under include/ipem.
add_library(ipem_sdk INTERFACE)
target_link_libraries(ipem_sdk INTERFACE ipem_plugin_api)
target_compile_features(ipem_sdk INTERFACE cxx_std_20)
add_library(ipem::sdk ALIAS ipem_sdk)

add_library(ipem_knowledge_sources STATIC
  registry.cc
  loader.cc
  guard.cc
)
target_link_libraries(ipem_knowledge_sources PUBLIC ipem_plugin_api ${CMAKE_DL_LIBS})
target_compile_definitions(ipem_knowledge_sources PRIVATE
  IPEM_BUILD_PLUGIN_DIR="${IPEM_PLUGIN_OUTPUT_DIR}"
  IPEM_PLUGIN_SUFFIX="${CMAKE_SHARED_MODULE_SUFFIX}")

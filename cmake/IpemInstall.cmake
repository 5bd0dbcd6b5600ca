# What `cmake --install BUILD --prefix P` puts into P (docs/plugins.md,
# "Installing the SDK and building a plugin out of tree"):
#   bin/ipem, bin/ipem-sim-world
#   lib/ipem/plugins/*.so                 the built-in plugins (ipem_add_plugin)
#   include/ipem/{blackboard,knowledge_sources}/...
#                                         plugin_api.h and what it includes
#   ${CMAKE_INSTALL_LIBDIR}/libipem_{plugin_api,blackboard}.a
#   ${CMAKE_INSTALL_LIBDIR}/cmake/ipem/   the package: find_package(ipem) gives
#                                         ipem::sdk and ipem_add_plugin
#   share/ipem/examples/                  the domains, scenarios and plugin
#                                         templates (`ipem demo` looks here)
include(CMakePackageConfigHelpers)

set(IPEM_INSTALL_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}/ipem")
set(IPEM_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/ipem")

install(TARGETS ipem ipem-sim-world RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The plugin headers: plugin_api.h and every project header it includes,
# transitively, found by following `#include "..."` lines so that the list
# never goes stale; installed under the same relative paths.
function(ipem_collect_plugin_headers out)
  set(pending "knowledge_sources/plugin_api.h")
  set(found "")
  while(pending)
    list(POP_FRONT pending header)
    if(header IN_LIST found)
      continue()
    endif()
    if(NOT EXISTS "${PROJECT_SOURCE_DIR}/${header}")
      message(FATAL_ERROR "ipem SDK: ${header}, included by a plugin header, does not exist")
    endif()
    list(APPEND found "${header}")
    file(STRINGS "${PROJECT_SOURCE_DIR}/${header}" lines REGEX "^[ \t]*#[ \t]*include[ \t]+\"")
    foreach(line IN LISTS lines)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]+\"([^\"]+)\".*" "\\1" included "${line}")
      list(APPEND pending "${included}")
    endforeach()
  endwhile()
  list(SORT found)
  set(${out} "${found}" PARENT_SCOPE)
endfunction()

ipem_collect_plugin_headers(IPEM_PLUGIN_HEADERS)
foreach(header IN LISTS IPEM_PLUGIN_HEADERS)
  # Re-run the scan when a header's includes change.
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/${header}")
  get_filename_component(folder "${header}" DIRECTORY)
  install(FILES "${header}" DESTINATION "${IPEM_INSTALL_INCLUDEDIR}/${folder}")
endforeach()

# The exported targets: ipem::sdk links ipem::plugin_api, which links
# ipem::blackboard and ipem::options (BOOST_DLL_USE_STD_FS, the sanitizer
# flags of this build) and Boost::boost, which ipemConfig.cmake finds.
target_include_directories(ipem_sdk INTERFACE $<INSTALL_INTERFACE:${IPEM_INSTALL_INCLUDEDIR}>)
set_target_properties(ipem_sdk PROPERTIES EXPORT_NAME sdk)
set_target_properties(ipem_plugin_api PROPERTIES EXPORT_NAME plugin_api)
set_target_properties(ipem_blackboard PROPERTIES EXPORT_NAME blackboard)
set_target_properties(ipem_options PROPERTIES EXPORT_NAME options)
install(TARGETS ipem_sdk ipem_plugin_api ipem_blackboard ipem_options
        EXPORT ipemTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT ipemTargets NAMESPACE ipem:: DESTINATION ${IPEM_INSTALL_CMAKEDIR})

configure_package_config_file(cmake/ipemConfig.cmake.in
  "${PROJECT_BINARY_DIR}/cmake/ipemConfig.cmake"
  INSTALL_DESTINATION ${IPEM_INSTALL_CMAKEDIR})
# The package version (PROJECT_VERSION) is not the plugin API version (see
# docs/plugins.md); before 1.0 a minor release may change the SDK.
write_basic_package_version_file("${PROJECT_BINARY_DIR}/cmake/ipemConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/cmake/ipemConfig.cmake"
              "${PROJECT_BINARY_DIR}/cmake/ipemConfigVersion.cmake"
              "${PROJECT_SOURCE_DIR}/cmake/IpemPlugin.cmake"
        DESTINATION ${IPEM_INSTALL_CMAKEDIR})

# The in-tree examples (effectors/) build only with the project, not from here.
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ipem/examples
        PATTERN "effectors" EXCLUDE REGEX "/examples/CMakeLists\\.txt$" EXCLUDE)

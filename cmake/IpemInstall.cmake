# What `cmake --install BUILD --prefix P` puts into P (docs/plugins.md,
# "Installing the SDK and building a plugin out of tree"):
#   bin/ipem, bin/ipem-sim-world
#   lib/ipem/plugins/*.so                 the built-in plugins (ipem_add_plugin)
#   include/ipem/{blackboard,knowledge_sources,conformance}/...
#                                         plugin_api.h, the PDDL reader's
#                                         reader.h, the conformance kit's
#                                         headers, and what they include
#   ${CMAKE_INSTALL_LIBDIR}/libipem_{plugin_api,blackboard,pddl}.a
#   ${CMAKE_INSTALL_LIBDIR}/libipem_conformance{,_gtest}.a and the static
#                                         libraries the kit links privately
#   ${CMAKE_INSTALL_LIBDIR}/cmake/ipem/   the package: find_package(ipem) gives
#                                         ipem::sdk, ipem::pddl,
#                                         ipem::conformance[_gtest] and
#                                         ipem_add_plugin
#   share/ipem/examples/                  the domains, scenarios and plugin
#                                         templates (`ipem demo` looks here)
include(CMakePackageConfigHelpers)

set(IPEM_INSTALL_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}/ipem")
set(IPEM_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/ipem")

install(TARGETS ipem ipem-sim-world RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The installed headers: the given ones (paths relative to the source tree)
# and every project header they include, transitively, found by following
# `#include "..."` lines so that the list never goes stale; installed under
# the same relative paths.
function(ipem_collect_headers out)
  set(pending ${ARGN})
  set(found "")
  while(pending)
    list(POP_FRONT pending header)
    if(header IN_LIST found)
      continue()
    endif()
    if(NOT EXISTS "${PROJECT_SOURCE_DIR}/${header}")
      message(FATAL_ERROR "ipem SDK: ${header}, included by an installed header, does not exist")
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

# Those of ipem::sdk (plugin_api.h), ipem::pddl (reader.h) and the
# conformance kit (every conformance/*.h; gtest.h only with its library).
file(GLOB IPEM_CONFORMANCE_HEADERS RELATIVE "${PROJECT_SOURCE_DIR}" CONFIGURE_DEPENDS
     "${PROJECT_SOURCE_DIR}/conformance/*.h")
if(NOT TARGET ipem_conformance_gtest)
  list(REMOVE_ITEM IPEM_CONFORMANCE_HEADERS "conformance/gtest.h")
endif()
ipem_collect_headers(IPEM_INSTALLED_HEADERS
  "knowledge_sources/plugin_api.h" "pddl/reader.h" ${IPEM_CONFORMANCE_HEADERS})
foreach(header IN LISTS IPEM_INSTALLED_HEADERS)
  # Re-run the scan when a header's includes change.
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/${header}")
  get_filename_component(folder "${header}" DIRECTORY)
  install(FILES "${header}" DESTINATION "${IPEM_INSTALL_INCLUDEDIR}/${folder}")
endforeach()

# The project's targets that `target` links, directly or not, itself
# included, leaving out those in EXCLUDE (and what only they link). A
# static library's PRIVATE dependencies are linked by whoever links it
# ($<LINK_ONLY:...> in its export), so an exported one needs them exported
# too; followed from LINK_LIBRARIES, like the headers, so that the list
# never goes stale.
function(ipem_collect_link_targets out target)
  cmake_parse_arguments(ARG "" "" "EXCLUDE" ${ARGN})
  set(pending ${target})
  set(found "")
  while(pending)
    list(POP_FRONT pending current)
    if(NOT TARGET "${current}")  # a system library (dl) or a generator expression
      continue()
    endif()
    get_target_property(aliased ${current} ALIASED_TARGET)
    if(aliased)
      set(current ${aliased})
    endif()
    get_target_property(imported ${current} IMPORTED)
    if(imported OR current IN_LIST found OR current IN_LIST ARG_EXCLUDE)
      continue()
    endif()
    list(APPEND found ${current})
    get_target_property(type ${current} TYPE)
    if(type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(links ${current} INTERFACE_LINK_LIBRARIES)
    else()
      get_target_property(links ${current} LINK_LIBRARIES)
    endif()
    if(links)
      list(APPEND pending ${links})
    endif()
  endwhile()
  set(${out} "${found}" PARENT_SCOPE)
endfunction()

# The exported targets, ipem_X as ipem::X, in three export sets, because
# each needs other packages in the user's project (ipemConfig.cmake finds
# them and loads the sets whose packages it found):
#   ipemTargets                   ipem::sdk (ipem::plugin_api, which links
#                                 ipem::blackboard and ipem::options:
#                                 BOOST_DLL_USE_STD_FS, the sanitizer flags
#                                 of this build) and ipem::pddl, the reader;
#                                 Boost::boost only;
#   ipemConformanceTargets        ipem::conformance and the static libraries
#                                 it links (scheduler, knowledge_sources,
#                                 plugins_common, the built-in plugins'
#                                 plugin_<name>_static); TBB and spdlog;
#   ipemConformanceGTestTargets   ipem::conformance_gtest, only when
#                                 GoogleTest was found here; GTest.
set(IPEM_SDK_TARGETS ipem_sdk ipem_plugin_api ipem_blackboard ipem_options ipem_pddl)
ipem_collect_link_targets(IPEM_CONFORMANCE_TARGETS ipem_conformance EXCLUDE ${IPEM_SDK_TARGETS})
foreach(target IN LISTS IPEM_SDK_TARGETS IPEM_CONFORMANCE_TARGETS ITEMS ipem_conformance_gtest)
  if(TARGET ${target})
    string(REGEX REPLACE "^ipem_" "" export_name ${target})
    set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
  endif()
endforeach()
# The targets whose headers a user includes: the headers, and C++20 (the
# tree sets CMAKE_CXX_STANDARD, a user's project may not).
foreach(target ipem_sdk ipem_pddl ipem_conformance)
  target_include_directories(${target} INTERFACE $<INSTALL_INTERFACE:${IPEM_INSTALL_INCLUDEDIR}>)
  target_compile_features(${target} INTERFACE cxx_std_20)
endforeach()

install(TARGETS ${IPEM_SDK_TARGETS} EXPORT ipemTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT ipemTargets NAMESPACE ipem:: DESTINATION ${IPEM_INSTALL_CMAKEDIR})
install(TARGETS ${IPEM_CONFORMANCE_TARGETS} EXPORT ipemConformanceTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT ipemConformanceTargets NAMESPACE ipem:: DESTINATION ${IPEM_INSTALL_CMAKEDIR})
if(TARGET ipem_conformance_gtest)
  set(IPEM_HAS_CONFORMANCE_GTEST TRUE)
  install(TARGETS ipem_conformance_gtest EXPORT ipemConformanceGTestTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT ipemConformanceGTestTargets NAMESPACE ipem:: DESTINATION ${IPEM_INSTALL_CMAKEDIR})
else()
  set(IPEM_HAS_CONFORMANCE_GTEST FALSE)
endif()

# Where the installed kit reads the project's tasks; ipemConfig.cmake makes
# it absolute from the prefix it is found in (see there).
set(IPEM_INSTALL_DOMAINSDIR "${CMAKE_INSTALL_DATADIR}/ipem/examples/domains")
configure_package_config_file(cmake/ipemConfig.cmake.in
  "${PROJECT_BINARY_DIR}/cmake/ipemConfig.cmake"
  INSTALL_DESTINATION ${IPEM_INSTALL_CMAKEDIR}
  PATH_VARS IPEM_INSTALL_DOMAINSDIR)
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

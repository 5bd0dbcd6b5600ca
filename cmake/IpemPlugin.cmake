# ipem_add_plugin(NAME SOURCES src... [LIBS lib...] [OUTPUT_DIRECTORY dir])
#
# Builds one ipem plugin twice (see docs/plugins.md):
#   ipem_plugin_<NAME>         MODULE NAME<suffix>, hidden visibility, linked
#                              with the plugin API; it exports only the C entry
#                              point ipem_plugin_info. Written to
#                              ${IPEM_PLUGIN_OUTPUT_DIR} (the build folder the
#                              loader searches first) unless OUTPUT_DIRECTORY
#                              is given, and installed to lib/ipem/plugins only
#                              in that default case.
#   ipem_plugin_<NAME>_static  STATIC, compiled with IPEM_PLUGIN_STATIC, for
#                              unit tests: IPEM_PLUGIN defines
#                              ipem_plugin_info_<NAME>() there instead of the C
#                              entry point; declare it with
#                              IPEM_DECLARE_STATIC_PLUGIN(NAME) and pass its
#                              result to Registry::register_static.
# NAME must be a C identifier, since it becomes part of a function name.
#
# One file for both uses: the ipem tree includes it from its top-level
# CMakeLists.txt, and the installed SDK's ipemConfig.cmake includes its
# installed copy, so a plugin built out of tree (find_package(ipem)) gets
# exactly the flags of a built-in one. Both link the plugin API through
# ipem::sdk: an ALIAS of ipem_sdk in the tree, the imported target in an
# installed SDK. Relative paths below are relative to the project that calls
# ipem_add_plugin (ipem itself, or the plugin author's project).

# Must match kPluginApiVersion in knowledge_sources/plugin_api.h (checked by a
# static_assert in every plugin). The only place CMake holds the number; the
# installed SDK reads it from this same file.
set(IPEM_PLUGIN_API_VERSION 7)
set(IPEM_PLUGIN_OUTPUT_DIR "${PROJECT_BINARY_DIR}/lib/ipem/plugins")
# Not ${CMAKE_INSTALL_LIBDIR}: the loader looks in <exe dir>/../lib/ipem/plugins
# whatever the platform's library folder is called.
set(IPEM_PLUGIN_INSTALL_DIR "lib/ipem/plugins")

function(ipem_add_plugin name)
  cmake_parse_arguments(ARG "" "OUTPUT_DIRECTORY" "SOURCES;LIBS" ${ARGN})
  if(NOT name MATCHES "^[A-Za-z_][A-Za-z0-9_]*$")
    message(FATAL_ERROR "ipem_add_plugin: '${name}' is not a C identifier")
  endif()
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "ipem_add_plugin(${name}): no SOURCES")
  endif()
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "ipem_add_plugin(${name}): unknown arguments ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  set(output_dir "${IPEM_PLUGIN_OUTPUT_DIR}")
  if(ARG_OUTPUT_DIRECTORY)
    set(output_dir "${ARG_OUTPUT_DIRECTORY}")
  endif()

  set(module ipem_plugin_${name})
  add_library(${module} MODULE ${ARG_SOURCES})
  target_link_libraries(${module} PRIVATE ipem::sdk ${ARG_LIBS})
  target_compile_definitions(${module} PRIVATE
    IPEM_PLUGIN_ID=${name} IPEM_PLUGIN_API_VERSION=${IPEM_PLUGIN_API_VERSION})
  set_target_properties(${module} PROPERTIES
    PREFIX ""
    OUTPUT_NAME ${name}
    SUFFIX "${CMAKE_SHARED_MODULE_SUFFIX}"
    # $<1:...> keeps multi-config generators from appending a config folder.
    LIBRARY_OUTPUT_DIRECTORY "$<1:${output_dir}>"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  # GCC marks some inline variables STB_GNU_UNIQUE, which makes dlclose a
  # no-op; without it a plugin really unloads once nothing of it is alive.
  target_compile_options(${module} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-fno-gnu-unique>)
  if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
    # The static libraries a plugin links (blackboard, API) stay private to it.
    target_link_options(${module} PRIVATE "LINKER:--exclude-libs,ALL")
  endif()
  if(NOT ARG_OUTPUT_DIRECTORY)
    install(TARGETS ${module} LIBRARY DESTINATION ${IPEM_PLUGIN_INSTALL_DIR})
  endif()

  set(archive ipem_plugin_${name}_static)
  add_library(${archive} STATIC ${ARG_SOURCES})
  target_link_libraries(${archive} PUBLIC ipem::sdk ${ARG_LIBS})
  target_compile_definitions(${archive} PRIVATE
    IPEM_PLUGIN_ID=${name} IPEM_PLUGIN_STATIC IPEM_PLUGIN_API_VERSION=${IPEM_PLUGIN_API_VERSION})
endfunction()

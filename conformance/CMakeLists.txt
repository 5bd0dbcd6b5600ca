# The conformance kit (docs/conformance.md): the standard checks of a
# plugin, for `ipem conformance` and for plugins' own test suites. It
# generates its sample plans with the built-in plugins, linked statically.
add_library(ipem_conformance STATIC
  report.cc
  samples.cc
  knowledge_source_checks.cc
  option_settings.cc
  changes.cc
  trigger_checks.cc
  strategy_checks.cc
  strategy_run_checks.cc
  conformance.cc
)
target_link_libraries(ipem_conformance
  PUBLIC ipem_knowledge_sources ipem_blackboard
  PRIVATE ipem_options ipem_scheduler ipem_pddl ipem_plugins_common
    ipem_solution  # the strategy checks extract and validate solutions
    ipem_builtin_plugins)
# Installed (cmake/IpemInstall.cmake), the library and everything above is
# exported as ipem::conformance, with include/ipem instead of the tree.
target_include_directories(ipem_conformance PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
# Where the project's tasks are in the tree. An installed kit reads those of
# its prefix instead, which only its user's build can know (conformance.h,
# set_project_domains_dir).
target_compile_definitions(ipem_conformance PRIVATE IPEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(IPEM_SANITIZE)
  target_compile_definitions(ipem_conformance PRIVATE IPEM_CONFORMANCE_SANITIZED)
endif()

# The GoogleTest side, for a plugin's own test suite: only where GoogleTest
# is found, so that `ipem` itself never needs it.
find_package(GTest QUIET)
if(GTest_FOUND)
  add_library(ipem_conformance_gtest STATIC gtest.cc)
  target_link_libraries(ipem_conformance_gtest PUBLIC ipem_conformance GTest::gtest
    PRIVATE ipem_options)
endif()

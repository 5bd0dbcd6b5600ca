# The conformance kit: the broken plugin fails each check it breaks, every
# built-in plugin passes them all, and `ipem conformance` end to end.
ipem_add_plugin(conformance_broken SOURCES broken_plugin.cc
  OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/broken")

set(builtin_plugins reduce linearize expand excise_range execute excise_timed_out
  extend_range excise_redundant ipem_strategy best_first)
set(builtin_targets)
foreach(p ${builtin_plugins})
  list(APPEND builtin_targets ipem_plugin_${p})
endforeach()

ipem_add_test(conformance_tests
  SOURCES broken_plugin_test.cc builtin_plugins_test.cc conformance_command_test.cc
    option_settings_test.cc
  LIBS ipem_conformance ipem_knowledge_sources)
target_compile_definitions(conformance_tests PRIVATE
  IPEM_BROKEN_PLUGIN="$<TARGET_FILE:ipem_plugin_conformance_broken>"
  IPEM_BUILD_PLUGIN_DIR="${IPEM_PLUGIN_OUTPUT_DIR}"
  IPEM_NOT_A_PLUGIN="${PROJECT_SOURCE_DIR}/tests/knowledge_sources/plugins/bad/not-a-plugin.so")
add_dependencies(conformance_tests ipem ipem_plugin_conformance_broken ${builtin_targets})

# The GoogleTest adapter as a plugin's own suite would use it: one process,
# one test per check (run as one ctest test, since each check test would
# otherwise recompute the plugin's report in a process of its own).
add_executable(conformance_gtest_tests gtest_adapter_test.cc)
target_link_libraries(conformance_gtest_tests PRIVATE ipem_conformance_gtest ipem_conformance
  ipem_options)
target_compile_definitions(conformance_gtest_tests PRIVATE
  IPEM_PLUGIN_FILE="$<TARGET_FILE:ipem_plugin_reduce>")
add_dependencies(conformance_gtest_tests ipem_plugin_reduce)
add_test(NAME conformance_gtest_adapter COMMAND conformance_gtest_tests)
set_tests_properties(conformance_gtest_adapter PROPERTIES ENVIRONMENT "${IPEM_TEST_ENVIRONMENT}")

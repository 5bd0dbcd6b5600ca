add_subdirectory(plugins)

ipem_add_test(knowledge_sources_tests
  SOURCES
    options_test.cc
    registry_test.cc
    loader_test.cc
    guard_test.cc
    count_unexecuted_test.cc
    plugins_command_test.cc
  LIBS ipem_knowledge_sources ipem_pddl ipem_plugin_test_good_static ipem_plugin_test_throwing_static)
target_compile_definitions(knowledge_sources_tests PRIVATE
  IPEM_TEST_PLUGIN_ROOT="${IPEM_TEST_PLUGIN_ROOT}")
# The loader and command tests open the test plugins and run `ipem`.
add_dependencies(knowledge_sources_tests ${IPEM_TEST_PLUGIN_TARGETS} ipem)

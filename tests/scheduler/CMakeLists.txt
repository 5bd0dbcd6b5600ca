ipem_add_test(scheduler_tests
  SOURCES flaw_detector_test.cc scheduler_test.cc
  LIBS ipem_scheduler ipem_pddl ipem_solution ipem_plugin_test_good_static
       ipem_plugin_test_throwing_static ipem_plugin_reduce_static ipem_plugin_linearize_static
       ipem_plugin_expand_static ipem_plugin_ipem_strategy_static ipem_plugin_best_first_static)
target_include_directories(scheduler_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/knowledge_sources)
target_compile_definitions(scheduler_tests PRIVATE
  IPEM_TEST_PLUGIN_ROOT="${PROJECT_BINARY_DIR}/tests/knowledge_sources/plugins")

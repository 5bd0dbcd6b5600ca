ipem_add_test(scheduler_tests
  SOURCES flaw_detector_test.cc scheduler_test.cc extension_choices_test.cc
  LIBS ipem_scheduler ipem_pddl ipem_solution ipem_plugin_test_good_static
       ipem_plugin_test_throwing_static ipem_plugin_reduce_static ipem_plugin_linearize_static
       ipem_plugin_expand_static ipem_plugin_ipem_strategy_static ipem_plugin_best_first_static
       ipem_plugin_extend_range_static ipem_plugin_excise_redundant_static)
target_include_directories(scheduler_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/knowledge_sources)
target_compile_definitions(scheduler_tests PRIVATE
  IPEM_TEST_PLUGIN_ROOT="${PROJECT_BINARY_DIR}/tests/knowledge_sources/plugins")

# execution_conflict_test.cc also runs the template strategy
# (examples/templates/strategy, built in the tree).
ipem_add_test(executive_tests
  SOURCES executive_test.cc commitment_test.cc rebase_test.cc execution_conflict_test.cc
    paper_figures_test.cc guided_repair_test.cc
  LIBS ipem_executive ipem_scenario ipem_builtin_plugins ipem_plugin_fewest_fixes_first_static
       ipem_plugin_reduce_static ipem_plugin_linearize_static
       ipem_plugin_expand_static ipem_plugin_excise_range_static ipem_plugin_execute_static
       ipem_plugin_excise_timed_out_static ipem_plugin_extend_range_static
       ipem_plugin_excise_redundant_static ipem_plugin_ipem_strategy_static
       ipem_plugin_best_first_static)
target_include_directories(executive_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)

# The executive against random simulated worlds, seed by seed: invariants
# after every cycle and determinism. Fewer seeds under sanitizers.
ipem_add_test(executive_property_tests
  SOURCES executive_property_test.cc
  LIBS ipem_executive ipem_scheduler ipem_scenario ipem_sim ipem_pddl ipem_builtin_plugins
       ipem_plugin_reduce_static ipem_plugin_linearize_static ipem_plugin_expand_static
       ipem_plugin_excise_range_static ipem_plugin_extend_range_static
       ipem_plugin_excise_timed_out_static ipem_plugin_excise_redundant_static
       ipem_plugin_execute_static ipem_plugin_ipem_strategy_static ipem_plugin_best_first_static)
if(IPEM_SANITIZE)
  target_compile_definitions(executive_property_tests PRIVATE IPEM_TEST_SANITIZED=1)
endif()

# Detection driven by events: the incremental detector against full
# detections on random walks, and the scheduler's verification mode on the
# suite's planning and execution scenarios.
ipem_add_test(detection_tests
  SOURCES incremental_detector_test.cc verify_detection_test.cc
  LIBS ipem_executive ipem_scheduler ipem_scenario ipem_sim ipem_pddl ipem_builtin_plugins)

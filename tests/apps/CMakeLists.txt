ipem_add_test(cli_tests SOURCES cli_test.cc options_cli_test.cc LIBS)
add_dependencies(cli_tests ipem)  # the tests run the built `ipem`

# `ipem plan` end to end: the real binary with the build's plugins, and the
# test plugins that fail on purpose.
ipem_add_test(plan_cli_tests SOURCES plan_cli_test.cc plan_cli_errors_test.cc plan_cli_goal_test.cc LIBS)
target_compile_definitions(plan_cli_tests PRIVATE
  IPEM_THROWING_PLUGIN="$<TARGET_FILE:ipem_plugin_test_throwing>"
  IPEM_SIZE_LIMIT_PLUGIN="$<TARGET_FILE:ipem_plugin_test_size_limit>")
add_dependencies(plan_cli_tests ipem
  ipem_plugin_reduce ipem_plugin_linearize ipem_plugin_expand
  ipem_plugin_ipem_strategy ipem_plugin_best_first
  ipem_plugin_test_throwing ipem_plugin_test_size_limit)

# `ipem run`, `ipem demo` and `ipem replay` end to end: the real binary
# with every plugin an executive loads.
# run_world_failure_test.cc drives the test world that breaks the protocol
# on purpose (tests/sim/misbehaving_world.cc).
ipem_add_test(run_cli_tests SOURCES run_cli_test.cc run_cli_errors_test.cc domain_name_cli_test.cc
  run_world_failure_test.cc
  LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(run_cli_tests PRIVATE
  IPEM_THROWING_PLUGIN="$<TARGET_FILE:ipem_plugin_test_throwing>"
  IPEM_SIM_WORLD="$<TARGET_FILE:ipem-sim-world>"
  IPEM_MISBEHAVING_WORLD="$<TARGET_FILE:ipem-test-misbehaving-world>")
add_dependencies(run_cli_tests ipem ipem_plugin_test_throwing ipem-sim-world
  ipem-test-misbehaving-world
  ipem_plugin_reduce ipem_plugin_linearize ipem_plugin_expand
  ipem_plugin_ipem_strategy ipem_plugin_best_first
  ipem_plugin_excise_range ipem_plugin_extend_range ipem_plugin_excise_timed_out
  ipem_plugin_excise_redundant ipem_plugin_execute)

# The examples built with the project (examples/), run as a user would.
ipem_add_test(example_tests SOURCES examples_test.cc bind_variable_test.cc
  LIBS ipem_plugin_bind_variable_static ipem_pddl)
target_compile_definitions(example_tests PRIVATE
  IPEM_TOY_ARM="$<TARGET_FILE:ipem-example-toy-arm>"
  IPEM_BIND_VARIABLE_PLUGIN="$<TARGET_FILE:ipem_plugin_bind_variable>"
  IPEM_FEWEST_FIXES_FIRST_PLUGIN="$<TARGET_FILE:ipem_plugin_fewest_fixes_first>")
add_dependencies(example_tests ipem ipem-example-toy-arm ipem_plugin_bind_variable
  ipem_plugin_fewest_fixes_first
  ipem_plugin_reduce ipem_plugin_linearize ipem_plugin_expand
  ipem_plugin_ipem_strategy ipem_plugin_best_first
  ipem_plugin_excise_range ipem_plugin_extend_range ipem_plugin_excise_timed_out
  ipem_plugin_excise_redundant ipem_plugin_execute)

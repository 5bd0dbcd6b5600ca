ipem_add_test(sim_tests
  SOURCES world_test.cc simulator_test.cc failure_test.cc events_test.cc
  LIBS ipem_sim ipem_pddl)
# Scenario files (sim/scenario.h): their own target, so the simulator core's
# tests do not link the scenario reader.
ipem_add_test(scenario_tests
  SOURCES scenario_test.cc scenario_errors_test.cc scenario_values_test.cc
          scenario_examples_test.cc
  LIBS ipem_scenario)

# The process effector against the reference world (ipem-sim-world) and a
# test-only world that breaks the protocol on purpose.
add_executable(ipem-test-misbehaving-world misbehaving_world.cc)
target_link_libraries(ipem-test-misbehaving-world PRIVATE ipem_sim_world ipem_pddl ipem_options)
ipem_add_test(sim_process_tests
  SOURCES process_effector_test.cc process_effector_failure_test.cc process_effector_babble_test.cc
  LIBS ipem_sim_process ipem_pddl)
target_compile_definitions(sim_process_tests PRIVATE
  IPEM_SIM_WORLD="$<TARGET_FILE:ipem-sim-world>"
  IPEM_MISBEHAVING_WORLD="$<TARGET_FILE:ipem-test-misbehaving-world>")
add_dependencies(sim_process_tests ipem-sim-world ipem-test-misbehaving-world)

ipem_add_test(sim_tests
  SOURCES world_test.cc simulator_test.cc failure_test.cc events_test.cc
  LIBS ipem_sim ipem_pddl)

ipem_add_test(pddl_tests
  SOURCES reader_test.cc
  LIBS ipem_pddl)

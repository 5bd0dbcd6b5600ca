ipem_add_test(pddl_tests
  SOURCES
    lexer_sexpr_test.cc
    domain_reader_test.cc
    hierarchy_reader_test.cc
    problem_reader_test.cc
    error_cases_test.cc
    goal_exists_test.cc
    refusal_test.cc
    robustness_test.cc
    lenient_reading_test.cc
    benchmarks_test.cc
  LIBS ipem_pddl)

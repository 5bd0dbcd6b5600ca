ipem_add_test(solution_tests
  SOURCES
    plan_reader_test.cc
    htn_plan_reader_test.cc
    plan_writer_test.cc
    validator_test.cc
    goal_variables_validator_test.cc
    hierarchy_validator_test.cc
    grounding_test.cc
    grounding_search_test.cc
    closed_world_extraction_test.cc
    extract_test.cc
    benchmarks_test.cc
    validate_cli_test.cc
    verifier_rules_test.cc
  LIBS ipem_solution)
add_dependencies(solution_tests ipem)  # the CLI tests run the built `ipem`

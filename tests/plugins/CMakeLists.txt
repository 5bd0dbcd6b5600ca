ipem_add_test(plugins_tests
  SOURCES
    reduce_test.cc
    closed_world_test.cc
    reachability_test.cc
    relaxed_costs_test.cc
    relaxed_plan_test.cc
    task_costs_test.cc
    heuristics_test.cc
    landmarks_test.cc
    forward_search_test.cc
    htn_search_test.cc
    plan_guide_test.cc
    goal_variables_guide_test.cc
    linearize_test.cc
    expand_test.cc
    solve_test.cc
    extract_test.cc
    excise_range_test.cc
    execute_test.cc
    excise_timed_out_test.cc
    extend_range_test.cc
    extend_range_choices_test.cc
    excise_redundant_test.cc
    retract_range_test.cc
    plan_adaptation_test.cc
    modules_test.cc
  LIBS
    ipem_plugin_reduce_static ipem_plugin_linearize_static ipem_plugin_expand_static
    ipem_plugin_best_first_static
    ipem_plugin_excise_range_static ipem_plugin_execute_static ipem_plugin_excise_timed_out_static
    ipem_plugin_extend_range_static ipem_plugin_excise_redundant_static
    ipem_plugin_retract_range_static
    ipem_knowledge_sources ipem_pddl ipem_solution)
# modules_test.cc loads the real knowledge-source modules.
add_dependencies(plugins_tests ipem_plugin_reduce ipem_plugin_linearize ipem_plugin_expand
  ipem_plugin_excise_range ipem_plugin_execute ipem_plugin_excise_timed_out
  ipem_plugin_extend_range ipem_plugin_excise_redundant)

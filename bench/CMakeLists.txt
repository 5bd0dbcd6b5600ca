# Benchmarks (Google Benchmark). Never run by the test suite.
# blackboard_bench: the constraint stores (blackboard_bench.cc) and flaw
# detection, full against incremental (detection_bench.cc, on the plans of
# detection_plans.cc), with the built-in knowledge sources linked statically.
add_executable(blackboard_bench blackboard_bench.cc detection_bench.cc detection_plans.cc)
target_link_libraries(blackboard_bench PRIVATE ipem_blackboard ipem_scheduler ipem_pddl
  ipem_builtin_plugins benchmark::benchmark)
target_compile_definitions(blackboard_bench PRIVATE IPEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Repair latency: the executive's repair after a world event against
# planning again from scratch on the changed state (docs/performance.md,
# "Repair latency"). The real knowledge sources and strategies are linked
# statically, as the scheduler tests do: apps::assemble, which loads the
# modules, lives in the ipem executable's sources, not in a library.
add_executable(repair_latency
  repair_latency.cc repair_phases.cc repair_events.cc repair_report.cc
  problem_family.cc blocks_problems.cc logistics_problems.cc depot_problems.cc)
target_link_libraries(repair_latency PRIVATE
  ipem_executive ipem_scheduler ipem_sim ipem_pddl ipem_plugins_guides ipem_plugins_common
  ipem_builtin_plugins)
target_compile_definitions(repair_latency PRIVATE IPEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Benchmarks (Google Benchmark). Never run by the test suite.
add_executable(blackboard_bench blackboard_bench.cc)
target_link_libraries(blackboard_bench PRIVATE ipem_blackboard benchmark::benchmark)

# Repair latency: the executive's repair after a world event against
# planning again from scratch on the changed state (docs/performance.md,
# "Repair latency"). The real knowledge sources and strategies are linked
# statically, as the scheduler tests do: apps::assemble, which loads the
# modules, lives in the ipem executable's sources, not in a library.
add_executable(repair_latency
  repair_latency.cc repair_phases.cc repair_events.cc repair_report.cc
  problem_family.cc blocks_problems.cc logistics_problems.cc depot_problems.cc)
target_link_libraries(repair_latency PRIVATE
  ipem_executive ipem_scheduler ipem_sim ipem_pddl ipem_plugins_common
  ipem_builtin_plugins)
target_compile_definitions(repair_latency PRIVATE IPEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

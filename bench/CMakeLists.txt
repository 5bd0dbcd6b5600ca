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

# What repair_latency says of a bad --profile-control: the reason and the
# value or path, exit 2 for a malformed value, 1 for a path that is no FIFO.
add_test(NAME RepairLatencyOptions.AProfileControlWithoutTwoFifosIsRefused
  COMMAND bash -c "\"$0\" --profile-control nocomma > \"$1/pc1.out\" 2>&1; rc=$?; grep -q \"wants CONTROL,ACK (two FIFOs), not 'nocomma'\" \"$1/pc1.out\" && [ $rc -eq 2 ]"
  $<TARGET_FILE:repair_latency> ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME RepairLatencyOptions.AProfileControlThatIsNoFifoIsNamed
  COMMAND bash -c "touch \"$1/pc.txt\"; \"$0\" --profile-control \"$1/pc.txt,$1/pc.txt\" > \"$1/pc2.out\" 2>&1; rc=$?; grep -q \"control FIFO '$1/pc.txt' is not a FIFO\" \"$1/pc2.out\" && [ $rc -eq 1 ]"
  $<TARGET_FILE:repair_latency> ${CMAKE_CURRENT_BINARY_DIR})

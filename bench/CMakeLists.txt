# Benchmarks (Google Benchmark). Never run by the test suite.
add_executable(blackboard_bench blackboard_bench.cc)
target_link_libraries(blackboard_bench PRIVATE ipem_blackboard benchmark::benchmark)

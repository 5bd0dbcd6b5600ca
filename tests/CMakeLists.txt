# Every scheduler run of the suite (scheduler, executive, conformance kit,
# and the `ipem` processes the CLI tests start, which inherit it) compares
# its incremental detection with a full one on every cycle and fails on a
# difference (SchedulerOptions::verify_detection).
set(IPEM_TEST_ENVIRONMENT "IPEM_VERIFY_DETECTION=1")

# One GoogleTest executable per component, mirroring the source tree.
function(ipem_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} ipem_options GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    IPEM_SOURCE_DIR="${IPEM_SOURCE_DIR}"
    IPEM_SHARED_BENCHMARKS="${IPEM_SHARED_BENCHMARKS}"
    IPEM_BINARY="$<TARGET_FILE:ipem>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${IPEM_TEST_ENVIRONMENT}")
endfunction()

add_subdirectory(blackboard)
add_subdirectory(pddl)
add_subdirectory(knowledge_sources)
add_subdirectory(apps)
add_subdirectory(plugins)
add_subdirectory(scheduler)
add_subdirectory(sim)
add_subdirectory(solution)
add_subdirectory(sdk)
add_subdirectory(conformance)

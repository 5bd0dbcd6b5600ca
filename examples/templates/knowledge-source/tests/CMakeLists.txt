# twin_steps_tests, one GoogleTest program: the plugin's unit tests, on the
# static library ipem_add_plugin builds, and the conformance kit's checks on
# the module ipem loads (its path compiled in as TWIN_STEPS_MODULE). Run as
# two ctest tests by GoogleTest filter; not gtest_discover_tests, which would
# start a process, and redo the kit's checks, per test.
add_executable(twin_steps_tests twin_steps_test.cc)
target_link_libraries(twin_steps_tests PRIVATE
  ipem_plugin_twin_steps_static ipem::pddl ipem::conformance_gtest)
target_include_directories(twin_steps_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(twin_steps_tests PRIVATE
  TWIN_STEPS_MODULE="$<TARGET_FILE:ipem_plugin_twin_steps>")
target_compile_options(twin_steps_tests PRIVATE -Wall -Wextra)
add_dependencies(twin_steps_tests ipem_plugin_twin_steps)  # the module the kit loads

add_test(NAME twin_steps.unit COMMAND twin_steps_tests --gtest_filter=-Conformance_*)
add_test(NAME twin_steps.conformance COMMAND twin_steps_tests --gtest_filter=Conformance_*)

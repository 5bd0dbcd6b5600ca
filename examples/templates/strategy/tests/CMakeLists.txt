# fewest_fixes_first_tests, one GoogleTest program: the plugin's unit tests,
# on the static library ipem_add_plugin builds, and the conformance kit's
# checks on the module ipem loads (its path compiled in as
# FEWEST_FIXES_FIRST_MODULE). Run as two ctest tests by GoogleTest filter;
# not gtest_discover_tests, which would start a process, and redo the kit's
# checks, per test.
add_executable(fewest_fixes_first_tests fewest_fixes_first_test.cc)
target_link_libraries(fewest_fixes_first_tests PRIVATE
  ipem_plugin_fewest_fixes_first_static ipem::pddl ipem::conformance_gtest)
target_include_directories(fewest_fixes_first_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(fewest_fixes_first_tests PRIVATE
  FEWEST_FIXES_FIRST_MODULE="$<TARGET_FILE:ipem_plugin_fewest_fixes_first>")
target_compile_options(fewest_fixes_first_tests PRIVATE -Wall -Wextra)
add_dependencies(fewest_fixes_first_tests ipem_plugin_fewest_fixes_first)  # the module the kit loads

add_test(NAME fewest_fixes_first.unit
  COMMAND fewest_fixes_first_tests --gtest_filter=-Conformance_*)
add_test(NAME fewest_fixes_first.conformance
  COMMAND fewest_fixes_first_tests --gtest_filter=Conformance_*)

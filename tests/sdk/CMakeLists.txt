# The installed SDK end to end (docs/plugins.md, "Installing the SDK and
# building a plugin out of tree"): install this build to a temporary prefix,
# build the two plugin templates of examples/templates against it, install
# them there and plan with them. Everything it writes is under
# ${CMAKE_CURRENT_BINARY_DIR}/work. It compiles two small projects, so it
# runs alone (RUN_SERIAL) rather than competing with timed tests for the cores.
set(sdk_args
  -DIPEM_BINARY_DIR=${PROJECT_BINARY_DIR}
  -DIPEM_SOURCE_DIR=${PROJECT_SOURCE_DIR}
  -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
  -DGENERATOR=${CMAKE_GENERATOR}
  -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
  -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
  -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
  -DBOOST_DIR=${Boost_DIR}
  -DCTEST_COMMAND=${CMAKE_CTEST_COMMAND})
add_test(NAME sdk.install_and_build_templates
  COMMAND ${CMAKE_COMMAND} ${sdk_args} -P ${CMAKE_CURRENT_SOURCE_DIR}/sdk_test.cmake)
set_tests_properties(sdk.install_and_build_templates PROPERTIES
  LABELS sdk RUN_SERIAL TRUE TIMEOUT 600 ENVIRONMENT "${IPEM_TEST_ENVIRONMENT}")

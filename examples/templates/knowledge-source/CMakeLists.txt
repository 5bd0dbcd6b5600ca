# A knowledge source plugin for ipem, built out of tree against the installed
# SDK. See README.md.
cmake_minimum_required(VERSION 3.25)
project(ipem_twin_steps VERSION 1.0 LANGUAGES CXX)

# The SDK of the ipem this plugin will be loaded into: CMAKE_PREFIX_PATH (or
# ipem_DIR) names its prefix. ipem::sdk brings C++20, the headers, the
# libraries and ipem's compile flags; IPEM_PLUGIN_API_VERSION is its API.
find_package(ipem 0.1 REQUIRED)
message(STATUS "ipem ${ipem_VERSION}, plugin API version ${IPEM_PLUGIN_API_VERSION}")

# Builds the module twin_steps.so (installed to lib/ipem/plugins under
# CMAKE_INSTALL_PREFIX) and the static library ipem_plugin_twin_steps_static
# for unit tests.
ipem_add_plugin(twin_steps SOURCES twin_steps_plugin.cc twin_steps.cc)
foreach(target ipem_plugin_twin_steps ipem_plugin_twin_steps_static)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
endforeach()

# The plugin's tests (tests/): unit tests of the static library and the
# conformance kit's checks on the module; `ctest --test-dir build` runs them.
# include(CTest) gives the option BUILD_TESTING (ON by default). They need
# GoogleTest and an ipem built with it, whose package then has
# ipem::conformance_gtest (and ipem::pddl, the reader the unit tests use).
include(CTest)
if(BUILD_TESTING)
  find_package(GTest)
  if(GTest_FOUND AND TARGET ipem::conformance_gtest)
    add_subdirectory(tests)
  else()
    message(STATUS "twin-steps: no tests, they need GoogleTest and ipem::conformance_gtest")
  endif()
endif()

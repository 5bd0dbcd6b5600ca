cmake_minimum_required(VERSION 3.25)
project(ipem VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Integrated planning, execution and monitoring")
include(GNUInstallDirs)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # plugins link the static libraries
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()
# -O2 rather than CMake's -O3: GCC 12 at -O3 reports false -Wrestrict
# warnings inside libstdc++'s string concatenation (GCC bug 105329), and -O3
# buys this code nothing measurable.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Release flags" FORCE)

option(IPEM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(IPEM_BUILD_BENCH "Build the Google Benchmark harness" ON)
option(IPEM_WERROR "Treat warnings as errors" OFF)
set(IPEM_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")

set(IPEM_BOOST_MINIMUM 1.74)  # also what the installed SDK asks for
# Graph and DLL are header-only here; Program_options (the `ipem` command
# line) is the one compiled library, and only the command links it.
find_package(Boost ${IPEM_BOOST_MINIMUM} REQUIRED COMPONENTS program_options)
find_package(TBB REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)  # line-JSON traces and the process effector

# Warnings and sanitizers for the project's own targets only. The installed
# SDK exports this target too (cmake/IpemInstall.cmake): what is wrapped in
# $<BUILD_INTERFACE:...> (warnings, the source tree) stays here; the
# definitions and sanitizer flags go with it, so that a plugin built out of
# tree matches the libraries it links.
add_library(ipem_options INTERFACE)
target_compile_options(ipem_options INTERFACE $<BUILD_INTERFACE:-Wall> $<BUILD_INTERFACE:-Wextra>)
if(IPEM_WERROR)
  target_compile_options(ipem_options INTERFACE $<BUILD_INTERFACE:-Werror>)
endif()
target_compile_definitions(ipem_options INTERFACE BOOST_DLL_USE_STD_FS)
target_include_directories(ipem_options INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
if(IPEM_SANITIZE)
  target_compile_options(ipem_options INTERFACE -fsanitize=${IPEM_SANITIZE}
                         -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(ipem_options INTERFACE -fsanitize=${IPEM_SANITIZE})
  # Sanitizer instrumentation makes GCC's flow analysis report
  # maybe-uninitialized values inside Boost.Graph's headers that are
  # initialized on every path; the release build keeps the warning.
  target_compile_options(ipem_options INTERFACE $<BUILD_INTERFACE:-Wno-maybe-uninitialized>)
endif()

set(IPEM_SOURCE_DIR ${PROJECT_SOURCE_DIR})
set(IPEM_SHARED_BENCHMARKS "${PROJECT_SOURCE_DIR}/../shared/benchmarks"
    CACHE PATH "The IPC problems used by integration tests and bench/")

include(cmake/IpemPlugin.cmake)

add_subdirectory(blackboard)
add_subdirectory(pddl)
add_subdirectory(solution)
add_subdirectory(knowledge_sources)
add_subdirectory(plugins)
add_subdirectory(scheduler)
add_subdirectory(conformance)
add_subdirectory(apps)
add_subdirectory(sim)
add_subdirectory(examples)

# `cmake --install`: the command, the plugins and the plugin SDK
# (find_package(ipem), docs/plugins.md).
include(cmake/IpemInstall.cmake)

if(IPEM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(IPEM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

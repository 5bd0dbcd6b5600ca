# Run by tests/sdk/CMakeLists.txt as `cmake -D... -P sdk_test.cmake`. Steps:
#  1. install IPEM_BINARY_DIR to WORK_DIR/prefix and check the SDK's files;
#  2. ipem_add_plugin refuses a bad name in an out-of-tree project;
#  3. configure and build both templates (the installed copies, under
#     share/ipem/examples/templates) with their tests, with the same
#     compiler, generator and build type; warnings are errors;
#  4. `ctest` in each template's build folder passes: its unit tests and
#     the conformance kit's checks on its module, through the installed
#     ipem::conformance_gtest; and the installed kit reads the project's
#     tasks from this prefix, which is not the one the build was configured
#     with (a probe linking ipem::conformance prints where);
#  5. load the knowledge source from its build folder with --plugins, before
#     anything is installed;
#  6. install both templates into the prefix; `ipem plugins` lists them and
#     `ipem plan` plans with the template strategy and the template knowledge
#     source (also with its option that makes it find flaws);
#  7. the installed `ipem conformance` passes both templates and every
#     plugin in the prefix;
#  8. the worked example of docs/writing-a-plugin.md (bind-variable), built
#     out of tree, makes `ipem run` execute a step it could not, and passes
#     the kit.
foreach(var IPEM_BINARY_DIR IPEM_SOURCE_DIR WORK_DIR GENERATOR CXX_COMPILER)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "sdk_test.cmake: -D${var}=... is required")
  endif()
endforeach()

set(prefix "${WORK_DIR}/prefix")
set(ipem "${prefix}/bin/ipem")
set(blocks "${IPEM_SOURCE_DIR}/examples/domains/blocks")
set(templates "${prefix}/share/ipem/examples/templates")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

# run(<name> [EXPECT_FAILURE] [MATCH regex...] [NO_MATCH regex...] COMMAND ...):
# runs COMMAND with IPEM_PLUGIN_PATH unset; fails the test on an unexpected
# exit status or output. Sets <name>_OUTPUT in the caller.
function(run name)
  cmake_parse_arguments(ARG "EXPECT_FAILURE" "" "MATCH;NO_MATCH;COMMAND" ${ARGN})
  execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=IPEM_PLUGIN_PATH ${ARG_COMMAND}
    WORKING_DIRECTORY "${WORK_DIR}"
    RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(JOIN " " shown ${ARG_COMMAND})
  set(report "${name}: ${shown}\n-- exit: ${status}\n-- stdout:\n${out}\n-- stderr:\n${err}")
  if(ARG_EXPECT_FAILURE)
    if(status EQUAL 0)
      message(FATAL_ERROR "expected a failure\n${report}")
    endif()
  elseif(NOT status EQUAL 0)
    message(FATAL_ERROR "failed\n${report}")
  endif()
  foreach(regex IN LISTS ARG_MATCH)
    if(NOT "${out}${err}" MATCHES "${regex}")
      message(FATAL_ERROR "output does not match '${regex}'\n${report}")
    endif()
  endforeach()
  foreach(regex IN LISTS ARG_NO_MATCH)
    if("${out}${err}" MATCHES "${regex}")
      message(FATAL_ERROR "output matches '${regex}'\n${report}")
    endif()
  endforeach()
  message(STATUS "ok: ${name}")
  set(${name}_OUTPUT "${out}" PARENT_SCOPE)
endfunction()

set(config_args "")
set(ctest_args "")
if(BUILD_TYPE)
  set(config_args --config "${BUILD_TYPE}")
  set(ctest_args --build-config "${BUILD_TYPE}")
endif()

# 1. The SDK.
run(install_sdk COMMAND ${CMAKE_COMMAND} --install "${IPEM_BINARY_DIR}" --prefix "${prefix}"
  ${config_args})
file(GLOB_RECURSE config_files "${prefix}/*/ipemConfig.cmake")
file(GLOB_RECURSE builtin_plugins "${prefix}/lib/ipem/plugins/*.so")
foreach(file bin/ipem bin/ipem-sim-world include/ipem/knowledge_sources/plugin_api.h
             include/ipem/blackboard/plan.h include/ipem/pddl/reader.h
             include/ipem/conformance/conformance.h include/ipem/conformance/gtest.h
             include/ipem/knowledge_sources/registry.h
             share/ipem/examples/scenarios/figure1.scenario
             share/ipem/examples/domains/blocks/sussman.pddl
             share/ipem/examples/templates/knowledge-source/CMakeLists.txt
             share/ipem/examples/templates/knowledge-source/tests/CMakeLists.txt)
  if(NOT EXISTS "${prefix}/${file}")
    message(FATAL_ERROR "the install has no ${file}")
  endif()
endforeach()
if(NOT config_files OR NOT builtin_plugins)
  message(FATAL_ERROR "the install has no ipemConfig.cmake or no plugin in lib/ipem/plugins")
endif()
file(GLOB_RECURSE conformance_libs "${prefix}/*/libipem_conformance_gtest.a")
if(NOT conformance_libs)
  message(FATAL_ERROR "the install has no libipem_conformance_gtest.a")
endif()

set(project_args -G "${GENERATOR}" "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
  "-DCMAKE_PREFIX_PATH=${prefix}" "-DCMAKE_INSTALL_PREFIX=${prefix}"
  -DCMAKE_COMPILE_WARNING_AS_ERROR=ON)
if(MAKE_PROGRAM)
  list(APPEND project_args "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}")
endif()
if(BUILD_TYPE)
  list(APPEND project_args "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}")
endif()
if(BOOST_DIR)
  list(APPEND project_args "-DBoost_DIR=${BOOST_DIR}")
endif()

# 2. A bad plugin name is refused at configure time, installed as in the tree.
file(WRITE "${WORK_DIR}/bad-name/CMakeLists.txt" [=[
cmake_minimum_required(VERSION 3.25)
project(bad_name LANGUAGES CXX)
find_package(ipem REQUIRED)
ipem_add_plugin(not-an-identifier SOURCES plugin.cc)
]=])
run(bad_plugin_name EXPECT_FAILURE MATCH "'not-an-identifier' is not a C identifier"
  COMMAND ${CMAKE_COMMAND} -S "${WORK_DIR}/bad-name" -B "${WORK_DIR}/bad-name/build"
  ${project_args})

# 3. Both templates, out of tree, with their tests.
foreach(template knowledge-source strategy)
  set(build "${WORK_DIR}/${template}-build")
  run(configure_${template} MATCH "plugin API version [0-9]+" NO_MATCH "no tests"
    COMMAND ${CMAKE_COMMAND} -S "${templates}/${template}" -B "${build}" ${project_args})
  run(build_${template} COMMAND ${CMAKE_COMMAND} --build "${build}" --parallel 2 ${config_args})
endforeach()
set(ks_build_dir "${WORK_DIR}/knowledge-source-build/lib/ipem/plugins")

# 4. The templates' own tests, run as their authors would. Verbose, so that
# the output shows the kit's tests (one per check) did run and pass
# ("[       OK ] NAME"; no brackets here, which would join list items).
if(NOT CTEST_COMMAND)
  get_filename_component(cmake_bin "${CMAKE_COMMAND}" DIRECTORY)
  set(CTEST_COMMAND "${cmake_bin}/ctest")
endif()
run(ctest_knowledge_source MATCH "twin_steps\\.unit .*Passed" "twin_steps\\.conformance .*Passed"
  "OK . TwinSteps\\.OrdersTwoUnorderedTwinStepsOneWayOrTheOther"
  "OK . Conformance_ipem_template_twin_steps\\.twin_steps_fixes_remove_flaw"
  "100% tests passed"
  COMMAND "${CTEST_COMMAND}" --test-dir "${WORK_DIR}/knowledge-source-build" --verbose
  ${ctest_args})
run(ctest_strategy MATCH "fewest_fixes_first\\.unit .*Passed"
  "fewest_fixes_first\\.conformance .*Passed"
  "OK . FewestFixesFirst\\.PrefersTheTaskWithFewerFixes"
  "OK . Conformance_ipem_template_fewest_fixes_first\\.fewest_fixes_first_prefer_strict_weak_order"
  "100% tests passed"
  COMMAND "${CTEST_COMMAND}" --test-dir "${WORK_DIR}/strategy-build" --verbose ${ctest_args})

# The kit follows its prefix: the build was configured for another one (by
# default /usr/local), and the source tree's domains exist too, so only the
# path printed tells. The probe asks for the component by name, as a project
# that needs the kit but not GoogleTest would.
file(WRITE "${WORK_DIR}/probe/CMakeLists.txt" [=[
cmake_minimum_required(VERSION 3.25)
project(probe LANGUAGES CXX)
find_package(ipem REQUIRED COMPONENTS conformance)
add_executable(probe probe.cc)
target_link_libraries(probe PRIVATE ipem::conformance)
]=])
file(WRITE "${WORK_DIR}/probe/probe.cc" [=[
#include <iostream>

#include "conformance/conformance.h"

int main() {
  for (const ipem::conformance::TaskFiles& task : ipem::conformance::project_tasks())
    std::cout << task.problem.string() << '\n';
}
]=])
run(configure_probe COMMAND ${CMAKE_COMMAND} -S "${WORK_DIR}/probe" -B "${WORK_DIR}/probe/build"
  ${project_args})
run(build_probe COMMAND ${CMAKE_COMMAND} --build "${WORK_DIR}/probe/build" ${config_args})
file(GLOB_RECURSE probe_exe "${WORK_DIR}/probe/build/probe" "${WORK_DIR}/probe/build/*/probe")
run(kit_reads_prefix_domains MATCH "^${prefix}/share/ipem/examples/domains/blocks/sussman.pddl\n"
  NO_MATCH "${IPEM_SOURCE_DIR}/examples" COMMAND ${probe_exe})

# 5. Loaded from a build folder that is not installed.
run(not_yet_installed NO_MATCH "twin-steps" COMMAND "${ipem}" plugins)
run(plugins_from_build_dir MATCH "twin-steps" "unordered-twin-steps" "match"
  COMMAND "${ipem}" plugins --plugins "${ks_build_dir}")
run(plan_with_build_dir_plugin MATCH "\\(move "
  COMMAND "${ipem}" plan "${blocks}/domain.pddl" "${blocks}/sussman.pddl"
  --plugins "${ks_build_dir}/twin_steps.so")

# 6. Installed next to the built-in plugins.
foreach(template knowledge-source strategy)
  run(install_${template}
    COMMAND ${CMAKE_COMMAND} --install "${WORK_DIR}/${template}-build" ${config_args})
endforeach()
foreach(plugin twin_steps fewest_fixes_first)
  if(NOT EXISTS "${prefix}/lib/ipem/plugins/${plugin}.so")
    message(FATAL_ERROR "${plugin}.so was not installed to ${prefix}/lib/ipem/plugins")
  endif()
endforeach()
run(plugins_installed MATCH "twin-steps" "fewest-fixes-first" "initial-step-bound"
  "lib/ipem/plugins/twin_steps.so" COMMAND "${ipem}" plugins)
run(plan_template_strategy MATCH "\\(move " "strategy: fewest-fixes-first"
  COMMAND "${ipem}" plan "${blocks}/domain.pddl" "${blocks}/sussman.pddl"
  --strategy fewest-fixes-first)
run(plan_default_strategy_with_template_ks MATCH "\\(move "
  COMMAND "${ipem}" plan "${blocks}/domain.pddl" "${blocks}/sussman.pddl")
# Orders every pair of unordered moves, so the template finds (and fixes)
# flaws on the way.
run(plan_template_ks_finding_flaws MATCH "\\(move "
  COMMAND "${ipem}" plan "${blocks}/domain.pddl" "${blocks}/sussman.pddl"
  --strategy fewest-fixes-first --ks-option twin-steps.match=same-action
  --strategy-option initial-step-bound=2)

# 7. The installed `ipem conformance` passes both installed templates (and
# so does every built-in plugin; tests/conformance checks those too).
run(conformance_templates MATCH "knowledge source 'twin-steps'" "strategy 'fewest-fixes-first'"
  "result: PASS"
  COMMAND "${ipem}" conformance "${prefix}/lib/ipem/plugins/twin_steps.so"
  "${prefix}/lib/ipem/plugins/fewest_fixes_first.so")
run(conformance_builtins MATCH "result: PASS" NO_MATCH "FAIL"
  COMMAND "${ipem}" conformance --plugins "${prefix}/lib/ipem/plugins")

# 8. The worked example of docs/writing-a-plugin.md, built out of tree from
# its installed copy: `ipem run` cannot execute the paint step without it,
# paints the box with it, and the kit passes it on its own domain.
set(bind_source "${prefix}/share/ipem/examples/plugins/bind-variable")
set(bind_build "${WORK_DIR}/bind-variable-build")
run(configure_bind_variable
  COMMAND ${CMAKE_COMMAND} -S "${bind_source}" -B "${bind_build}" ${project_args})
run(build_bind_variable
  COMMAND ${CMAKE_COMMAND} --build "${bind_build}" --parallel 2 ${config_args})
run(run_without_bind_variable EXPECT_FAILURE MATCH "can never be executed"
  COMMAND "${ipem}" run "${bind_source}/box.scenario")
run(run_with_bind_variable MATCH "\\(paint box red\\)" "goals achieved"
  COMMAND "${ipem}" run "${bind_source}/box.scenario" --plugins "${bind_build}/lib/ipem/plugins")
run(conformance_bind_variable MATCH "knowledge source 'bind-variable'" "result: PASS"
  COMMAND "${ipem}" conformance --domain "${bind_source}/paint.pddl"
  --problem "${bind_source}/box.pddl" "${bind_build}/lib/ipem/plugins/bind_variable.so")

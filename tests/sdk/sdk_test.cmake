# Run by tests/sdk/CMakeLists.txt as `cmake -D... -P sdk_test.cmake`. Steps:
#  1. install IPEM_BINARY_DIR to WORK_DIR/prefix and check the SDK's files;
#  2. ipem_add_plugin refuses a bad name in an out-of-tree project;
#  3. configure and build both templates (the installed copies, under
#     share/ipem/examples/templates) with the same compiler, generator and
#     build type; warnings are errors;
#  4. load the knowledge source from its build folder with --plugins, before
#     anything is installed;
#  5. install both templates into the prefix; `ipem plugins` lists them and
#     `ipem plan` plans with the template strategy and the template knowledge
#     source (also with its option that makes it find flaws);
#  6. the installed `ipem conformance` passes both templates and every
#     plugin in the prefix;
#  7. the worked example of docs/writing-a-plugin.md (bind-variable), built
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
if(BUILD_TYPE)
  set(config_args --config "${BUILD_TYPE}")
endif()

# 1. The SDK.
run(install_sdk COMMAND ${CMAKE_COMMAND} --install "${IPEM_BINARY_DIR}" --prefix "${prefix}"
  ${config_args})
file(GLOB_RECURSE config_files "${prefix}/*/ipemConfig.cmake")
file(GLOB_RECURSE builtin_plugins "${prefix}/lib/ipem/plugins/*.so")
foreach(file bin/ipem bin/ipem-sim-world include/ipem/knowledge_sources/plugin_api.h
             include/ipem/blackboard/plan.h share/ipem/examples/scenarios/figure1.scenario
             share/ipem/examples/templates/knowledge-source/CMakeLists.txt)
  if(NOT EXISTS "${prefix}/${file}")
    message(FATAL_ERROR "the install has no ${file}")
  endif()
endforeach()
if(NOT config_files OR NOT builtin_plugins)
  message(FATAL_ERROR "the install has no ipemConfig.cmake or no plugin in lib/ipem/plugins")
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

# 3. Both templates, out of tree.
foreach(template knowledge-source strategy)
  set(build "${WORK_DIR}/${template}-build")
  run(configure_${template} MATCH "plugin API version [0-9]+"
    COMMAND ${CMAKE_COMMAND} -S "${templates}/${template}" -B "${build}" ${project_args})
  run(build_${template} COMMAND ${CMAKE_COMMAND} --build "${build}" --parallel 2 ${config_args})
endforeach()
set(ks_build_dir "${WORK_DIR}/knowledge-source-build/lib/ipem/plugins")

# 4. Loaded from a build folder that is not installed.
run(not_yet_installed NO_MATCH "twin-steps" COMMAND "${ipem}" plugins)
run(plugins_from_build_dir MATCH "twin-steps" "unordered-twin-steps" "match"
  COMMAND "${ipem}" plugins --plugins "${ks_build_dir}")
run(plan_with_build_dir_plugin MATCH "\\(move "
  COMMAND "${ipem}" plan "${blocks}/domain.pddl" "${blocks}/sussman.pddl"
  --plugins "${ks_build_dir}/twin_steps.so")

# 5. Installed next to the built-in plugins.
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

# 6. The installed `ipem conformance` passes both installed templates (and
# so does every built-in plugin; tests/conformance checks those too).
run(conformance_templates MATCH "knowledge source 'twin-steps'" "strategy 'fewest-fixes-first'"
  "result: PASS"
  COMMAND "${ipem}" conformance "${prefix}/lib/ipem/plugins/twin_steps.so"
  "${prefix}/lib/ipem/plugins/fewest_fixes_first.so")
run(conformance_builtins MATCH "result: PASS" NO_MATCH "FAIL"
  COMMAND "${ipem}" conformance --plugins "${prefix}/lib/ipem/plugins")

# 7. The worked example of docs/writing-a-plugin.md, built out of tree from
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

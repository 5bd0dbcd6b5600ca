# The `ipem` command.
add_executable(ipem
  main.cc
  check_command.cc
  conformance_command.cc
  arguments.cc
  plan_command.cc
  planner.cc
  plugins_command.cc
  replay_command.cc
  run_command.cc
  run_trace.cc
  validate_command.cc
)
target_link_libraries(ipem PRIVATE ipem_conformance ipem_scenario ipem_sim_process nlohmann_json::nlohmann_json ipem_executive ipem_scheduler ipem_solution ipem_pddl ipem_knowledge_sources ipem_blackboard Boost::program_options spdlog::spdlog)
target_compile_definitions(ipem PRIVATE IPEM_VERSION="${PROJECT_VERSION}" IPEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(ipem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

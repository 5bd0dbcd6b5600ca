# The `ipem` command.
add_executable(ipem
  main.cc
  check_command.cc
  plan_command.cc
  planner.cc
  plugins_command.cc
  validate_command.cc
)
target_link_libraries(ipem PRIVATE ipem_scheduler ipem_plugins_common ipem_solution ipem_pddl ipem_knowledge_sources ipem_blackboard spdlog::spdlog)
target_compile_definitions(ipem PRIVATE IPEM_VERSION="${PROJECT_VERSION}")
set_target_properties(ipem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

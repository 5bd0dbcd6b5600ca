# The `ipem` command.
add_executable(ipem
  main.cc
  check_command.cc
)
target_link_libraries(ipem PRIVATE ipem_pddl ipem_blackboard spdlog::spdlog)
set_target_properties(ipem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

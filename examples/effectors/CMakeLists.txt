# A user-written sim::Effector driving a stand-in for a robot-arm SDK
# (toy_arm.cc). The planner's plugins are linked statically.
add_executable(ipem-example-toy-arm toy_arm.cc)
target_link_libraries(ipem-example-toy-arm PRIVATE
  ipem_options ipem_executive ipem_scheduler ipem_pddl ipem_plugins_common
  ipem_builtin_plugins)
target_compile_definitions(ipem-example-toy-arm PRIVATE IPEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(ipem-example-toy-arm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

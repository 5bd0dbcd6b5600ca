# The protocol's reference world (docs/effector-protocol.md): the server as a
# library, so tests can wrap it, and the ipem-sim-world program.
add_library(ipem_sim_world STATIC world_server.cc)
target_link_libraries(ipem_sim_world PUBLIC ipem_sim nlohmann_json::nlohmann_json)

add_executable(ipem-sim-world main.cc)
target_link_libraries(ipem-sim-world PRIVATE ipem_sim_world ipem_pddl)
# Next to `ipem`, so that `ipem run --world "ipem-sim-world DOMAIN PROBLEM"`
# finds it in the build tree as it will in an installed prefix.
set_target_properties(ipem-sim-world PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

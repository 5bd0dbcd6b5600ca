# The simulator core: the Effector interface an executive drives, the
# simulated world and the event-driven Simulator.
add_library(ipem_sim STATIC
  world.cc
  settings.cc
  simulator.cc
)
target_link_libraries(ipem_sim PUBLIC ipem_blackboard)

# Scenario files (sim/scenario.h): text to SimulationSettings. A library of
# its own so the simulator core never links the PDDL reader.
add_library(ipem_scenario STATIC
  scenario.cc
  scenario_syntax.cc
)
target_link_libraries(ipem_scenario PUBLIC ipem_sim ipem_pddl)

# The process effector: any program speaking docs/effector-protocol.md is the
# world; sim/world_process holds the reference one.
add_library(ipem_sim_process STATIC process_effector.cc process_channel.cc process_wire.cc)
target_link_libraries(ipem_sim_process PUBLIC ipem_sim nlohmann_json::nlohmann_json
                      PRIVATE spdlog::spdlog)
add_subdirectory(world_process)

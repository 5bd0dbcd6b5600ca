# The simulator core: the Effector interface an executive drives, the
# simulated world and the event-driven Simulator.
add_library(ipem_sim STATIC
  world.cc
  settings.cc
  simulator.cc
)
target_link_libraries(ipem_sim PUBLIC ipem_blackboard)

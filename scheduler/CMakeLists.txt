# The scheduler: agenda, control loop with its budgets, decision list and
# search tree, and parallel flaw detection in its own oneTBB arena.
add_library(ipem_scheduler STATIC
  agenda.cc
  budget.cc
  flaw_detector.cc
  incremental_detector.cc
  scheduler.cc
  scheduler_commitments.cc
  scheduler_detection.cc
)
target_link_libraries(ipem_scheduler PUBLIC ipem_knowledge_sources TBB::tbb PRIVATE spdlog::spdlog)

# The executive: the scheduler interleaved with execution on an Effector
# (sim/effector.h) and monitoring of what the world does.
add_library(ipem_executive STATIC executive.cc executive_world.cc executive_names.cc)
target_link_libraries(ipem_executive PUBLIC ipem_scheduler ipem_sim PRIVATE spdlog::spdlog)

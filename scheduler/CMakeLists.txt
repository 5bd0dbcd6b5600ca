# The scheduler: agenda, control loop with its budgets, decision list and
# search tree, and parallel flaw detection in its own oneTBB arena.
add_library(ipem_scheduler STATIC
  agenda.cc
  budget.cc
  flaw_detector.cc
  scheduler.cc
)
target_link_libraries(ipem_scheduler PUBLIC ipem_knowledge_sources TBB::tbb PRIVATE spdlog::spdlog)

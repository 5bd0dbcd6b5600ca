# The scheduler: agenda, control loop, decision list and parallel flaw
# detection in its own oneTBB arena.
add_library(ipem_scheduler STATIC
  flaw_detector.cc
)
target_link_libraries(ipem_scheduler PUBLIC ipem_knowledge_sources TBB::tbb)

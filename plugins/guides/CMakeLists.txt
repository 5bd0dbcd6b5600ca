# The guide planners a strategy can take a complete plan from: the
# state-space search over the ground task (forward_search.h; greedy
# best-first with FF and landmark-count heuristics, invariants, a search
# space a repair can resume) and the progression HTN search (htn_search.h).
# Static and position-independent, so each plugin module carries its own
# copy.
add_library(ipem_plugins_guides STATIC
  invariants.cc
  ground_task.cc
  ff_heuristic.cc
  landmarks.cc
  landmark_count.cc
  ground_search.cc
  forward_search.cc
  search_space.cc
  htn_network.cc
  htn_grounding.cc
  htn_search.cc
)
target_link_libraries(ipem_plugins_guides PUBLIC ipem_plugins_heuristics ipem_plugins_common)

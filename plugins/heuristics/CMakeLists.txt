# Estimates that rate partial plans: the relaxed costs of open conditions
# (h_add, relaxed plans) and the decomposition costs of compound tasks,
# bundled per task (heuristics.h). The best-first strategy and the HTN
# guide search use them. Static and position-independent, so each plugin
# module carries its own copy.
add_library(ipem_plugins_heuristics STATIC
  relaxed_costs.cc
  relaxed_estimate.cc
  relaxed_plan.cc
  task_costs.cc
  heuristics.cc
)
target_link_libraries(ipem_plugins_heuristics PUBLIC ipem_plugins_common)

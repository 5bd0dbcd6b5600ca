#include "plugins/heuristics/heuristics.h"

namespace ipem::plugins::heuristics {

std::shared_ptr<const TaskHeuristics> shared_heuristics(const blackboard::PlanningTask& task) {
  static const HeuristicsCache cache;
  return cache.get(task);
}

}  // namespace ipem::plugins::heuristics

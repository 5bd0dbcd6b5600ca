#include "plugins/common/per_task_cache.h"

#include "blackboard/plan.h"

namespace ipem::plugins::common {

namespace bb = ipem::blackboard;

std::string task_fingerprint(const bb::PlanningTask& task) {
  const bb::Domain& d = task.domain;
  const bb::Problem& p = task.problem;
  std::size_t init_hash = p.init.size();
  for (const bb::GroundAtom& atom : p.init)
    init_hash = init_hash * 1000003u ^ bb::GroundAtomHash{}(atom);
  return d.name + "|" + p.name + "|" + std::to_string(d.actions.size()) + "|" +
         std::to_string(d.predicates.size()) + "|" + std::to_string(d.methods.size()) + "|" +
         std::to_string(p.objects.size()) + "|" + std::to_string(init_hash);
}

}  // namespace ipem::plugins::common

#pragma once
// Relaxed reachability for reduce's `prune-unreachable` option: which action
// schemas have an instance applicable in some state reachable from the
// initial state when deletes are ignored. An action none of whose instances
// is relaxed-reachable can never be applied, so adding a step of it (reduce
// new) only opens a dead branch.
//
// Computed by grounding (plugins/common/grounding.h), not on the lifted
// level: the lifted predicate-level test would be cheaper but prunes almost
// nothing.

#include <cstddef>
#include <vector>

#include "blackboard/plan.h"
#include "blackboard/schema.h"
#include "plugins/common/grounding.h"
#include "plugins/common/per_task_cache.h"

namespace ipem::plugins::reduce {

class RelaxedReachability {
 public:
  explicit RelaxedReachability(const blackboard::PlanningTask& task);

  bool reachable(blackboard::ActionId action) const {
    return action < exploration_.reachable.size() && exploration_.reachable[action];
  }
  // Whether a ground atom holds in some relaxed-reachable state.
  bool reached(const blackboard::GroundAtom& atom) const {
    return exploration_.atoms.contains(atom);
  }
  std::size_t reached_count() const { return exploration_.atoms.size(); }

 private:
  common::RelaxedExploration exploration_;
};

// RelaxedReachability per PlanningTask, computed lazily, once per task, by
// whichever thread asks first (the others wait for it).
using ReachabilityCache = common::PerTaskCache<RelaxedReachability>;

}  // namespace ipem::plugins::reduce

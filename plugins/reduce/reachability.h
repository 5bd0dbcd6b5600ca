#pragma once
// Relaxed reachability for reduce's `prune-unreachable` option: which action
// schemas have an instance applicable in some state reachable from the
// initial state when deletes are ignored. An action none of whose instances
// is relaxed-reachable can never be applied, so adding a step of it (reduce
// new) only opens a dead branch.
//
// Computed by grounding, not on the lifted level: a fixpoint over the
// reached ground atoms in which each action's positive precondition literals
// are joined against the atoms reached so far (the Datalog exploration of
// Fast Downward's translator, evaluated naively round by round), typed
// parameters ranging over the objects of their types, equalities checked,
// negative preconditions ignored as the relaxation allows. The lifted
// predicate-level test would be cheaper but prunes almost nothing.

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "blackboard/plan.h"
#include "blackboard/schema.h"

namespace ipem::plugins::reduce {

class RelaxedReachability {
 public:
  explicit RelaxedReachability(const blackboard::PlanningTask& task);

  bool reachable(blackboard::ActionId action) const {
    return action < reachable_.size() && reachable_[action];
  }
  // Whether a ground atom holds in some relaxed-reachable state.
  bool reached(const blackboard::GroundAtom& atom) const { return reached_.contains(atom); }
  std::size_t reached_count() const { return reached_.size(); }

 private:
  std::vector<bool> reachable_;
  std::unordered_set<blackboard::GroundAtom, blackboard::GroundAtomHash> reached_;
};

// RelaxedReachability per PlanningTask, computed lazily, once per task, by
// whichever thread asks first (the others wait for it). Keyed by the task's
// address; an entry also remembers a fingerprint of the task so that a new
// task at a freed task's address is not answered from the old one.
class ReachabilityCache {
 public:
  std::shared_ptr<const RelaxedReachability> get(const blackboard::PlanningTask& task) const;

 private:
  struct Entry {
    std::string fingerprint;
    std::once_flag once;
    std::shared_ptr<const RelaxedReachability> value;
  };

  mutable std::mutex mutex_;
  mutable std::unordered_map<const blackboard::PlanningTask*, std::shared_ptr<Entry>> entries_;
};

}  // namespace ipem::plugins::reduce

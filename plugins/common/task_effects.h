#pragma once
// Which literals a compound task can come to produce: for every compound
// task, the (predicate, sign) pairs of the effects of every primitive action
// that some decomposition of it may contain (a fixpoint over the methods,
// ignoring preconditions and variables). Strategies use it to hold an open
// condition only while an unexpanded compound step could still supply it;
// one whose every possible producer is already in the plan has all its
// fixes known now.

#include <cstdint>
#include <memory>
#include <vector>

#include "blackboard/plan.h"
#include "blackboard/schema.h"

namespace ipem::plugins::common {

class TaskEffects {
 public:
  explicit TaskEffects(const blackboard::PlanningTask& task);

  // False for an unknown task or predicate.
  bool may_produce(blackboard::CompoundTaskId task, blackboard::PredicateId predicate,
                   bool positive) const;

 private:
  std::size_t predicate_count_ = 0;
  std::vector<std::vector<bool>> produces_;  // per task: 2 * predicate + (positive ? 1 : 0)
};

// One table per task, computed on first use (thread-safe).
std::shared_ptr<const TaskEffects> shared_task_effects(const blackboard::PlanningTask& task);

}  // namespace ipem::plugins::common

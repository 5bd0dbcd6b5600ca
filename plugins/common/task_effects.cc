#include "plugins/common/task_effects.h"

#include "plugins/common/per_task_cache.h"

namespace ipem::plugins::common {

namespace bb = ipem::blackboard;

TaskEffects::TaskEffects(const bb::PlanningTask& task)
    : predicate_count_(task.domain.predicates.size()),
      produces_(task.domain.tasks.size(), std::vector<bool>(2 * predicate_count_, false)) {
  const bb::Domain& domain = task.domain;
  // Each round adds what the subtasks can produce; the sets only grow and
  // are finite, so the loop ends after at most (tasks * slots) rounds.
  for (bool changed = true; changed;) {
    changed = false;
    for (const bb::Method& method : domain.methods) {
      std::vector<bool>& into = produces_[method.task.index];
      for (const bb::Subtask& subtask : method.network.subtasks) {
        if (subtask.call.is_primitive()) {
          for (const bb::Literal& effect : domain.actions[subtask.call.index].effects) {
            const std::size_t slot = 2 * effect.atom.predicate + (effect.positive ? 1 : 0);
            if (!into[slot]) into[slot] = changed = true;
          }
        } else {
          const std::vector<bool>& from = produces_[subtask.call.index];
          for (std::size_t slot = 0; slot < from.size(); ++slot)
            if (from[slot] && !into[slot]) into[slot] = changed = true;
        }
      }
    }
  }
}

bool TaskEffects::may_produce(bb::CompoundTaskId task, bb::PredicateId predicate,
                              bool positive) const {
  if (task >= produces_.size() || predicate >= predicate_count_) return false;
  return produces_[task][2 * predicate + (positive ? 1 : 0)];
}

std::shared_ptr<const TaskEffects> shared_task_effects(const bb::PlanningTask& task) {
  static const PerTaskCache<TaskEffects> cache;
  return cache.get(task);
}

}  // namespace ipem::plugins::common

#pragma once
// Per-task analyses (relaxed reachability, heuristic tables) are costly to
// build and the same for every plan of a task, while knowledge sources and
// strategies ask for them from const methods that run concurrently.
// PerTaskCache builds one lazily, once per PlanningTask, in whichever thread
// asks first; the others wait for it and share the result.

#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include "blackboard/schema.h"

namespace ipem::plugins::common {

// Enough to tell two tasks apart that could share an address in one run:
// names, table sizes and a hash of the initial state.
std::string task_fingerprint(const blackboard::PlanningTask& task);

// Keyed by the task's address; an entry also remembers the task's
// fingerprint, so that a new task at a freed task's address is not answered
// from the old one. `Value` is constructible from `const PlanningTask&`.
// get() hashes the task's init each time: callers on a hot path keep the
// pointer it returns rather than asking again.
template <typename Value>
class PerTaskCache {
 public:
  std::shared_ptr<const Value> get(const blackboard::PlanningTask& task) const {
    const std::string print = task_fingerprint(task);
    std::shared_ptr<Entry> entry;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      std::shared_ptr<Entry>& slot = entries_[&task];
      if (!slot || slot->fingerprint != print) {
        slot = std::make_shared<Entry>();
        slot->fingerprint = print;
      }
      entry = slot;
    }
    std::call_once(entry->once, [&] { entry->value = std::make_shared<const Value>(task); });
    return entry->value;
  }

 private:
  struct Entry {
    std::string fingerprint;
    std::once_flag once;
    std::shared_ptr<const Value> value;
  };

  mutable std::mutex mutex_;
  mutable std::unordered_map<const blackboard::PlanningTask*, std::shared_ptr<Entry>> entries_;
};

}  // namespace ipem::plugins::common

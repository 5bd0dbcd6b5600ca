#include "scheduler/flaw_detector.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <iterator>
#include <stdexcept>

namespace ipem::scheduler {

using knowledge_sources::Flaw;
using knowledge_sources::GuardedKnowledgeSource;
using knowledge_sources::PluginFailure;
using knowledge_sources::StepRange;

FlawDetector::FlawDetector(int threads, std::size_t block_size)
    : threads_(threads), block_size_(block_size), arena_(threads) {
  if (threads < 1) throw std::invalid_argument("the number of threads must be at least 1");
  if (block_size < 1) throw std::invalid_argument("the detection block size must be at least 1");
}

DetectionResult FlawDetector::detect(const blackboard::Plan& plan,
                                     std::span<const GuardedKnowledgeSource* const> sources) {
  const std::size_t steps = plan.step_count();
  const std::size_t blocks = std::max<std::size_t>(1, (steps + block_size_ - 1) / block_size_);
  const std::size_t slots = sources.size() * blocks;

  struct Slot {
    std::vector<Flaw> flaws;
    std::optional<PluginFailure> failure;
  };
  std::vector<Slot> results(slots);

  auto run_slot = [&](std::size_t slot) {
    const GuardedKnowledgeSource& source = *sources[slot / blocks];
    const std::size_t block = slot % blocks;
    const StepRange range{
        static_cast<blackboard::StepId>(block * block_size_),
        static_cast<blackboard::StepId>(std::min(steps, (block + 1) * block_size_))};
    // A plugin may use TBB itself; isolation keeps it from stealing our
    // outer tasks and running them nested on this thread's stack.
    tbb::this_task_arena::isolate(
        [&] { results[slot].failure = source.detect(plan, range, results[slot].flaws); });
  };

  if (threads_ == 1 || slots == 1) {
    for (std::size_t slot = 0; slot < slots; ++slot) run_slot(slot);
  } else {
    arena_.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, slots),
                        [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t slot = r.begin(); slot != r.end(); ++slot)
                            run_slot(slot);
                        });
    });
  }

  DetectionResult merged;
  std::size_t total = 0;
  for (const Slot& slot : results) total += slot.flaws.size();
  merged.flaws.reserve(total);
  for (Slot& slot : results) {
    std::move(slot.flaws.begin(), slot.flaws.end(), std::back_inserter(merged.flaws));
    if (slot.failure) merged.failures.push_back(std::move(*slot.failure));
  }
  return merged;
}

}  // namespace ipem::scheduler

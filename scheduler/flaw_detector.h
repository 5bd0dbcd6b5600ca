#pragma once
// Flaw detection over the whole plan, in parallel inside the scheduler's own
// oneTBB arena, with a merge whose order does not depend on the number of
// threads: the step ids are cut into fixed blocks, every (knowledge source,
// block) pair writes its own slot, and the slots are concatenated in
// (source, block) order. The same plan therefore always yields the same
// flaw list, for --threads 1 or 2 or 64. The incremental detector
// (incremental_detector.h) runs its smaller jobs through the same arena.

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include <tbb/task_arena.h>

#include "blackboard/plan.h"
#include "knowledge_sources/guard.h"

namespace ipem::scheduler {

struct DetectionResult {
  std::vector<knowledge_sources::Flaw> flaws;
  // Failures of sources whose detect threw; their flaws of that block are
  // left out. Ordered like the flaws, so deterministic too.
  std::vector<knowledge_sources::PluginFailure> failures;
};

// One detect call: a source over a range of step ids.
struct DetectionJob {
  const knowledge_sources::GuardedKnowledgeSource* source = nullptr;
  knowledge_sources::StepRange steps;
};

struct DetectionJobResult {
  std::vector<knowledge_sources::Flaw> flaws;
  std::optional<knowledge_sources::PluginFailure> failure;
};

class FlawDetector {
 public:
  // `threads` bounds the arena's concurrency (>= 1). `block_size` is the
  // number of step ids one detect call covers; it fixes the merge order, so
  // it must not depend on `threads`.
  explicit FlawDetector(int threads, std::size_t block_size = 32);

  int threads() const { return threads_; }
  std::size_t block_size() const { return block_size_; }

  // Runs detect of every source in `sources` over all step ids of `plan`.
  DetectionResult detect(const blackboard::Plan& plan,
                         std::span<const knowledge_sources::GuardedKnowledgeSource* const> sources);

  // The jobs of detect(): each source over each block of the plan's step
  // ids, in merge order.
  std::vector<DetectionJob> block_jobs(
      const blackboard::Plan& plan,
      std::span<const knowledge_sources::GuardedKnowledgeSource* const> sources) const;
  // Runs `jobs`, in parallel when there are several threads and enough
  // steps to share out; results[i] is jobs[i]'s, whatever the threads.
  std::vector<DetectionJobResult> run(const blackboard::Plan& plan,
                                      std::span<const DetectionJob> jobs);

 private:
  int threads_;
  std::size_t block_size_;
  tbb::task_arena arena_;
};

}  // namespace ipem::scheduler

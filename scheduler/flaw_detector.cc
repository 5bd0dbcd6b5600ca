#include "scheduler/flaw_detector.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <iterator>
#include <stdexcept>

namespace ipem::scheduler {

using knowledge_sources::Flaw;
using knowledge_sources::GuardedKnowledgeSource;
using knowledge_sources::PluginFailure;
using knowledge_sources::StepRange;

namespace {

// Below this many step ids in all, the jobs run on the calling thread: a
// few steps are detected faster than the arena wakes up (results are the
// same either way).
constexpr std::size_t kParallelSteps = 64;

}  // namespace

FlawDetector::FlawDetector(int threads, std::size_t block_size)
    : threads_(threads), block_size_(block_size), arena_(threads) {
  if (threads < 1) throw std::invalid_argument("the number of threads must be at least 1");
  if (block_size < 1) throw std::invalid_argument("the detection block size must be at least 1");
}

std::vector<DetectionJob> FlawDetector::block_jobs(
    const blackboard::Plan& plan, std::span<const GuardedKnowledgeSource* const> sources) const {
  const std::size_t steps = plan.step_count();
  const std::size_t blocks = std::max<std::size_t>(1, (steps + block_size_ - 1) / block_size_);
  std::vector<DetectionJob> jobs;
  jobs.reserve(sources.size() * blocks);
  for (const GuardedKnowledgeSource* source : sources)
    for (std::size_t block = 0; block < blocks; ++block)
      jobs.push_back({source, StepRange{static_cast<blackboard::StepId>(block * block_size_),
                                        static_cast<blackboard::StepId>(
                                            std::min(steps, (block + 1) * block_size_))}});
  return jobs;
}

std::vector<DetectionJobResult> FlawDetector::run(const blackboard::Plan& plan,
                                                  std::span<const DetectionJob> jobs) {
  std::vector<DetectionJobResult> results(jobs.size());
  auto run_job = [&](std::size_t i) {
    // A plugin may use TBB itself; isolation keeps it from stealing our
    // outer tasks and running them nested on this thread's stack.
    tbb::this_task_arena::isolate([&] {
      results[i].failure = jobs[i].source->detect(plan, jobs[i].steps, results[i].flaws);
    });
  };
  std::size_t steps = 0;
  for (const DetectionJob& job : jobs)
    steps += job.steps.last > job.steps.first ? job.steps.last - job.steps.first : 0;
  if (threads_ == 1 || jobs.size() < 2 || steps < kParallelSteps) {
    for (std::size_t i = 0; i < jobs.size(); ++i) run_job(i);
  } else {
    // One task per job, taken in a stride over the list: job costs differ
    // by orders of magnitude, and a source's jobs lie side by side (a
    // conflict test costs more than a step test), so whichever half of the
    // range a thread steals holds some of every source's. Results still go
    // to their job's slot.
    const std::size_t stride = std::max<std::size_t>(1, jobs.size() / 16);
    std::vector<std::size_t> order;
    order.reserve(jobs.size());
    for (std::size_t offset = 0; offset < stride; ++offset)
      for (std::size_t i = offset; i < jobs.size(); i += stride) order.push_back(i);
    arena_.execute([&] {
      tbb::parallel_for(
          tbb::blocked_range<std::size_t>(0, order.size(), 1),
          [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t k = r.begin(); k != r.end(); ++k) run_job(order[k]);
          },
          tbb::simple_partitioner());
    });
  }
  return results;
}

DetectionResult FlawDetector::detect(const blackboard::Plan& plan,
                                     std::span<const GuardedKnowledgeSource* const> sources) {
  const std::vector<DetectionJob> jobs = block_jobs(plan, sources);
  std::vector<DetectionJobResult> results = run(plan, jobs);
  DetectionResult merged;
  std::size_t total = 0;
  for (const DetectionJobResult& result : results) total += result.flaws.size();
  merged.flaws.reserve(total);
  for (DetectionJobResult& result : results) {
    std::move(result.flaws.begin(), result.flaws.end(), std::back_inserter(merged.flaws));
    if (result.failure) merged.failures.push_back(std::move(*result.failure));
  }
  return merged;
}

}  // namespace ipem::scheduler

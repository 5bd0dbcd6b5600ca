// Flaw detection on plans of 100, 1,000 and 5,000 steps (detection_plans.h)
// with every built-in knowledge source: a full detection (FlawDetector,
// every source over every step) against the incremental one the scheduler
// runs (IncrementalDetector, after one typical fix: reduce's or linearize's
// first fix of a flaw of the plan, undone afterwards as best-first search
// undoes its children), each with 1 and 2 threads. Part of blackboard_bench.

#include <benchmark/benchmark.h>

#include <cstdint>
#include <map>
#include <memory>

#include "bench/detection_plans.h"
#include "scheduler/flaw_detector.h"
#include "scheduler/incremental_detector.h"

namespace ipem::bench {
namespace {

namespace ks = ipem::knowledge_sources;

DetectionPlan& plan_of(std::size_t steps) {
  static std::map<std::size_t, std::unique_ptr<DetectionPlan>> plans;
  std::unique_ptr<DetectionPlan>& plan = plans[steps];
  if (!plan) plan = make_detection_plan(steps);
  return *plan;
}

void apply(DetectionPlan& plan, std::size_t i) {
  const DetectionPlan::Change& change = plan.changes[i % plan.changes.size()];
  plan.sources[change.source].apply(*plan.plan, change.flaw, change.fix);
}

void BM_DetectFull(benchmark::State& state) {
  DetectionPlan& plan = plan_of(static_cast<std::size_t>(state.range(0)));
  scheduler::FlawDetector detector(static_cast<int>(state.range(1)));
  std::size_t flaws = 0, i = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const std::size_t mark = plan.plan->mark();
    apply(plan, i++);
    state.ResumeTiming();
    flaws = detector.detect(*plan.plan, plan.list).flaws.size();
    state.PauseTiming();
    plan.plan->undo_to(mark);
    state.ResumeTiming();
  }
  state.counters["steps"] = static_cast<double>(plan.plan->live_steps().size());
  state.counters["flaws"] = static_cast<double>(flaws);
}

void BM_DetectIncremental(benchmark::State& state) {
  DetectionPlan& plan = plan_of(static_cast<std::size_t>(state.range(0)));
  scheduler::FlawDetector detector(static_cast<int>(state.range(1)));
  scheduler::IncrementalDetector incremental(*plan.plan, plan.list, detector);
  incremental.detect();  // the full detection it starts from
  std::size_t flaws = 0, i = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const std::size_t mark = plan.plan->mark();
    apply(plan, i++);
    state.ResumeTiming();
    flaws = incremental.detect().flaws.size();
    state.PauseTiming();
    plan.plan->undo_to(mark);
    state.ResumeTiming();
  }
  const scheduler::IncrementalDetector::Counters& counters = incremental.counters();
  state.counters["steps"] = static_cast<double>(plan.plan->live_steps().size());
  state.counters["flaws"] = static_cast<double>(flaws);
  state.counters["steps_detected"] = benchmark::Counter(
      static_cast<double>(counters.steps_detected) / static_cast<double>(counters.detections));
}

// Where a full detection's time goes: one source over every step.
void BM_DetectOneSource(benchmark::State& state) {
  DetectionPlan& plan = plan_of(static_cast<std::size_t>(state.range(0)));
  const auto k = static_cast<std::size_t>(state.range(1));
  scheduler::FlawDetector detector(1);
  const ks::GuardedKnowledgeSource* one[] = {plan.list[k]};
  for (auto _ : state) benchmark::DoNotOptimize(detector.detect(*plan.plan, one));
  state.SetLabel(plan.sources[k].info().name);
}
BENCHMARK(BM_DetectOneSource)
    ->ArgsProduct({{1000}, {0, 1, 2, 3, 4, 5, 6, 7}})
    ->ArgNames({"steps", "source"})
    ->Unit(benchmark::kMicrosecond);

void sizes_and_threads(benchmark::internal::Benchmark* b) {
  for (int threads : {1, 2})
    for (int steps : {100, 1000, 5000}) b->Args({steps, threads});
  b->ArgNames({"steps", "threads"})->Unit(benchmark::kMicrosecond);
}

BENCHMARK(BM_DetectFull)->Apply(sizes_and_threads);
BENCHMARK(BM_DetectIncremental)->Apply(sizes_and_threads);

}  // namespace
}  // namespace ipem::bench

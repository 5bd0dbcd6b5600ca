#include "scheduler/incremental_detector.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <iterator>
#include <optional>
#include <utility>

namespace ipem::scheduler {

namespace bb = ipem::blackboard;
using knowledge_sources::AnchorSet;
using knowledge_sources::DetectionScope;
using knowledge_sources::Flaw;
using knowledge_sources::GuardedKnowledgeSource;
using knowledge_sources::PluginFailure;
using knowledge_sources::StepRange;

IncrementalDetector::IncrementalDetector(bb::Plan& plan,
                                         std::vector<const GuardedKnowledgeSource*> sources,
                                         FlawDetector& detector)
    : plan_(&plan), sources_(std::move(sources)), detector_(&detector), caches_(sources_.size()) {
  for (std::size_t k = 0; k < sources_.size(); ++k)
    caches_[k].anchored = sources_[k]->info().detection == DetectionScope::kAnchors;
  // Undo is the only way below a sync point; the log itself shows how far.
  subscription_ = plan_->subscribe(bb::kAllEvents, [this](const bb::Event&, bool undone) {
    if (undone) low_water_ = std::min(low_water_, plan_->mark());
  });
}

IncrementalDetector::~IncrementalDetector() { plan_->unsubscribe(subscription_); }

bool IncrementalDetector::split(StepRange steps, std::vector<Flaw>& flaws,
                                std::vector<std::vector<Flaw>>& by_step) {
  bb::StepId previous = steps.first;
  for (const Flaw& flaw : flaws) {
    const bb::StepId anchor = flaw.key[0];
    if (anchor < previous || anchor >= steps.last) return false;
    previous = anchor;
  }
  if (by_step.size() < steps.last) by_step.resize(steps.last);
  for (Flaw& flaw : flaws) by_step[flaw.key[0]].push_back(flaw);
  return true;
}

DetectionResult IncrementalDetector::full(std::size_t now) {
  ++counters_.full_detections;
  const std::vector<DetectionJob> jobs = detector_->block_jobs(*plan_, sources_);
  std::vector<DetectionJobResult> results = detector_->run(*plan_, jobs);
  const bool failed = std::any_of(results.begin(), results.end(), [](const DetectionJobResult& r) {
    return r.failure.has_value();
  });
  if (failed) {
    // Nothing kept: the flaws of a failing block are unknown.
    valid_ = false;
    DetectionResult merged;
    for (DetectionJobResult& result : results) {
      std::move(result.flaws.begin(), result.flaws.end(), std::back_inserter(merged.flaws));
      if (result.failure) merged.failures.push_back(std::move(*result.failure));
    }
    return merged;
  }
  const std::size_t blocks = sources_.empty() ? 0 : jobs.size() / sources_.size();
  for (std::size_t k = 0; k < sources_.size(); ++k) {
    Cache& cache = caches_[k];
    cache.whole.clear();
    cache.by_step.assign(plan_->step_count(), {});
    if (cache.anchored) {
      for (std::size_t b = 0; b < blocks && cache.anchored; ++b) {
        std::vector<Flaw> copy = results[k * blocks + b].flaws;
        cache.anchored = split(jobs[k * blocks + b].steps, copy, cache.by_step);
      }
      if (cache.anchored) continue;
      // It does not keep its promise: kept whole from now on, as the
      // default asks.
      cache.by_step.clear();
      if (auto logger = spdlog::get("ipem"))
        logger->warn(
            "knowledge source '{}' declares anchored detection but reports a flaw outside its "
            "anchor step's range or out of order; it is detected over the whole plan instead",
            sources_[k]->info().name);
    }
    for (std::size_t b = 0; b < blocks; ++b) {
      std::vector<Flaw>& flaws = results[k * blocks + b].flaws;
      cache.whole.insert(cache.whole.end(), flaws.begin(), flaws.end());
    }
  }
  saved_.clear();
  syncs_.assign(1, Sync{now, 0});
  valid_ = true;
  low_water_ = now;
  return merged();
}

void IncrementalDetector::rollback() {
  const Sync sync = syncs_.back();
  syncs_.pop_back();
  while (saved_.size() > sync.saved_begin) {
    Saved& saved = saved_.back();
    Cache& cache = caches_[saved.source];
    if (saved.step == bb::kNoStep)
      cache.whole = std::move(saved.flaws);
    else
      cache.by_step[saved.step] = std::move(saved.flaws);
    saved_.pop_back();
  }
}

void IncrementalDetector::replace(std::uint32_t source, bb::StepId step, std::vector<Flaw> flaws) {
  Cache& cache = caches_[source];
  std::vector<Flaw>* slot = &cache.whole;
  if (step != bb::kNoStep) {
    if (cache.by_step.size() <= step) cache.by_step.resize(step + 1);
    slot = &cache.by_step[step];
  }
  if (*slot == flaws) return;
  saved_.push_back(Saved{source, step, std::move(*slot)});
  *slot = std::move(flaws);
}

std::vector<Flaw> IncrementalDetector::cached(std::uint32_t source) const {
  const Cache& cache = caches_[source];
  if (!cache.anchored) return cache.whole;
  std::vector<Flaw> out;
  for (const std::vector<Flaw>& step : cache.by_step)
    out.insert(out.end(), step.begin(), step.end());
  return out;
}

DetectionResult IncrementalDetector::merged() const {
  DetectionResult result;
  std::size_t total = 0;
  for (const Cache& cache : caches_) {
    total += cache.whole.size();
    for (const std::vector<Flaw>& step : cache.by_step) total += step.size();
  }
  result.flaws.reserve(total);
  for (const Cache& cache : caches_) {
    if (!cache.anchored) {
      result.flaws.insert(result.flaws.end(), cache.whole.begin(), cache.whole.end());
      continue;
    }
    for (const std::vector<Flaw>& step : cache.by_step)
      result.flaws.insert(result.flaws.end(), step.begin(), step.end());
  }
  return result;
}

DetectionResult IncrementalDetector::detect() {
  ++counters_.detections;
  const std::size_t now = plan_->mark();
  if (!valid_ || low_water_ < syncs_.front().mark) return full(now);
  while (syncs_.back().mark > low_water_) rollback();
  const std::size_t from = syncs_.back().mark;
  low_water_ = now;
  if (from == now) return merged();

  bb::EventMask kinds = bb::kNoEvents;
  for (std::size_t i = from; i < now; ++i) kinds |= bb::event_mask(plan_->events()[i].kind);
  syncs_.push_back(Sync{now, saved_.size()});

  // What each source is asked: nothing, every step, or the anchors.
  std::optional<bb::PlanChanges> changes;
  std::vector<PluginFailure> anchor_failures;
  std::vector<DetectionJob> jobs;
  struct Wake {
    std::uint32_t source;
    bool whole;
    std::size_t first_job;
    std::size_t end_job;
  };
  std::vector<Wake> woken;
  const auto step_count = static_cast<bb::StepId>(plan_->step_count());
  AnchorSet anchors;
  std::vector<bb::StepId> steps;
  for (std::uint32_t k = 0; k < sources_.size(); ++k) {
    const GuardedKnowledgeSource& source = *sources_[k];
    if ((kinds & source.info().triggers) == 0) continue;
    ++counters_.sources_woken;
    bool whole = !caches_[k].anchored;
    if (!whole) {
      if (!changes) changes = plan_->changes_since(from);
      anchors.clear();
      const std::vector<Flaw> before = cached(k);
      if (std::optional<PluginFailure> failure =
              source.affected_anchors(*plan_, *changes, before, anchors))
        anchor_failures.push_back(std::move(*failure));
      whole = anchors.whole_plan();
    }
    const std::size_t first_job = jobs.size();
    if (whole) {
      ++counters_.sources_whole;
      const GuardedKnowledgeSource* one[] = {&source};
      for (const DetectionJob& job : detector_->block_jobs(*plan_, one)) jobs.push_back(job);
    } else {
      steps.assign(anchors.steps().begin(), anchors.steps().end());
      std::sort(steps.begin(), steps.end());
      steps.erase(std::unique(steps.begin(), steps.end()), steps.end());
      steps.erase(std::lower_bound(steps.begin(), steps.end(), step_count), steps.end());
      // Runs of consecutive steps make one detect call each.
      for (std::size_t i = 0; i < steps.size();) {
        std::size_t j = i + 1;
        while (j < steps.size() && steps[j] == steps[j - 1] + 1) ++j;
        jobs.push_back({&source, StepRange{steps[i], steps[j - 1] + 1}});
        counters_.steps_detected += j - i;
        i = j;
      }
    }
    woken.push_back({k, whole, first_job, jobs.size()});
  }

  std::vector<DetectionJobResult> results = detector_->run(*plan_, jobs);
  if (std::any_of(results.begin(), results.end(),
                  [](const DetectionJobResult& r) { return r.failure.has_value(); })) {
    DetectionResult result = full(now);
    std::move(anchor_failures.begin(), anchor_failures.end(), std::back_inserter(result.failures));
    return result;
  }

  for (const Wake& planned : woken) {
    Cache& cache = caches_[planned.source];
    if (!cache.anchored) {
      std::vector<Flaw> flaws;
      for (std::size_t j = planned.first_job; j < planned.end_job; ++j)
        flaws.insert(flaws.end(), results[j].flaws.begin(), results[j].flaws.end());
      replace(planned.source, bb::kNoStep, std::move(flaws));
      continue;
    }
    // Split every job first: a broken promise must change nothing.
    std::vector<std::vector<Flaw>> by_step;
    bool kept = true;
    for (std::size_t j = planned.first_job; j < planned.end_job && kept; ++j)
      kept = split(jobs[j].steps, results[j].flaws, by_step);
    if (!kept) {
      // It does not keep its promise: detected over the whole plan from now
      // on, and everything kept is detected again.
      cache.anchored = false;
      if (auto logger = spdlog::get("ipem"))
        logger->warn(
            "knowledge source '{}' declares anchored detection but reports a flaw outside its "
            "anchor step's range or out of order; it is detected over the whole plan instead",
            sources_[planned.source]->info().name);
      DetectionResult result = full(now);
      std::move(anchor_failures.begin(), anchor_failures.end(),
                std::back_inserter(result.failures));
      return result;
    }
    by_step.resize(std::max<std::size_t>(by_step.size(), planned.whole ? step_count : 0));
    const auto replace_range = [&](StepRange range) {
      for (bb::StepId s = range.first; s < range.last; ++s)
        replace(planned.source, s,
                s < by_step.size() ? std::move(by_step[s]) : std::vector<Flaw>{});
    };
    if (planned.whole) {
      replace_range(
          {0, static_cast<bb::StepId>(std::max<std::size_t>(step_count, cache.by_step.size()))});
    } else {
      for (std::size_t j = planned.first_job; j < planned.end_job; ++j)
        replace_range(jobs[j].steps);
    }
  }
  DetectionResult result = merged();
  result.failures = std::move(anchor_failures);
  return result;
}

}  // namespace ipem::scheduler

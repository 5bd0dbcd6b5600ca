// The scheduler's flaw detection: driven by events (incremental_detector.h),
// over every step (FlawDetector), or both, compared on every cycle
// (SchedulerOptions::verify_detection).

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>

#include "scheduler/scheduler.h"

namespace ipem::scheduler {

namespace bb = ipem::blackboard;
using knowledge_sources::Flaw;
using knowledge_sources::PluginFailure;

namespace {

bool verification_requested() {
  const char* value = std::getenv("IPEM_VERIFY_DETECTION");
  return value != nullptr && *value != '\0' && std::string_view(value) != "0";
}

std::string key_text(const Flaw& flaw) {
  return "{" + std::to_string(flaw.key[0]) + ", " + std::to_string(flaw.key[1]) + ", " +
         std::to_string(flaw.key[2]) + ", " + std::to_string(flaw.key[3]) + "}";
}

bool same_set(std::vector<Flaw> a, std::vector<Flaw> b) {
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  return a == b;
}

}  // namespace

void Scheduler::start_detection() {
  if (options_.incremental_detection)
    incremental_ = std::make_unique<IncrementalDetector>(*plan_, source_list_, detector_);
  verify_detection_ = incremental_ && (options_.verify_detection || verification_requested());
}

DetectionResult Scheduler::detect_flaws() {
  if (!incremental_) return detector_.detect(*plan_, source_list_);
  DetectionResult result = incremental_->detect();
  if (!verify_detection_) return result;
  const DetectionResult full = detector_.detect(*plan_, source_list_);
  if (result.flaws == full.flaws) return result;

  // Loud and precise: which source, which flaws, after which events.
  const auto mismatch =
      std::mismatch(result.flaws.begin(), result.flaws.end(), full.flaws.begin(), full.flaws.end());
  const std::uint32_t source =
      mismatch.first != result.flaws.end() ? mismatch.first->source : mismatch.second->source;
  const auto of_source = [&](const std::vector<Flaw>& flaws) {
    std::vector<Flaw> out;
    for (const Flaw& flaw : flaws)
      if (flaw.source == source) out.push_back(flaw);
    return out;
  };
  const std::vector<Flaw> incremental = of_source(result.flaws);
  const std::vector<Flaw> expected = of_source(full.flaws);
  const knowledge_sources::GuardedKnowledgeSource* ks =
      source < sources_by_index_.size() ? sources_by_index_[source] : nullptr;
  std::string message = "incremental detection differs from a full detection (cycle " +
                        std::to_string(statistics_.cycles) + ", plan mark " +
                        std::to_string(plan_->mark()) + "): knowledge source '" +
                        (ks ? ks->info().name : "?") + "' has " +
                        std::to_string(incremental.size()) + " flaws kept, " +
                        std::to_string(expected.size()) + " when detected over every step";
  const auto list = [&](const std::vector<Flaw>& from, const std::vector<Flaw>& without,
                        std::string_view what) {
    int shown = 0;
    for (const Flaw& flaw : from) {
      if (std::find(without.begin(), without.end(), flaw) != without.end()) continue;
      if (shown++ == 3) {
        message += "; ...";
        break;
      }
      message += "; " + std::string(what) + " " + key_text(flaw) +
                 (ks ? " '" + ks->describe(*plan_, flaw) + "'" : std::string());
    }
  };
  list(expected, incremental, "missing");
  list(incremental, expected, "stale");
  if (same_set(incremental, expected)) message += "; the same flaws in another order";
  message += "; newest events:";
  const std::size_t events = plan_->events().size();
  for (std::size_t i = events - std::min<std::size_t>(events, 8); i < events; ++i)
    message += " [" + std::to_string(i) + "] " + bb::describe_event(plan_->events()[i]);
  throw std::logic_error(message);
}

std::unique_ptr<Agenda> Scheduler::detect() {
  DetectionResult result = detect_flaws();
  for (PluginFailure& failure : result.failures)
    if (!handle(std::move(failure))) return nullptr;
  return std::make_unique<Agenda>(*plan_, result.flaws, sources_by_index_);
}

}  // namespace ipem::scheduler

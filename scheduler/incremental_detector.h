#pragma once
// Flaw detection driven by blackboard events, as on HEARSAY-II's
// blackboard: each knowledge source's flaws are kept from one detection to
// the next, a source is woken only when an event in its triggers happened
// since, and a source that declares DetectionScope::kAnchors is asked again
// only at the steps its affected_anchors names. The result is always the
// list FlawDetector::detect gives over every step, in the same order.
//
// Undo restores the kept flaws exactly. Every detection is a sync point
// recorded on a trail with the flaw lists it replaced; when the plan has
// been undone below a sync point since (the detector listens to the plan's
// events for that), those syncs are rolled back first, so the flaws are
// again those of the newest sync still on the plan's path, and only the
// events after it are looked at. Best-first search, which undoes to a
// common ancestor and replays fixes down, and chronological backtracking
// pay for the fixes they replay, not for the plan.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "blackboard/plan.h"
#include "knowledge_sources/guard.h"
#include "scheduler/flaw_detector.h"

namespace ipem::scheduler {

class IncrementalDetector {
 public:
  // `plan` and `detector` must outlive it; `sources` (in merge order, as
  // FlawDetector::detect takes them) too.
  IncrementalDetector(blackboard::Plan& plan,
                      std::vector<const knowledge_sources::GuardedKnowledgeSource*> sources,
                      FlawDetector& detector);
  ~IncrementalDetector();
  IncrementalDetector(const IncrementalDetector&) = delete;
  IncrementalDetector& operator=(const IncrementalDetector&) = delete;

  // The flaws of the plan as it is now, as FlawDetector::detect finds them.
  // A failing detect makes this one a full detection (failures and all)
  // and the next one too, until detection succeeds again; a failing
  // affected_anchors detects that source over every step and adds its
  // failure at the end.
  DetectionResult detect();

  // What the detections cost, in calls and steps (never time).
  struct Counters {
    std::uint64_t detections = 0;       // calls of detect()
    std::uint64_t full_detections = 0;  // ... that detected every source over every step
    std::uint64_t sources_woken = 0;    // sources detected again since the last sync
    std::uint64_t sources_whole = 0;    // ... of which over every step
    std::uint64_t steps_detected = 0;   // step ids detected again at anchors
  };
  const Counters& counters() const { return counters_; }

 private:
  struct Cache {
    bool anchored = false;                                      // kept per step
    std::vector<std::vector<knowledge_sources::Flaw>> by_step;  // anchored
    std::vector<knowledge_sources::Flaw> whole;                 // otherwise
  };
  // A flaw list replaced by a sync: `step` of `source`, or (kNoStep) its
  // whole list.
  struct Saved {
    std::uint32_t source = 0;
    blackboard::StepId step = blackboard::kNoStep;
    std::vector<knowledge_sources::Flaw> flaws;
  };
  struct Sync {
    std::size_t mark = 0;  // the plan's mark when it was made
    std::size_t saved_begin = 0;
  };

  DetectionResult full(std::size_t now);
  void rollback();
  // Splits block results of an anchored source into `by_step`; false when
  // a flaw breaks the anchoring promise (key[0] outside the block, or not
  // ascending).
  static bool split(knowledge_sources::StepRange steps, std::vector<knowledge_sources::Flaw>& flaws,
                    std::vector<std::vector<knowledge_sources::Flaw>>& by_step);
  // Replaces what the cache holds for (source, step), saving it, when it
  // differs.
  void replace(std::uint32_t source, blackboard::StepId step,
               std::vector<knowledge_sources::Flaw> flaws);
  std::vector<knowledge_sources::Flaw> cached(std::uint32_t source) const;
  DetectionResult merged() const;

  blackboard::Plan* plan_;
  std::vector<const knowledge_sources::GuardedKnowledgeSource*> sources_;
  FlawDetector* detector_;
  blackboard::Plan::SubscriptionId subscription_ = 0;

  std::vector<Cache> caches_;  // per source
  std::vector<Saved> saved_;
  std::vector<Sync> syncs_;  // syncs_[0]: the full detection everything else is relative to
  bool valid_ = false;
  // The lowest mark the plan has been undone to since the last sync.
  std::size_t low_water_ = 0;
  Counters counters_;
};

}  // namespace ipem::scheduler

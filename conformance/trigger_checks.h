#pragma once
// The checks that a knowledge source's flaws change only with the events it
// declares, the ones the scheduler relies on to keep its flaws between
// cycles (docs/conformance.md):
//   triggers-complete  after every change of a sample plan (changes.h),
//                      each event whose kind is not in info().triggers
//                      leaves detect's flaws as they were;
//   anchors-complete   for a source with DetectionScope::kAnchors, after
//                      every stretch of those events that holds a trigger,
//                      affected_anchors names every step whose flaws
//                      changed, given the flaws from before the stretch.

#include <cstddef>
#include <string>

#include "blackboard/plan.h"
#include "conformance/report.h"
#include "conformance/samples.h"
#include "knowledge_sources/guard.h"

namespace ipem::conformance {

struct TriggerTally {
  std::size_t changes = 0;    // changes applied
  std::size_t events = 0;     // events they made
  std::size_t outside = 0;    // ... of kinds outside the triggers
  std::size_t stretches = 0;  // stretches checked for anchors

  TriggerTally& operator+=(const TriggerTally& other) {
    changes += other.changes;
    events += other.events;
    outside += other.outside;
    stretches += other.stretches;
    return *this;
  }
};

// Runs both checks of `source` on `plan` (sample plan, as built), with up
// to `max_changes` changes; `on` opens every failure ("on 'label': "). The
// plan is as it was afterwards.
void check_triggers(const knowledge_sources::GuardedKnowledgeSource& source,
                    const SampleSet& samples, blackboard::Plan& plan, const std::string& on,
                    std::size_t max_changes, CheckBuilder& triggers, CheckBuilder& anchors,
                    TriggerTally& tally);

}  // namespace ipem::conformance

// triggers-complete and anchors-complete (trigger_checks.h): every change
// of changes.h is applied, then undone event by event to read the flaws
// after each event; for anchors it is applied once more, and every stretch
// from one of its events to its end is put to affected_anchors.

#include "conformance/trigger_checks.h"

#include <algorithm>
#include <map>
#include <optional>
#include <vector>

#include "conformance/changes.h"

namespace ipem::conformance {
namespace {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;

std::optional<std::vector<ks::Flaw>> detect_all(const ks::GuardedKnowledgeSource& source,
                                                const bb::Plan& plan) {
  std::vector<ks::Flaw> flaws;
  // A failing detect is no-exceptions' to report.
  if (source.detect(plan, {0, static_cast<bb::StepId>(plan.step_count())}, flaws))
    return std::nullopt;
  return flaws;
}

std::string key_text(const ks::Flaw& flaw) {
  return "{" + std::to_string(flaw.key[0]) + ", " + std::to_string(flaw.key[1]) + ", " +
         std::to_string(flaw.key[2]) + ", " + std::to_string(flaw.key[3]) + "}";
}

// "flaw {3, 1, 0, 0} appeared" or "... went", for the first difference.
std::string difference(std::vector<ks::Flaw> before, std::vector<ks::Flaw> after) {
  std::sort(before.begin(), before.end());
  std::sort(after.begin(), after.end());
  for (const ks::Flaw& flaw : after)
    if (!std::binary_search(before.begin(), before.end(), flaw))
      return "flaw " + key_text(flaw) + " appeared";
  for (const ks::Flaw& flaw : before)
    if (!std::binary_search(after.begin(), after.end(), flaw))
      return "flaw " + key_text(flaw) + " went";
  return "the same flaws, reported another number of times";
}

std::map<bb::StepId, std::vector<ks::Flaw>> by_anchor(const std::vector<ks::Flaw>& flaws) {
  std::map<bb::StepId, std::vector<ks::Flaw>> out;
  for (const ks::Flaw& flaw : flaws) out[flaw.key[0]].push_back(flaw);
  return out;
}

std::string kinds_text(std::span<const bb::Event> events) {
  bb::EventMask kinds = bb::kNoEvents;
  for (const bb::Event& event : events) kinds |= bb::event_mask(event.kind);
  return bb::describe_event_mask(kinds);
}

}  // namespace

void check_triggers(const ks::GuardedKnowledgeSource& source, const SampleSet& samples,
                    bb::Plan& plan, const std::string& on, std::size_t max_changes,
                    CheckBuilder& triggers, CheckBuilder& anchors, TriggerTally& tally) {
  const ks::KnowledgeSourceInfo& info = source.info();
  const bool anchored = info.detection == ks::DetectionScope::kAnchors;
  const std::size_t mark = plan.mark();
  for (const PlanChange& change : sample_changes(plan, samples, max_changes)) {
    if (!change.apply(plan) || plan.mark() == mark) {
      plan.undo_to(mark);
      continue;
    }
    const std::size_t end = plan.mark();
    const std::vector<bb::Event> events(plan.events().begin() + static_cast<std::ptrdiff_t>(mark),
                                        plan.events().end());
    // flaws[j]: after the first j events of the change.
    std::vector<std::vector<ks::Flaw>> flaws(events.size() + 1);
    bool detected = true;
    for (std::size_t j = events.size();; --j) {
      std::optional<std::vector<ks::Flaw>> found = detect_all(source, plan);
      if (!found) {
        detected = false;
        break;
      }
      flaws[j] = std::move(*found);
      if (j == 0) break;
      plan.undo_to(mark + j - 1);
    }
    plan.undo_to(mark);
    if (!detected) continue;
    ++tally.changes;
    tally.events += events.size();
    for (std::size_t j = 0; j < events.size(); ++j) {
      if (bb::mask_contains(info.triggers, events[j].kind)) continue;
      ++tally.outside;
      std::vector<ks::Flaw> before = flaws[j], after = flaws[j + 1];
      std::sort(before.begin(), before.end());
      std::sort(after.begin(), after.end());
      if (before == after) continue;
      triggers.fail(
          on + "after " + change.name + ", a " + std::string(bb::to_string(events[j].kind)) +
          " event, not in its triggers, changed its flaws: " + difference(flaws[j], flaws[j + 1]));
      break;
    }
    if (!anchored) continue;

    // Again, to ask affected_anchors on the changed plan about every
    // stretch that ends there.
    if (!change.apply(plan) || plan.mark() != end) {
      plan.undo_to(mark);
      continue;
    }
    const auto now = by_anchor(flaws.back());
    for (std::size_t j = 0; j < events.size(); ++j) {
      const std::span<const bb::Event> stretch(events.begin() + static_cast<std::ptrdiff_t>(j),
                                               events.end());
      bb::EventMask kinds = bb::kNoEvents;
      for (const bb::Event& event : stretch) kinds |= bb::event_mask(event.kind);
      if ((kinds & info.triggers) == 0) continue;  // the scheduler would not ask
      ++tally.stretches;
      ks::AnchorSet set;
      if (const auto failure =
              source.affected_anchors(plan, plan.changes_since(mark + j), flaws[j], set)) {
        anchors.fail(on + failure->message());
        break;
      }
      if (set.whole_plan()) continue;
      std::vector<bb::StepId> named(set.steps().begin(), set.steps().end());
      std::sort(named.begin(), named.end());
      const auto then = by_anchor(flaws[j]);
      std::optional<std::string> missed;
      const auto check = [&](bb::StepId step, const std::vector<ks::Flaw>& a,
                             const std::vector<ks::Flaw>& b) {
        if (missed || a == b || std::binary_search(named.begin(), named.end(), step)) return;
        missed = "left out step s" + std::to_string(step) + ", where " + difference(a, b);
      };
      for (const auto& [step, list] : now) {
        const auto it = then.find(step);
        check(step, it == then.end() ? std::vector<ks::Flaw>{} : it->second, list);
      }
      for (const auto& [step, list] : then)
        if (!now.contains(step)) check(step, list, {});
      if (missed) {
        anchors.fail(on + "after " + change.name + ", affected_anchors for the events since " +
                     "the change's event " + std::to_string(j) + " (" + kinds_text(stretch) + ") " +
                     *missed);
        break;
      }
    }
    plan.undo_to(mark);
  }
}

}  // namespace ipem::conformance

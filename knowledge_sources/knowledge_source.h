#pragma once
// The knowledge source interface of plugin API v5: one class of flaws of the
// paper's section 3 (unsupported precondition, unresolved conflict, ...) and
// the fixes that remove them. Detecting flaws, building a flaw's fixes and
// applying one are kept apart, as EUROPA splits flaw manager, handler and
// decision: the scheduler detects in parallel, builds fixes lazily only for
// the flaw its agenda picks, and applies one under a mark it can undo to.
// As on a HEARSAY-II blackboard, the scheduler keeps each source's flaws
// between cycles and wakes a source only on the events in its triggers;
// one that declares DetectionScope::kAnchors is then asked again only at
// the steps its affected_anchors names.

#include <boost/config.hpp>

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "blackboard/events.h"
#include "blackboard/plan.h"
#include "knowledge_sources/options.h"

namespace ipem::knowledge_sources {

// How the scheduler detects a source's flaws again after events in its
// triggers (API v5).
//   kWholePlan  over every step, the safe default: nothing more is asked of
//               the source.
//   kAnchors    only at the steps KnowledgeSource::affected_anchors names,
//               keeping the flaws it found at the other steps. The source
//               promises that every flaw is anchored at step Flaw::key[0]:
//               detect over [first, last) reports exactly the flaws with
//               key[0] in it, in ascending order of key[0] (so a block's
//               flaws are its steps' flaws one after the other).
enum class DetectionScope : std::uint8_t { kWholePlan, kAnchors };

// "whole-plan", "anchors".
constexpr std::string_view to_string(DetectionScope scope) {
  return scope == DetectionScope::kAnchors ? "anchors" : "whole-plan";
}

// What a knowledge source tells the host before any instance exists: the
// listing of `ipem plugins`, the scheduler's triggering and the options its
// factory accepts all come from here.
struct KnowledgeSourceInfo {
  std::string name;         // unique among knowledge sources, e.g. "reduce"
  std::string version;      // of the knowledge source, e.g. "1.0"
  std::string description;  // one paragraph
  std::string flaw_class;   // e.g. "unsupported-precondition"
  // Events that can create or remove its flaws: the scheduler keeps its
  // flaws from one detection to the next and calls detect again only after
  // one of these (an event of another kind must never change what detect
  // reports; the conformance kit checks it, triggers-complete).
  blackboard::EventMask triggers = blackboard::kNoEvents;
  std::vector<OptionSpec> options;
  std::vector<std::string> fix_kinds;  // e.g. {"prior", "parallel", "new"}
  // What the source does on purpose that would otherwise look like a bug
  // (API v4; the conformance kit, docs/conformance.md, reads them): a flaw
  // whose fixes() is empty, a dead end the search must back out of (reduce:
  // a precondition nothing can establish) ...
  bool may_report_dead_ends = false;
  // ... and a fix that, applied, may leave its own flaw in the plan (it
  // only narrows the flaw, and a later fix finishes the work).
  bool fixes_may_keep_flaw = false;
  // (API v5) Where detect runs again after a trigger, see DetectionScope.
  DetectionScope detection = DetectionScope::kWholePlan;

  friend bool operator==(const KnowledgeSourceInfo&, const KnowledgeSourceInfo&) = default;
};

// One flaw. `key` is the knowledge source's own identity of it (e.g. {step,
// precondition}); with `source` it orders flaws deterministically whatever
// the number of detecting threads.
struct Flaw {
  std::uint32_t source = 0;  // set by the host: registry index of the KS
  std::array<std::uint32_t, 4> key{};

  friend bool operator==(const Flaw&, const Flaw&) = default;
  friend auto operator<=>(const Flaw&, const Flaw&) = default;
};

// One alternative for removing a flaw; `data` is the knowledge source's own
// encoding of it (e.g. {producer, effect}). Non-backtrackable fixes are the
// paper's commitments (execution, excising an unsupported range).
struct Fix {
  std::uint32_t kind = 0;  // index into info().fix_kinds
  std::array<std::uint32_t, 6> data{};
  bool backtrackable = true;
  double cost = 0;

  friend bool operator==(const Fix&, const Fix&) = default;
};

// The step ids [first, last) one detect call covers.
struct StepRange {
  blackboard::StepId first = 0;
  blackboard::StepId last = 0;
};

// The steps at which a knowledge source's flaws may have changed
// (KnowledgeSource::affected_anchors), or the whole plan.
class AnchorSet {
 public:
  void add(blackboard::StepId step) { steps_.push_back(step); }
  void add(std::span<const blackboard::StepId> steps) {
    steps_.insert(steps_.end(), steps.begin(), steps.end());
  }
  // Detect over every step again (e.g. for a change the source cannot
  // place).
  void add_whole_plan() { whole_plan_ = true; }
  bool whole_plan() const { return whole_plan_; }
  // As added: in any order, repeats and dead steps allowed.
  std::span<const blackboard::StepId> steps() const { return steps_; }
  void clear() {
    steps_.clear();
    whole_plan_ = false;
  }

 private:
  std::vector<blackboard::StepId> steps_;
  bool whole_plan_ = false;
};

class BOOST_SYMBOL_VISIBLE KnowledgeSource {
 public:
  virtual ~KnowledgeSource();

  virtual const KnowledgeSourceInfo& info() const = 0;

  // Appends the flaws anchored at steps in `steps` (the host splits the step
  // ids across threads). Const, thread-safe and deterministic: the same plan
  // and range always give the same flaws in the same order.
  virtual void detect(const blackboard::Plan& plan, StepRange steps,
                      std::vector<Flaw>& out) const = 0;

  // The alternatives for one flaw, built only for the flaw the agenda picks;
  // empty means unfixable.
  virtual std::vector<Fix> fixes(const blackboard::Plan& plan, const Flaw& flaw) const = 0;

  // Transforms the plan, only through Plan's mutators so that every change
  // is an undoable event. Returns false when the fix no longer applies; the
  // host then undoes to its mark, so a partial change is harmless.
  virtual bool apply(blackboard::Plan& plan, const Flaw& flaw, const Fix& fix) const = 0;

  // One line naming the flaw, for traces and error messages.
  virtual std::string describe(const blackboard::Plan& plan, const Flaw& flaw) const = 0;

  // (API v5; called only for info().detection == kAnchors, and only when
  // some of the events are in info().triggers.) `cached` are the flaws
  // detect reported over every step when the plan was as it was before
  // `changes` (changes.events(), oldest first, led from there to `plan` as
  // it is now). Adds to `anchors` every step at which detect now could
  // report other flaws than `cached` holds for it: a flaw that may have
  // gone (look it up in `cached`) and one that may have come (look for it
  // in `plan`). More steps than needed only cost their detection; fewer
  // are a bug that the conformance kit (anchors-complete) and the
  // scheduler's verification mode (SchedulerOptions::verify_detection)
  // report. Const and deterministic like detect; called on one thread.
  // The default detects over the whole plan.
  virtual void affected_anchors(const blackboard::Plan& plan,
                                const blackboard::PlanChanges& changes,
                                std::span<const Flaw> cached, AnchorSet& anchors) const;
};

// Makes one configured instance; the options were parsed against the info's
// specs by the host. May throw (e.g. on an inconsistent combination).
using KnowledgeSourceFactory =
    std::function<std::unique_ptr<KnowledgeSource>(const OptionValues& options)>;

}  // namespace ipem::knowledge_sources

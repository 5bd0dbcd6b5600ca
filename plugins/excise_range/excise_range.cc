#include "plugins/excise_range/excise_range.h"

#include <sstream>

#include "blackboard/plan_names.h"
#include "knowledge_sources/flaw_classes.h"

namespace ipem::plugins::excise_range {
namespace {

namespace bb = ipem::blackboard;
using knowledge_sources::Fix;
using knowledge_sources::Flaw;
using knowledge_sources::KnowledgeSource;
using knowledge_sources::KnowledgeSourceInfo;
using knowledge_sources::OptionValues;
using knowledge_sources::StepRange;

constexpr double kExciseCost = 0;

bool excisable(const bb::Plan& plan, bb::RangeId range) {
  return plan.range_alive(range) && plan.range_unsupported(range);
}

class ExciseRange final : public KnowledgeSource {
 public:
  ExciseRange() : info_(excise_range_info()) {}

  const KnowledgeSourceInfo& info() const override { return info_; }

  void detect(const bb::Plan& plan, StepRange steps, std::vector<Flaw>& out) const override {
    const auto last = std::min<bb::StepId>(steps.last, static_cast<bb::StepId>(plan.step_count()));
    for (bb::StepId step = steps.first; step < last; ++step) {
      if (!plan.alive(step)) continue;
      for (bb::RangeId r : plan.ranges_consumed_by(step))
        if (excisable(plan, r)) out.push_back(Flaw{0, {step, plan.range(r).precondition, r, 0}});
    }
  }

  // A range from BEGIN is unsupported when its CWD fact goes, or, closed
  // world, when a fact equal to its atom comes and its arguments are bound
  // to that fact's objects; the flaw is anchored at the range's consumer.
  void affected_anchors(const bb::Plan& plan, const bb::PlanChanges& changes,
                        std::span<const Flaw> /*cached*/,
                        knowledge_sources::AnchorSet& anchors) const override {
    for (const std::span<const bb::RangeId> ranges :
         {changes.added_ranges(), changes.removed_ranges()})
      for (bb::RangeId r : ranges) anchors.add(plan.range(r).consumer);
    for (bb::CwdFactId fact : changes.removed_facts())
      for (bb::RangeId r : plan.ranges_from_cwd_fact(fact)) anchors.add(plan.range(r).consumer);
    if (!changes.added_facts().empty())
      for (bb::RangeId r : plan.ranges_produced_by(bb::kBeginStep))
        if (plan.closed_world(r)) anchors.add(plan.range(r).consumer);
    // A closed-world literal that became ground, or no longer is.
    anchors.add(changes.regrouped_steps().ids());
  }

  std::vector<Fix> fixes(const bb::Plan& plan, const Flaw& flaw) const override {
    if (!excisable(plan, flaw.key[2])) return {};
    return {Fix{kExcise, {flaw.key[2]}, false, kExciseCost}};
  }

  bool apply(bb::Plan& plan, const Flaw& flaw, const Fix& fix) const override {
    const bb::RangeId range = flaw.key[2];
    if (fix.kind != kExcise || fix.data[0] != range || !excisable(plan, range)) return false;
    return plan.remove_range(range);
  }

  std::string describe(const bb::Plan& plan, const Flaw& flaw) const override {
    const bb::RangeId range = flaw.key[2];
    std::ostringstream out;
    out << "unsupported range r" << range;
    if (range < plan.range_count() && flaw.key[0] < plan.step_count()) {
      const bb::PlanNamer names(plan);
      out << " " << names.literal(plan.consumed_literal(range)) << " from BEGIN to "
          << names.labelled_step(flaw.key[0]);
    }
    return out.str();
  }

 private:
  KnowledgeSourceInfo info_;
};

}  // namespace

KnowledgeSourceInfo excise_range_info() {
  using bb::EventKind;
  return KnowledgeSourceInfo{
      "excise-range",
      "1.0",
      "Finds the protection ranges from BEGIN that the current world description no longer "
      "supports (paper 3.3.1): the CWD fact they rely on was removed, or, for a negative "
      "precondition supported by the closed world, the atom has appeared. The fix excises the "
      "range and its bindings, a commitment that is never backtracked over, leaving the "
      "consumer's precondition to be supported anew.",
      std::string(knowledge_sources::kUnsupportedRange),
      // A step added binds its arguments as it comes, and its own
      // equalities may ground a closed-world range's literal.
      EventKind::kRangeAdded | EventKind::kRangeRemoved | EventKind::kCwdFactAdded |
          EventKind::kCwdFactRemoved | EventKind::kBindingAdded | EventKind::kBindingsWithdrawn |
          EventKind::kStepAdded,
      {},
      {"excise"},
      /*may_report_dead_ends=*/false,
      /*fixes_may_keep_flaw=*/false,
      knowledge_sources::DetectionScope::kAnchors};
}

knowledge_sources::KnowledgeSourceFactory excise_range_factory() {
  return [](const OptionValues&) { return std::make_unique<ExciseRange>(); };
}

}  // namespace ipem::plugins::excise_range

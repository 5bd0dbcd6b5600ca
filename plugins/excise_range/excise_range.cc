#include "plugins/excise_range/excise_range.h"

#include <sstream>

#include "blackboard/plan_names.h"
#include "plugins/common/flaw_classes.h"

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
      std::string(common::kUnsupportedRange),
      EventKind::kRangeAdded | EventKind::kRangeRemoved | EventKind::kCwdFactAdded |
          EventKind::kCwdFactRemoved | EventKind::kBindingAdded | EventKind::kBindingsWithdrawn,
      {},
      {"excise"}};
}

knowledge_sources::KnowledgeSourceFactory excise_range_factory() {
  return [](const OptionValues&) { return std::make_unique<ExciseRange>(); };
}

}  // namespace ipem::plugins::excise_range

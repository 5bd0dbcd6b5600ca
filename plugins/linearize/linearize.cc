#include "plugins/linearize/linearize.h"

#include <sstream>

#include "blackboard/plan_names.h"
#include "plugins/common/threats.h"

namespace ipem::plugins::linearize {
namespace {

namespace bb = ipem::blackboard;
using knowledge_sources::Fix;
using knowledge_sources::Flaw;
using knowledge_sources::KnowledgeSource;
using knowledge_sources::KnowledgeSourceInfo;
using knowledge_sources::OptionValues;
using knowledge_sources::StepRange;

constexpr double kOrderCost = 1;
constexpr double kSeparateCost = 1;

class Linearize final : public KnowledgeSource {
 public:
  explicit Linearize(const OptionValues& options)
      : info_(linearize_info()),
        possible_(options.get_string("codesignation") == "possible"),
        mode_(possible_ ? common::ThreatCodesignation::kPossible
                        : common::ThreatCodesignation::kNecessary) {}

  const KnowledgeSourceInfo& info() const override { return info_; }

  void detect(const bb::Plan& plan, StepRange steps, std::vector<Flaw>& out) const override {
    const auto last = std::min<bb::StepId>(steps.last, static_cast<bb::StepId>(plan.step_count()));
    if (steps.first >= last) return;
    // The live ranges by protected predicate, ascending, so every clobber
    // candidate meets only the ranges it could threaten.
    std::vector<std::vector<bb::RangeId>> by_predicate(plan.domain().predicates.size());
    for (bb::RangeId r = 0; r < plan.range_count(); ++r)
      if (plan.range_alive(r)) {
        const bb::PredicateId predicate = plan.consumed_literal(r).predicate;
        if (predicate < by_predicate.size()) by_predicate[predicate].push_back(r);
      }
    for (bb::StepId step = steps.first; step < last; ++step) {
      if (!common::can_clobber(plan, step)) continue;
      const std::span<const bb::PlanLiteral> effects = plan.effects(step);
      for (std::uint32_t e = 0; e < effects.size(); ++e) {
        if (effects[e].predicate >= by_predicate.size()) continue;
        for (bb::RangeId r : by_predicate[effects[e].predicate])
          if (threatens(plan, step, e, r)) out.push_back(Flaw{0, {step, e, r, 0}});
      }
    }
  }

  std::vector<Fix> fixes(const bb::Plan& plan, const Flaw& flaw) const override {
    const auto [clobberer, effect, range] = flaw_parts(flaw);
    if (!threatens(plan, clobberer, effect, range)) return {};
    const bb::Range& protection = plan.range(range);
    std::vector<Fix> out;
    if (protection.consumer != bb::kEndStep && plan.possibly_before(protection.consumer, clobberer))
      out.push_back(Fix{kPromote, {protection.consumer, clobberer}, true, kOrderCost});
    if (protection.producer != bb::kBeginStep &&
        plan.possibly_before(clobberer, protection.producer))
      out.push_back(Fix{kDemote, {clobberer, protection.producer}, true, kOrderCost});
    if (possible_) {
      const bb::Codesignation& bindings = plan.bindings();
      const std::span<const bb::VarId> clobbering = plan.effects(clobberer)[effect].args;
      const std::span<const bb::VarId> protected_args = plan.consumed_literal(range).args;
      for (std::uint32_t i = 0; i < clobbering.size(); ++i)
        if (!bindings.necessarily_codesignate(clobbering[i], protected_args[i]))
          out.push_back(Fix{kSeparate, {i, clobbering[i], protected_args[i]}, true, kSeparateCost});
    }
    return out;
  }

  bool apply(bb::Plan& plan, const Flaw& flaw, const Fix& fix) const override {
    const auto [clobberer, effect, range] = flaw_parts(flaw);
    if (!threatens(plan, clobberer, effect, range)) return false;
    const bb::Range& protection = plan.range(range);
    switch (fix.kind) {
      case kPromote:
        return protection.consumer != bb::kEndStep &&
               plan.possibly_before(protection.consumer, clobberer) &&
               plan.add_order(protection.consumer, clobberer);
      case kDemote:
        return protection.producer != bb::kBeginStep &&
               plan.possibly_before(clobberer, protection.producer) &&
               plan.add_order(clobberer, protection.producer);
      case kSeparate: {
        if (!possible_) return false;
        const std::uint32_t position = fix.data[0];
        const std::span<const bb::VarId> clobbering = plan.effects(clobberer)[effect].args;
        if (position >= clobbering.size()) return false;
        return plan.separate(clobbering[position], plan.consumed_literal(range).args[position],
                             bb::range_owner(range));
      }
      default:
        return false;
    }
  }

  std::string describe(const bb::Plan& plan, const Flaw& flaw) const override {
    const auto [clobberer, effect, range] = flaw_parts(flaw);
    std::ostringstream out;
    out << "unresolved conflict: ";
    if (clobberer < plan.step_count() && effect < plan.effects(clobberer).size() &&
        range < plan.range_count()) {
      const bb::PlanNamer names(plan);
      const bb::Range& protection = plan.range(range);
      out << names.labelled_step(clobberer) << " effect " << effect << " "
          << names.literal(plan.effects(clobberer)[effect]) << " threatens range r" << range << " "
          << names.literal(plan.consumed_literal(range)) << " from s" << protection.producer
          << " to s" << protection.consumer;
    } else {
      out << "s" << clobberer << " effect " << effect << " threatens range r" << range;
    }
    return out.str();
  }

 private:
  struct FlawParts {
    bb::StepId clobberer;
    std::uint32_t effect;
    bb::RangeId range;
  };
  static FlawParts flaw_parts(const Flaw& flaw) { return {flaw.key[0], flaw.key[1], flaw.key[2]}; }

  // The shared definition (plugins/common/threats.h), so that execute and
  // extend-range see exactly the conflicts linearize resolves.
  bool threatens(const bb::Plan& plan, bb::StepId clobberer, std::uint32_t effect,
                 bb::RangeId range) const {
    return common::threatens(plan, clobberer, effect, range, mode_);
  }

  KnowledgeSourceInfo info_;
  bool possible_;
  common::ThreatCodesignation mode_;
};

}  // namespace

KnowledgeSourceInfo linearize_info() {
  using bb::EventKind;
  return KnowledgeSourceInfo{
      "linearize",
      "1.0",
      "Finds steps that may clobber a protection range: an effect of the opposite sign whose "
      "atom necessarily codesignates with the protected literal (the paper's definition, 3.2.2; "
      "or possibly, TWEAK's), from a step that may fall between the range's producer and "
      "consumer. Fixes order the step after the consumer (promote) or before the producer "
      "(demote), or with possible codesignation also separate one argument pair (separate).",
      "unresolved-conflict",
      EventKind::kStepAdded | EventKind::kStepRemoved | EventKind::kOrderAdded |
          EventKind::kOrderRemoved | EventKind::kBindingAdded | EventKind::kSeparationAdded |
          EventKind::kBindingsWithdrawn | EventKind::kRangeAdded | EventKind::kRangeRemoved |
          EventKind::kStepStateChanged | EventKind::kStepExpanded,
      {knowledge_sources::enum_option(
          "codesignation", {"necessary", "possible"}, "necessary",
          "When an effect's atom clobbers a protected literal: when they necessarily "
          "codesignate (the paper), or when they possibly do (TWEAK; adds the separate fix).")},
      {"promote", "demote", "separate"},
      /*may_report_dead_ends=*/true};
}

knowledge_sources::KnowledgeSourceFactory linearize_factory() {
  return [](const OptionValues& options) { return std::make_unique<Linearize>(options); };
}

}  // namespace ipem::plugins::linearize

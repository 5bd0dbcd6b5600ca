#include "plugins/linearize/linearize.h"

#include <algorithm>
#include <span>
#include <sstream>

#include "blackboard/plan_names.h"
#include "plugins/common/literal_match.h"
#include "plugins/common/threats.h"

namespace ipem::plugins::linearize {
namespace {

namespace bb = ipem::blackboard;
using knowledge_sources::AnchorSet;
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
    // candidate meets only the ranges it could threaten; only for the
    // predicates the block's effects have, so that a block of one step
    // (detection at anchors) costs one pass over the ranges.
    std::vector<bool> wanted(plan.domain().predicates.size(), false);
    bool any = false;
    for (bb::StepId step = steps.first; step < last; ++step)
      if (common::can_clobber(plan, step))
        for (const bb::PlanLiteral& effect : plan.effects(step))
          if (effect.predicate < wanted.size()) {
            wanted[effect.predicate] = true;
            any = true;
          }
    if (!any) return;
    // Each range with what the test below reads of it, read once per block,
    // with the constants its arguments are bound to (common::BoundArguments).
    const bb::Codesignation& bindings = plan.bindings();
    struct Protected {
      bb::RangeId id;
      bb::StepId producer;
      bb::StepId consumer;
      bb::PlanLiteral literal;
      common::BoundArguments bound;
    };
    std::vector<std::vector<Protected>> by_predicate(wanted.size());
    for (bb::RangeId r = 0; r < plan.range_count(); ++r)
      if (plan.range_alive(r)) {
        const bb::PlanLiteral literal = plan.consumed_literal(r);
        if (literal.predicate < by_predicate.size() && wanted[literal.predicate])
          by_predicate[literal.predicate].push_back(
              {r, plan.range(r).producer, plan.range(r).consumer, literal,
               common::BoundArguments(bindings, literal.args)});
      }
    // common::threatens, its tests reordered: the sign, the constants, then
    // the two order bits, which rule out most pairs of a plan ordered as far
    // as its ranges need, and only then the codesignation.
    for (bb::StepId step = steps.first; step < last; ++step) {
      if (!common::can_clobber(plan, step)) continue;
      const std::span<const bb::PlanLiteral> effects = plan.effects(step);
      for (std::uint32_t e = 0; e < effects.size(); ++e) {
        const bb::PlanLiteral& effect = effects[e];
        if (effect.predicate >= by_predicate.size()) continue;
        const common::BoundArguments bound(bindings, effect.args);
        for (const Protected& range : by_predicate[effect.predicate])
          if (range.literal.positive != effect.positive &&
              range.literal.args.size() == effect.args.size() && !bound.apart_from(range.bound) &&
              step != range.producer && step != range.consumer &&
              plan.possibly_before(range.producer, step) &&
              plan.possibly_before(step, range.consumer) &&
              common::literal_clobbers(bindings, effect, range.literal, mode_))
            out.push_back(Flaw{0, {step, e, range.id, 0}});
      }
    }
  }

  // A threat (A, e, R) depends on A itself (alive, primitive, not timed
  // out), on A's orders to R's producer and consumer (a pair that gains an
  // order has both ends in ordered_steps, one that loses it in
  // unordered_steps), on the codesignation of A's effect with R's literal
  // (classes regrouped under the narrow reading; any answer under the
  // possible one) and on R being alive.
  void affected_anchors(const bb::Plan& plan, const bb::PlanChanges& changes,
                        std::span<const Flaw> cached, AnchorSet& anchors) const override {
    // A new threat comes only through an argument that may bring one; one
    // may go through any rebound argument (common::ReboundArguments; read
    // possibly, anchoring every step a withdrawal rebinds through constants
    // was most of linearize's work in a repair).
    const common::ReboundArguments bound(plan, changes, mode_);
    // Detected again whole: steps changed themselves, steps that lost an
    // order (a threat may come on any range they may now fall inside) and
    // steps whose arguments were rebound so that they may threaten more.
    anchors.add(changes.changed_steps().ids());
    anchors.add(changes.unordered_steps().ids());
    for (const bb::StepId step : bound.steps().ids())
      if (bound.step_may_bring(step)) anchors.add(step);
    const std::span<const bb::RangeId> removed = changes.removed_ranges();
    // Threats that may have gone: from a step now ordered with the range's
    // producer or consumer, or rebound, on a range removed, or on a literal
    // rebound.
    for (const Flaw& flaw : cached) {
      const auto [clobberer, effect, range] = flaw_parts(flaw);
      const bb::Range& protection = plan.range(range);
      if ((changes.ordered_steps().contains(clobberer) &&
           (changes.order_changed(clobberer, protection.producer) ||
            changes.order_changed(clobberer, protection.consumer))) ||
          std::binary_search(removed.begin(), removed.end(), range) ||
          bound.steps().contains(clobberer) || bound.rebound(plan.consumed_literal(range)))
        anchors.add(clobberer);
    }
    // Threats that may have come: on a range added, or whose literal was
    // rebound; every step that threatens it now.
    std::vector<bb::RangeId> scan;
    for (bb::RangeId r : changes.added_ranges())
      if (plan.range_alive(r)) scan.push_back(r);
    if (!bound.empty())
      for (bb::RangeId r = 0; r < plan.range_count(); ++r)
        if (plan.range_alive(r) && bound.may_bring(plan.consumed_literal(r))) scan.push_back(r);
    if (scan.empty()) return;
    std::sort(scan.begin(), scan.end());
    scan.erase(std::unique(scan.begin(), scan.end()), scan.end());
    const common::ClobberIndex index(plan);
    for (bb::RangeId r : scan)
      for (const auto& [step, effect] : index.candidates(plan.consumed_literal(r)))
        if (threatens(plan, step, effect, r)) anchors.add(step);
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
          EventKind::kStepStateChanged | EventKind::kStepExpanded |
          // An Ivar codesignates with no constant until it is settled: a
          // possible clobber may appear then.
          EventKind::kIvarSettled,
      {knowledge_sources::agreeing(
          knowledge_sources::enum_option(
              "codesignation", {"necessary", "possible"}, "necessary",
              "When an effect's atom clobbers a protected literal: when they necessarily "
              "codesignate (the paper), or when they possibly do (TWEAK; adds the separate fix)."),
          std::string(common::kConflictReadingAgreement))},
      {"promote", "demote", "separate"},
      /*may_report_dead_ends=*/true,
      /*fixes_may_keep_flaw=*/false,
      knowledge_sources::DetectionScope::kAnchors};
}

knowledge_sources::KnowledgeSourceFactory linearize_factory() {
  return [](const OptionValues& options) { return std::make_unique<Linearize>(options); };
}

}  // namespace ipem::plugins::linearize

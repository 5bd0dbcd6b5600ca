#include "plugins/common/threats.h"

#include <algorithm>
#include <bit>

#include "plugins/common/literal_match.h"

namespace ipem::plugins::common {

namespace bb = ipem::blackboard;

bool literal_clobbers(const bb::Codesignation& bindings, const bb::PlanLiteral& effect,
                      const bb::PlanLiteral& protected_literal, ThreatCodesignation mode) {
  if (effect.predicate != protected_literal.predicate ||
      effect.positive == protected_literal.positive ||
      effect.args.size() != protected_literal.args.size())
    return false;
  return mode == ThreatCodesignation::kPossible
             ? possibly_codesignate_all(bindings, effect.args, protected_literal.args)
             : necessarily_codesignate_all(bindings, effect.args, protected_literal.args);
}

bool threatens(const bb::Plan& plan, bb::StepId clobberer, std::uint32_t effect, bb::RangeId range,
               ThreatCodesignation mode) {
  if (!can_clobber(plan, clobberer) || !plan.range_alive(range) ||
      effect >= plan.effects(clobberer).size())
    return false;
  const bb::Range& protection = plan.range(range);
  if (clobberer == protection.producer || clobberer == protection.consumer) return false;
  // The cheap literal test first: most effects have another predicate.
  if (!literal_clobbers(plan.bindings(), plan.effects(clobberer)[effect],
                        plan.consumed_literal(range), mode))
    return false;
  return plan.possibly_before(protection.producer, clobberer) &&
         plan.possibly_before(clobberer, protection.consumer);
}

std::optional<bb::StepId> first_threat(const bb::Plan& plan, bb::RangeId range,
                                       ThreatCodesignation mode,
                                       std::span<const bb::StepId> ignoring) {
  if (!plan.range_alive(range)) return std::nullopt;
  const bb::PlanLiteral literal = plan.consumed_literal(range);
  // A literal no action can undo (in-city, a static fact) has no threat:
  // a third of logistics' ranges, each a scan of the plan otherwise.
  if (!plan.has_effect_of(literal.predicate, !literal.positive)) return std::nullopt;
  const bb::Range& protection = plan.range(range);
  const std::span<const std::uint64_t> before = plan.orders().predecessor_bits(protection.producer);
  const std::span<const std::uint64_t> after = plan.orders().successor_bits(protection.consumer);
  const std::size_t steps = plan.step_count();
  // Words and bits ascending: the first step found is the lowest.
  for (std::size_t w = 0; w < before.size(); ++w)
    for (std::uint64_t window = ~(before[w] | after[w]); window != 0; window &= window - 1) {
      const auto step = static_cast<bb::StepId>(w * 64 + std::countr_zero(window));
      if (step >= steps) return std::nullopt;
      if (step == protection.producer || step == protection.consumer || !can_clobber(plan, step) ||
          std::binary_search(ignoring.begin(), ignoring.end(), step))
        continue;
      for (const bb::PlanLiteral& effect : plan.effects(step))
        if (literal_clobbers(plan.bindings(), effect, literal, mode)) return step;
    }
  return std::nullopt;
}

bool range_threatened(const bb::Plan& plan, bb::RangeId range, ThreatCodesignation mode,
                      std::span<const bb::StepId> ignoring) {
  return first_threat(plan, range, mode, ignoring).has_value();
}

bool threatens_range(const bb::Plan& plan, bb::StepId step, bb::RangeId range,
                     ThreatCodesignation mode) {
  if (step >= plan.step_count() || !can_clobber(plan, step) || !plan.range_alive(range))
    return false;
  const bb::Range& protection = plan.range(range);
  if (step == protection.producer || step == protection.consumer ||
      !plan.possibly_before(protection.producer, step) ||
      !plan.possibly_before(step, protection.consumer))
    return false;
  const bb::PlanLiteral literal = plan.consumed_literal(range);
  for (const bb::PlanLiteral& effect : plan.effects(step))
    if (literal_clobbers(plan.bindings(), effect, literal, mode)) return true;
  return false;
}

ReboundArguments::ReboundArguments(const bb::Plan& plan, const bb::PlanChanges& changes,
                                   ThreatCodesignation mode)
    : plan_(&plan),
      nodes_(mode == ThreatCodesignation::kPossible ? &changes.rebound_nodes()
                                                    : &changes.regrouped_nodes()),
      steps_(mode == ThreatCodesignation::kPossible ? &changes.rebound_steps()
                                                    : &changes.regrouped_steps()),
      open_only_(mode == ThreatCodesignation::kPossible &&
                 (changes.kinds() & bb::event_mask(bb::EventKind::kIvarSettled)) == 0) {}

bool ReboundArguments::rebound(const bb::PlanLiteral& literal) const {
  return std::any_of(literal.args.begin(), literal.args.end(),
                     [&](bb::VarId node) { return rebound(node); });
}

bool ReboundArguments::may_bring(const bb::PlanLiteral& literal) const {
  return std::any_of(literal.args.begin(), literal.args.end(),
                     [&](bb::VarId node) { return may_bring(node); });
}

bool ReboundArguments::step_may_bring(bb::StepId step) const {
  if (step >= plan_->step_count()) return false;
  const std::span<const bb::VarId> args = plan_->args(step);
  return std::any_of(args.begin(), args.end(), [&](bb::VarId node) { return may_bring(node); });
}

bool involved_in_threat(const bb::Plan& plan, bb::StepId step, ThreatCodesignation mode) {
  if (!plan.alive(step)) return false;
  // As the clobberer: threatens() over every range.
  if (can_clobber(plan, step)) {
    const std::span<const bb::PlanLiteral> effects = plan.effects(step);
    // The literal's predicate and sign first: a step's few effects rule out
    // most ranges before any order is read.
    const auto may_clobber = [&](const bb::PlanLiteral& literal) {
      return std::any_of(effects.begin(), effects.end(), [&](const bb::PlanLiteral& effect) {
        return effect.predicate == literal.predicate && effect.positive != literal.positive;
      });
    };
    for (bb::RangeId r = 0; r < plan.range_count(); ++r) {
      if (!plan.range_alive(r)) continue;
      const bb::PlanLiteral literal = plan.consumed_literal(r);
      if (!may_clobber(literal)) continue;
      const bb::Range& protection = plan.range(r);
      if (step == protection.producer || step == protection.consumer ||
          !plan.possibly_before(protection.producer, step) ||
          !plan.possibly_before(step, protection.consumer))
        continue;
      for (const bb::PlanLiteral& effect : effects)
        if (literal_clobbers(plan.bindings(), effect, literal, mode)) return true;
    }
  }
  for (bb::RangeId r : plan.ranges_produced_by(step))
    if (range_threatened(plan, r, mode)) return true;
  for (bb::RangeId r : plan.ranges_consumed_by(step))
    if (range_threatened(plan, r, mode)) return true;
  return false;
}

ClobberIndex::ClobberIndex(const bb::Plan& plan) : by_key_(2 * plan.domain().predicates.size()) {
  for (bb::StepId step = 0; step < plan.step_count(); ++step) {
    if (!can_clobber(plan, step)) continue;
    const std::span<const bb::PlanLiteral> effects = plan.effects(step);
    for (std::uint32_t e = 0; e < effects.size(); ++e) {
      // A negative effect clobbers a positive literal, and the other way.
      const std::size_t key = 2 * std::size_t{effects[e].predicate} + (effects[e].positive ? 0 : 1);
      if (key < by_key_.size()) by_key_[key].emplace_back(step, e);
    }
  }
}

std::span<const std::pair<bb::StepId, std::uint32_t>> ClobberIndex::candidates(
    const bb::PlanLiteral& protected_literal) const {
  const std::size_t key =
      2 * std::size_t{protected_literal.predicate} + (protected_literal.positive ? 1 : 0);
  if (key >= by_key_.size()) return {};
  return by_key_[key];
}

}  // namespace ipem::plugins::common

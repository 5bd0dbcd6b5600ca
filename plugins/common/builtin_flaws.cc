#include "plugins/common/builtin_flaws.h"

#include <algorithm>

#include "plugins/common/literal_match.h"
#include "plugins/common/task_effects.h"

namespace ipem::plugins::common {

namespace bb = ipem::blackboard;

bool awaits_expansion(const bb::Plan& plan, const knowledge_sources::Flaw& flaw,
                      bool any_compound) {
  const bb::StepId consumer = precondition_consumer(flaw);
  if (consumer >= plan.step_count() || flaw.key[1] >= plan.preconditions(consumer).size())
    return false;
  const bb::PlanLiteral& literal = plan.preconditions(consumer)[flaw.key[1]];
  std::shared_ptr<const TaskEffects> effects;  // looked up only for a plan with compounds
  for (bb::StepId s = 0; s < plan.step_count(); ++s) {
    if (!plan.alive(s) || plan.kind(s) != bb::StepKind::kCompound ||
        !plan.possibly_before(s, consumer))
      continue;
    // A compound on an unsensed Ivar is itself held until sensing
    // (awaits_sensing), and the sensing action may be what needs this
    // precondition: wait for it only when it may really produce the literal.
    const auto args = plan.args(s);
    const bool awaits_sensing = std::any_of(
        args.begin(), args.end(), [&](bb::VarId node) { return plan.bindings().is_ivar(node); });
    if (any_compound && !awaits_sensing) return true;
    if (!effects) effects = shared_task_effects(plan.task());
    if (effects->may_produce(plan.schema(s), literal.predicate, literal.positive)) return true;
  }
  return false;
}

bool awaits_sensing(const bb::Plan& plan, const knowledge_sources::AgendaEntry& task) {
  const knowledge_sources::Flaw& flaw = task.flaw();
  const auto any_ivar = [&](std::span<const bb::VarId> args) {
    return std::any_of(args.begin(), args.end(),
                       [&](bb::VarId node) { return plan.bindings().is_ivar(node); });
  };
  if (task.flaw_class() == knowledge_sources::kUnexpandedAction) {
    const bb::StepId step = flaw.key[0];
    return step < plan.step_count() && plan.alive(step) && any_ivar(plan.args(step));
  }
  return false;
}

bool conflict_is_possible_only(const bb::Plan& plan, const knowledge_sources::Flaw& flaw) {
  const bb::StepId clobberer = flaw.key[0];
  const std::uint32_t effect = flaw.key[1];
  const bb::RangeId range = flaw.key[2];
  if (clobberer >= plan.step_count() || effect >= plan.effects(clobberer).size() ||
      !plan.range_alive(range))
    return false;
  return !necessarily_codesignate_all(plan.bindings(), plan.effects(clobberer)[effect].args,
                                      plan.consumed_literal(range).args);
}

}  // namespace ipem::plugins::common

#include "plugins/reduce/reduce.h"

#include <algorithm>
#include <memory>
#include <sstream>

#include "blackboard/plan_names.h"
#include "plugins/common/builtin_flaws.h"
#include "plugins/common/literal_match.h"
#include "plugins/common/task_effects.h"
#include "plugins/reduce/closed_world.h"
#include "plugins/reduce/reachability.h"

namespace ipem::plugins::reduce {
namespace {

namespace bb = ipem::blackboard;
using knowledge_sources::AnchorSet;
using knowledge_sources::Fix;
using knowledge_sources::Flaw;
using knowledge_sources::KnowledgeSource;
using knowledge_sources::KnowledgeSourceInfo;
using knowledge_sources::OptionValues;
using knowledge_sources::StepRange;

constexpr double kPriorCost = 0;
constexpr double kParallelCost = 1;
constexpr double kNewCost = 2;

// Steps whose preconditions still have to be supported.
bool is_consumer(const bb::Plan& plan, bb::StepId step) {
  if (!plan.alive(step)) return false;
  const bb::StepKind kind = plan.kind(step);
  return kind == bb::StepKind::kEnd ||
         (kind == bb::StepKind::kPrimitive && plan.state(step) == bb::StepState::kUnexecuted);
}

bool supported(const bb::Plan& plan, bb::StepId consumer, std::uint32_t precondition) {
  for (bb::RangeId r : plan.ranges_consumed_by(consumer))
    if (plan.range_alive(r) && plan.range(r).precondition == precondition) return true;
  return false;
}

bool unsupported(const bb::Plan& plan, bb::StepId consumer, std::uint32_t precondition) {
  return is_consumer(plan, consumer) && precondition < plan.preconditions(consumer).size() &&
         !supported(plan, consumer, precondition);
}

// A new step cannot come before a step that has started (executing) or
// finished (timed out): those are in the past. Orders it after each of them.
bool order_after_the_past(bb::Plan& plan, bb::StepId step) {
  for (bb::StepId past : plan.live_steps())
    if (past != bb::kBeginStep && past != step && plan.kind(past) == bb::StepKind::kPrimitive &&
        plan.state(past) != bb::StepState::kUnexecuted && !plan.add_order(past, step))
      return false;
  return true;
}

class Reduce final : public KnowledgeSource {
 public:
  explicit Reduce(const OptionValues& options)
      : info_(reduce_info()),
        prune_unreachable_(options.get_bool("prune-unreachable")),
        new_in_htn_(options.get_bool("new-in-htn")) {}

  const KnowledgeSourceInfo& info() const override { return info_; }

  void detect(const bb::Plan& plan, StepRange steps, std::vector<Flaw>& out) const override {
    const auto last = std::min<bb::StepId>(steps.last, static_cast<bb::StepId>(plan.step_count()));
    // Without `new` (an HTN problem) an expansion is the only source of new
    // producers, so while a compound step that may produce the precondition
    // may still come before its consumer, the fixes below are not all the
    // precondition will ever have: committing to one, or calling none a
    // dead end, would lose plans under any strategy. Such a precondition is
    // not a flaw yet; it becomes one once those compounds are expanded.
    // (The check scans the steps per precondition: done only while some
    // compound step is live, not once every task is expanded.)
    bool fixes_may_grow = false;
    if (!new_allowed(plan))
      for (bb::StepId s = 0; s < plan.step_count() && !fixes_may_grow; ++s)
        fixes_may_grow = plan.alive(s) && plan.kind(s) == bb::StepKind::kCompound;
    std::vector<bool> covered;
    for (bb::StepId step = steps.first; step < last; ++step) {
      if (!is_consumer(plan, step)) continue;
      covered.assign(plan.preconditions(step).size(), false);
      for (bb::RangeId r : plan.ranges_consumed_by(step))
        if (plan.range_alive(r) && plan.range(r).precondition < covered.size())
          covered[plan.range(r).precondition] = true;
      for (std::uint32_t i = 0; i < covered.size(); ++i) {
        if (covered[i]) continue;
        const Flaw flaw{0, {step, i, 0, 0}};
        if (fixes_may_grow && common::awaits_expansion(plan, flaw, /*any_compound=*/false))
          continue;
        out.push_back(flaw);
      }
    }
  }

  // A flaw is a precondition of a consumer (its own record) that no live
  // range it consumes supports; without `new` fixes (an HTN problem) it is
  // also held while a compound step that may produce it may come before
  // its consumer, which depends on the compounds and their orders.
  void affected_anchors(const bb::Plan& plan, const bb::PlanChanges& changes,
                        std::span<const Flaw> cached, AnchorSet& anchors) const override {
    anchors.add(changes.changed_steps().ids());
    for (const std::span<const bb::RangeId> ranges :
         {changes.added_ranges(), changes.removed_ranges()})
      for (bb::RangeId r : ranges) anchors.add(plan.range(r).consumer);
    if (new_allowed(plan)) return;
    std::vector<bb::StepId> compounds;
    for (bb::StepId s = 0; s < plan.step_count(); ++s)
      if (plan.alive(s) && plan.kind(s) == bb::StepKind::kCompound) compounds.push_back(s);
    // A consumer whose order to a live compound changed (both are among
    // the steps reordered).
    if (!compounds.empty())
      for (const bb::IdSet* reordered : {&changes.ordered_steps(), &changes.unordered_steps()})
        for (bb::StepId consumer : reordered->ids())
          if (is_consumer(plan, consumer) &&
              std::any_of(compounds.begin(), compounds.end(),
                          [&](bb::StepId k) { return changes.order_changed(k, consumer); }))
            anchors.add(consumer);
    std::shared_ptr<const common::TaskEffects> effects;
    for (bb::StepId k : changes.changed_steps().ids()) {
      if (plan.kind(k) != bb::StepKind::kCompound) continue;
      if (!effects) effects = common::shared_task_effects(plan.task());
      const auto produces = [&](bb::StepId consumer, std::uint32_t precondition) {
        const bb::PlanLiteral& literal = plan.preconditions(consumer)[precondition];
        return effects->may_produce(plan.schema(k), literal.predicate, literal.positive);
      };
      if (plan.alive(k)) {
        // A compound added may hold a precondition from now on.
        for (const Flaw& flaw : cached)
          if (produces(flaw.key[0], flaw.key[1])) anchors.add(flaw.key[0]);
        continue;
      }
      // A compound expanded or removed holds nothing any more.
      for (bb::StepId consumer = 0; consumer < plan.step_count(); ++consumer) {
        if (!is_consumer(plan, consumer)) continue;
        for (std::uint32_t i = 0; i < plan.preconditions(consumer).size(); ++i)
          if (!supported(plan, consumer, i) && produces(consumer, i)) {
            anchors.add(consumer);
            break;
          }
      }
    }
  }

  std::vector<Fix> fixes(const bb::Plan& plan, const Flaw& flaw) const override {
    const bb::StepId consumer = flaw.key[0];
    const std::uint32_t precondition = flaw.key[1];
    if (!unsupported(plan, consumer, precondition)) return {};
    const bb::PlanLiteral needed = plan.preconditions(consumer)[precondition];
    const bb::Codesignation& bindings = plan.bindings();
    std::vector<Fix> out;

    // Candidates bound to other objects than the precondition go first, by
    // comparing integers (common::BoundArguments).
    const common::BoundArguments bound(bindings, needed.args);
    if (needed.positive) {
      for (bb::CwdFactId f = 0; f < plan.cwd_slot_count(); ++f) {
        if (!plan.cwd_fact_alive(f)) continue;
        const bb::GroundAtom& fact = plan.cwd_fact(f);
        if (fact.predicate == needed.predicate &&
            !bound.apart_from(common::BoundArguments::of_objects(fact.args)) &&
            common::possibly_codesignate_all(bindings, fact.args, needed.args))
          out.push_back(Fix{kPrior, {bb::kBeginStep, f}, true, kPriorCost});
      }
    } else {
      closed_world_fixes(plan, consumer, precondition, kPrior, out);
    }

    std::vector<Fix> parallel;
    for (bb::StepId producer : plan.live_steps()) {
      if (producer == consumer || !common::can_produce(plan, producer) ||
          !plan.possibly_before(producer, consumer))
        continue;
      const bool prior = plan.necessarily_before(producer, consumer);
      const std::span<const bb::PlanLiteral> effects = plan.effects(producer);
      for (std::uint32_t e = 0; e < effects.size(); ++e) {
        if (!common::same_kind(effects[e], needed) ||
            bound.apart_from(common::BoundArguments(bindings, effects[e].args)) ||
            !common::possibly_codesignate_all(bindings, effects[e].args, needed.args))
          continue;
        if (prior) {
          out.push_back(Fix{kPrior, {producer, e}, true, kPriorCost});
        } else {
          parallel.push_back(Fix{kParallel, {producer, e}, true, kParallelCost});
        }
      }
    }
    out.insert(out.end(), parallel.begin(), parallel.end());

    if (new_allowed(plan)) {
      const bb::Domain& domain = plan.domain();
      const std::shared_ptr<const RelaxedReachability> reachability =
          prune_unreachable_ ? reachability_.get(plan.task()) : nullptr;
      for (bb::ActionId a = 0; a < domain.actions.size(); ++a) {
        if (reachability && !reachability->reachable(a)) continue;
        const bb::ActionSchema& action = domain.actions[a];
        for (std::uint32_t e = 0; e < action.effects.size(); ++e) {
          const bb::Literal& effect = action.effects[e];
          if (effect.atom.predicate == needed.predicate && effect.positive == needed.positive &&
              common::fresh_terms_could_match(plan, action.parameters, effect.atom.args,
                                              needed.args))
            out.push_back(Fix{kNew, {a, e}, true, kNewCost});
        }
      }
    }
    return out;
  }

  bool apply(bb::Plan& plan, const Flaw& flaw, const Fix& fix) const override {
    const bb::StepId consumer = flaw.key[0];
    const std::uint32_t precondition = flaw.key[1];
    if (!unsupported(plan, consumer, precondition)) return false;
    const std::uint32_t producer = fix.data[0];
    const std::uint32_t effect = fix.data[1];
    switch (fix.kind) {
      case kPrior:
        if (producer == bb::kBeginStep) {
          if (effect == bb::kClosedWorldEffect)
            return apply_closed_world(plan, consumer, precondition, fix.data[2], fix.data[3]);
          return plan.add_range(bb::kBeginStep, effect, consumer, precondition).has_value();
        }
        if (!common::can_produce(plan, producer) || !plan.necessarily_before(producer, consumer))
          return false;
        return plan.add_range(producer, effect, consumer, precondition).has_value();
      case kParallel:
        if (!common::can_produce(plan, producer) || producer == consumer ||
            !plan.possibly_before(producer, consumer) || !plan.add_order(producer, consumer))
          return false;
        return plan.add_range(producer, effect, consumer, precondition).has_value();
      case kNew: {
        if (!new_allowed(plan)) return false;
        const std::optional<bb::StepId> step = plan.add_primitive_step(producer);
        return step && order_after_the_past(plan, *step) &&
               plan.add_range(*step, effect, consumer, precondition).has_value();
      }
      default:
        return false;
    }
  }

  std::string describe(const bb::Plan& plan, const Flaw& flaw) const override {
    const bb::StepId consumer = flaw.key[0];
    const std::uint32_t precondition = flaw.key[1];
    std::ostringstream out;
    out << "unsupported precondition " << precondition;
    if (consumer < plan.step_count()) {
      const bb::PlanNamer names(plan);
      if (precondition < plan.preconditions(consumer).size())
        out << " " << names.literal(plan.preconditions(consumer)[precondition]);
      out << " of " << names.labelled_step(consumer);
    } else {
      out << " of s" << consumer;
    }
    return out.str();
  }

 private:
  bool new_allowed(const bb::Plan& plan) const { return new_in_htn_ || !plan.problem().has_htn; }

  KnowledgeSourceInfo info_;
  bool prune_unreachable_;
  bool new_in_htn_;
  ReachabilityCache reachability_;
};

}  // namespace

KnowledgeSourceInfo reduce_info() {
  using bb::EventKind;
  return KnowledgeSourceInfo{
      "reduce",
      "1.0",
      "Finds the preconditions of END and of unexecuted primitive steps that no protection "
      "range supports (paper 3.2.1) and supports them by simple establishment: on a producer "
      "necessarily before the consumer (prior: an earlier step's effect, a CWD fact, or for a "
      "negative precondition the closed world at BEGIN), on one possibly before it, which is "
      "then ordered before it (parallel), or on a new step of any action with a matching "
      "effect (new).",
      "unsupported-precondition",
      // Orders and expansions too: without `new` fixes a precondition is
      // held while a compound step that may produce it may come before its
      // consumer (common::awaits_expansion). No bindings: that test asks
      // only about the literal's predicate and sign.
      EventKind::kStepAdded | EventKind::kStepRemoved | EventKind::kRangeAdded |
          EventKind::kRangeRemoved | EventKind::kStepStateChanged | EventKind::kOrderAdded |
          EventKind::kOrderRemoved | EventKind::kStepExpanded,
      {knowledge_sources::bool_option(
           "prune-unreachable", true,
           "Leave out new steps of actions no instance of which is reachable from the initial "
           "state when deletes are ignored (computed once per task by grounding)."),
       knowledge_sources::bool_option(
           "new-in-htn", false,
           "Offer new steps also in problems with an initial task network, where a solution "
           "should hold only the actions its decomposition yields.")},
      {"prior", "parallel", "new"},
      /*may_report_dead_ends=*/true,
      /*fixes_may_keep_flaw=*/false,
      knowledge_sources::DetectionScope::kAnchors};
}

knowledge_sources::KnowledgeSourceFactory reduce_factory() {
  return [](const OptionValues& options) { return std::make_unique<Reduce>(options); };
}

}  // namespace ipem::plugins::reduce

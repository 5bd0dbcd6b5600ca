#include "plugins/execute/execute.h"

#include <algorithm>
#include <bit>
#include <sstream>

#include "blackboard/plan_names.h"
#include "knowledge_sources/flaw_classes.h"
#include "plugins/common/threats.h"

namespace ipem::plugins::execute {
namespace {

namespace bb = ipem::blackboard;
using common::ThreatCodesignation;
using knowledge_sources::AnchorSet;
using knowledge_sources::Fix;
using knowledge_sources::Flaw;
using knowledge_sources::KnowledgeSource;
using knowledge_sources::KnowledgeSourceInfo;
using knowledge_sources::OptionValues;
using knowledge_sources::StepRange;

constexpr double kExecuteCost = 0;

bool is_ivar_parameter(const bb::Plan& plan, bb::StepId step, std::uint32_t parameter) {
  const std::vector<std::uint32_t>& ivars = plan.domain().actions[plan.schema(step)].ivars;
  return std::binary_search(ivars.begin(), ivars.end(), parameter);
}

// (a)
bool unexecuted_action(const bb::Plan& plan, bb::StepId step) {
  return plan.alive(step) && plan.kind(step) == bb::StepKind::kPrimitive &&
         plan.state(step) == bb::StepState::kUnexecuted;
}

bool arguments_ground(const bb::Plan& plan, bb::StepId step) {
  const std::vector<std::optional<bb::ObjectId>> objects = ground_arguments(plan, step);
  for (std::uint32_t i = 0; i < objects.size(); ++i)
    if (!objects[i] && !is_ivar_parameter(plan, step, i)) return false;
  return true;
}

// (b)
bool supported_by_the_world(const bb::Plan& plan, bb::StepId step) {
  std::vector<bool> covered(plan.preconditions(step).size(), false);
  for (bb::RangeId r : plan.ranges_consumed_by(step)) {
    if (!plan.range_alive(r)) continue;
    if (plan.range(r).producer != bb::kBeginStep || plan.range_unsupported(r)) return false;
    if (plan.range(r).precondition < covered.size()) covered[plan.range(r).precondition] = true;
  }
  return std::all_of(covered.begin(), covered.end(), [](bool c) { return c; });
}

// (b) without the support test: every precondition covered by a live range
// from BEGIN.
bool supported_from_begin(const bb::Plan& plan, bb::StepId step) {
  std::vector<bool> covered(plan.preconditions(step).size(), false);
  for (bb::RangeId r : plan.ranges_consumed_by(step)) {
    if (!plan.range_alive(r)) continue;
    if (plan.range(r).producer != bb::kBeginStep) return false;
    if (plan.range(r).precondition < covered.size()) covered[plan.range(r).precondition] = true;
  }
  return std::all_of(covered.begin(), covered.end(), [](bool c) { return c; });
}

// (c)
bool after_executed_steps(const bb::Plan& plan, bb::StepId step) {
  // The closure row of the step's predecessors, a word at a time: a step at
  // the front of a long plan has few.
  const std::span<const std::uint64_t> before = plan.orders().predecessor_bits(step);
  for (std::size_t w = 0; w < before.size(); ++w)
    for (std::uint64_t bits = before[w]; bits != 0; bits &= bits - 1) {
      const auto other = static_cast<bb::StepId>(w * 64 + std::countr_zero(bits));
      if (other != step && other != bb::kBeginStep && plan.alive(other) &&
          plan.state(other) == bb::StepState::kUnexecuted)
        return false;
    }
  return true;
}

// (e)
bool races_an_executing_step(const bb::Plan& plan, bb::StepId step) {
  const bb::Codesignation& bindings = plan.bindings();
  for (bb::StepId other = 0; other < plan.step_count(); ++other) {
    if (other == step || !plan.alive(other) || plan.kind(other) != bb::StepKind::kPrimitive ||
        plan.state(other) != bb::StepState::kExecuting || !plan.possibly_before(other, step))
      continue;
    for (const bb::PlanLiteral& expected : plan.effects(other))
      for (const bb::PlanLiteral& effect : plan.effects(step))
        if (common::literal_clobbers(bindings, expected, effect, ThreatCodesignation::kPossible))
          return true;
  }
  return false;
}

class Execute final : public KnowledgeSource {
 public:
  explicit Execute(const OptionValues& options)
      : info_(execute_info()),
        mode_(options.get_string("codesignation") == "possible" ? ThreatCodesignation::kPossible
                                                                : ThreatCodesignation::kNecessary) {
  }

  const KnowledgeSourceInfo& info() const override { return info_; }

  void detect(const bb::Plan& plan, StepRange steps, std::vector<Flaw>& out) const override {
    const auto last = std::min<bb::StepId>(steps.last, static_cast<bb::StepId>(plan.step_count()));
    for (bb::StepId step = steps.first; step < last; ++step)
      if (ready(plan, step)) out.push_back(Flaw{0, {step, 0, 0, 0}});
  }

  // Only a candidate can be ready: an unexecuted primitive step whose every
  // precondition a live range from BEGIN supports (plus the kept flaws). A
  // candidate is detected again when a change reaches one of the paper's
  // conditions for it: its own record, arguments, ranges or their support
  // (a-c), its predecessors (c), its order to an executing step or that
  // step's arguments (e), or a threat on it (d): a pair of it or of one of its
  // ranges' threats whose order changed, a range added that it now
  // threatens or one removed that it may have, a threatener added, a
  // literal or a threatener's effect rebound.
  void affected_anchors(const bb::Plan& plan, const bb::PlanChanges& changes,
                        std::span<const Flaw> cached, AnchorSet& anchors) const override {
    // An execution, a time-out or an excision changes what comes first for
    // every step: rare, so the whole plan.
    if ((changes.kinds() & (bb::EventKind::kStepStateChanged | bb::EventKind::kStepRemoved)) != 0) {
      anchors.add_whole_plan();
      return;
    }
    std::vector<bb::StepId> was_ready;
    for (const Flaw& flaw : cached) was_ready.push_back(flaw.key[0]);
    std::vector<bb::StepId> candidates = was_ready;
    for (bb::StepId step = 0; step < plan.step_count(); ++step)
      if (unexecuted_action(plan, step) && supported_from_begin(plan, step))
        candidates.push_back(step);
    std::sort(candidates.begin(), candidates.end());
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());

    const common::ReboundArguments bound(plan, changes, mode_);
    const auto reordered = [&](bb::StepId step) {
      return changes.ordered_steps().contains(step) || changes.unordered_steps().contains(step);
    };
    // A step that was ready can only lose it to a threat that came, one that
    // was not only gain it from one that went (common::ReboundArguments).
    const auto literal_bound = [&](const bb::PlanLiteral& literal, bool new_threats_only) {
      return new_threats_only ? bound.may_bring(literal) : bound.rebound(literal);
    };
    // Whether `step` may fall inside `range` and has an effect of the
    // predicate and the other sign of its literal: orders and predicates
    // only, since the bindings may have been what changed.
    const auto could_threaten = [&](bb::StepId step, bb::RangeId range) {
      const bb::Range& r = plan.range(range);
      if (step == r.producer || step == r.consumer || !common::can_clobber(plan, step) ||
          !plan.possibly_before(r.producer, step) || !plan.possibly_before(step, r.consumer))
        return false;
      const bb::PlanLiteral literal = plan.consumed_literal(range);
      for (const bb::PlanLiteral& effect : plan.effects(step))
        if (effect.predicate == literal.predicate && effect.positive != literal.positive)
          return true;
      return false;
    };
    const auto threatens_now = [&](bb::StepId step, bb::RangeId range) {
      return common::threatens_range(plan, step, range, mode_);
    };
    // The steps added, and those that may clobber whose orders or effects
    // changed.
    std::vector<bb::StepId> added, moved, rebound, rebound_open;
    for (bb::StepId step : changes.changed_steps().ids())
      if (plan.alive(step) && common::can_clobber(plan, step)) added.push_back(step);
    for (const bb::IdSet* set : {&changes.ordered_steps(), &changes.unordered_steps()})
      for (bb::StepId step : set->ids())
        if (common::can_clobber(plan, step)) moved.push_back(step);
    for (bb::StepId step : bound.steps().ids())
      if (common::can_clobber(plan, step)) {
        rebound.push_back(step);
        if (bound.step_may_bring(step)) rebound_open.push_back(step);
      }
    std::vector<bb::StepId> executing;
    for (bb::StepId step = 0; step < plan.step_count(); ++step)
      if (plan.alive(step) && plan.kind(step) == bb::StepKind::kPrimitive &&
          plan.state(step) == bb::StepState::kExecuting)
        executing.push_back(step);
    // Ranges whose literal was rebound; consumers whose support from BEGIN
    // the world may have changed (a fact gone, or come where a closed-world
    // range relies on its absence).
    std::vector<bb::RangeId> rebound_ranges, rebound_open_ranges;
    if (!bound.empty())
      for (bb::RangeId r = 0; r < plan.range_count(); ++r)
        if (plan.range_alive(r) && literal_bound(plan.consumed_literal(r), false)) {
          rebound_ranges.push_back(r);
          if (literal_bound(plan.consumed_literal(r), true)) rebound_open_ranges.push_back(r);
        }
    std::vector<bb::StepId> world_touched;
    for (bb::CwdFactId fact : changes.removed_facts())
      for (bb::RangeId r : plan.ranges_from_cwd_fact(fact))
        world_touched.push_back(plan.range(r).consumer);
    if (!changes.added_facts().empty())
      for (bb::RangeId r : plan.ranges_produced_by(bb::kBeginStep))
        if (plan.closed_world(r)) world_touched.push_back(plan.range(r).consumer);
    std::sort(world_touched.begin(), world_touched.end());
    const auto reached = [&](bb::StepId c) {
      const bool ready_before = std::binary_search(was_ready.begin(), was_ready.end(), c);
      // (a), (b) and the arguments: its record, its ranges, their support.
      if (changes.changed_steps().contains(c) || changes.rebound_steps().contains(c) ||
          changes.predecessors_changed(c))
        return true;
      for (const std::span<const bb::RangeId> ranges :
           {changes.added_ranges(), changes.removed_ranges()})
        for (bb::RangeId r : ranges)
          if (plan.range(r).producer == c || plan.range(r).consumer == c) return true;
      if (std::binary_search(world_touched.begin(), world_touched.end(), c)) return true;
      // (e) against the executing steps.
      for (bb::StepId x : executing)
        if (changes.rebound_steps().contains(x) || changes.order_changed(x, c)) return true;
      // (d), as the clobberer.
      if (common::can_clobber(plan, c)) {
        if (reordered(c))
          for (bb::RangeId r = 0; r < plan.range_count(); ++r)
            if ((plan.range_alive(r) || std::binary_search(changes.removed_ranges().begin(),
                                                           changes.removed_ranges().end(), r)) &&
                (changes.order_changed(c, plan.range(r).producer) ||
                 changes.order_changed(c, plan.range(r).consumer)))
              return true;
        for (bb::RangeId r : changes.added_ranges())
          if (ready_before && plan.range_alive(r) && threatens_now(c, r)) return true;
        for (bb::RangeId r : changes.removed_ranges())
          if (!ready_before && could_threaten(c, r)) return true;
        for (bb::RangeId r : ready_before ? rebound_open_ranges : rebound_ranges)
          if (could_threaten(c, r)) return true;
      }
      // (d), as the producer or consumer of a threatened range.
      for (const std::span<const bb::RangeId> ranges :
           {plan.ranges_produced_by(c), plan.ranges_consumed_by(c)})
        for (bb::RangeId r : ranges) {
          if (literal_bound(plan.consumed_literal(r), ready_before)) return true;
          const bb::Range& range = plan.range(r);
          for (bb::StepId a : moved)
            if (changes.order_changed(a, range.producer) ||
                changes.order_changed(a, range.consumer))
              return true;
          for (bb::StepId a : ready_before ? rebound_open : rebound)
            if (could_threaten(a, r)) return true;
          if (ready_before)
            for (bb::StepId a : added)
              if (threatens_now(a, r)) return true;
        }
      return false;
    };
    for (bb::StepId c : candidates)
      if (reached(c)) anchors.add(c);
  }

  std::vector<Fix> fixes(const bb::Plan& plan, const Flaw& flaw) const override {
    if (!ready(plan, flaw.key[0])) return {};
    return {Fix{kExecute, {flaw.key[0]}, false, kExecuteCost}};
  }

  bool apply(bb::Plan& plan, const Flaw& flaw, const Fix& fix) const override {
    const bb::StepId step = flaw.key[0];
    if (fix.kind != kExecute || fix.data[0] != step || !ready(plan, step)) return false;
    // 1. Execution starts one step at a time: what could still run in
    // parallel comes after.
    for (bb::StepId other : plan.live_steps()) {
      if (other == bb::kBeginStep || other == bb::kEndStep || other == step ||
          plan.necessarily_before(other, step) || plan.necessarily_before(step, other))
        continue;
      if (!plan.add_order(step, other)) return false;
    }
    // 2. The step's own hold on its objects, before its ranges go.
    const std::vector<std::optional<bb::ObjectId>> objects = ground_arguments(plan, step);
    const std::vector<bb::VarId> args(plan.args(step).begin(), plan.args(step).end());
    for (std::uint32_t i = 0; i < args.size(); ++i) {
      if (is_ivar_parameter(plan, step, i)) continue;
      if (!objects[i] || !plan.codesignate(args[i], *objects[i], bb::step_owner(step)))
        return false;
    }
    // 3. The preconditions held when the step started; that is all they had
    // to do.
    const std::vector<bb::RangeId> consumed(plan.ranges_consumed_by(step).begin(),
                                            plan.ranges_consumed_by(step).end());
    for (bb::RangeId r : consumed)
      if (plan.range_alive(r) && !plan.remove_range(r)) return false;
    // 4.
    return plan.set_step_state(step, bb::StepState::kExecuting);
  }

  std::string describe(const bb::Plan& plan, const Flaw& flaw) const override {
    std::ostringstream out;
    out << "unexecuted action ";
    if (flaw.key[0] < plan.step_count()) {
      out << bb::PlanNamer(plan).labelled_step(flaw.key[0]) << " is ready";
    } else {
      out << "s" << flaw.key[0];
    }
    return out.str();
  }

 private:
  // The cheap conditions first: (b) fails fast for most steps of a plan
  // (some precondition from another step), (c) scans the steps, the
  // conflict test (d) the ranges and steps.
  bool ready(const bb::Plan& plan, bb::StepId step) const {
    return unexecuted_action(plan, step) && supported_by_the_world(plan, step) &&
           arguments_ground(plan, step) && after_executed_steps(plan, step) &&
           !races_an_executing_step(plan, step) && !common::involved_in_threat(plan, step, mode_);
  }

  KnowledgeSourceInfo info_;
  ThreatCodesignation mode_;
};

}  // namespace

std::vector<std::optional<bb::ObjectId>> ground_arguments(const bb::Plan& plan, bb::StepId step) {
  if (step >= plan.step_count()) return {};
  const std::span<const bb::VarId> args = plan.args(step);
  std::vector<std::optional<bb::ObjectId>> objects(args.size());
  if (!plan.alive(step) || plan.kind(step) != bb::StepKind::kPrimitive) return objects;
  const bb::Codesignation& bindings = plan.bindings();
  for (std::uint32_t i = 0; i < args.size(); ++i) {
    if (is_ivar_parameter(plan, step, i) || bindings.is_ivar(args[i])) continue;
    if (const std::optional<bb::ObjectId> value = bindings.value(args[i])) {
      objects[i] = value;
    } else if (bindings.domain_size(args[i]) == 1) {
      objects[i] = bindings.domain(args[i]).front();
    }
  }
  return objects;
}

KnowledgeSourceInfo execute_info() {
  using bb::EventKind;
  return KnowledgeSourceInfo{
      "execute",
      "1.0",
      "Finds the primitive steps ready to be started in the world (paper 3.3.2): every "
      "precondition supported by the current world description, nothing unexecuted before "
      "them, no unresolved conflict, no executing step whose expected effects could clobber "
      "theirs, every argument but the Ivars denoting one object. The fix orders every parallel "
      "step after the step, binds its arguments, drops the ranges it consumed and marks it "
      "executing, a commitment that is never backtracked over; the executive then calls the "
      "effector.",
      std::string(knowledge_sources::kUnexecutedAction),
      EventKind::kStepAdded | EventKind::kStepRemoved | EventKind::kOrderAdded |
          EventKind::kOrderRemoved | EventKind::kBindingAdded | EventKind::kSeparationAdded |
          EventKind::kBindingsWithdrawn | EventKind::kRangeAdded | EventKind::kRangeRemoved |
          EventKind::kCwdFactAdded | EventKind::kCwdFactRemoved | EventKind::kStepStateChanged |
          EventKind::kStepExpanded |
          // A settled Ivar is an argument the effector may need ground.
          EventKind::kIvarSettled,
      {knowledge_sources::agreeing(
          knowledge_sources::enum_option(
              "codesignation", {"necessary", "possible"}, "necessary",
              "Which conflicts keep a step from being executed: those whose atoms necessarily "
              "codesignate (the paper) or possibly do (TWEAK); set it as linearize's option of the "
              "same name."),
          std::string(common::kConflictReadingAgreement))},
      {"execute"},
      /*may_report_dead_ends=*/false,
      /*fixes_may_keep_flaw=*/false,
      knowledge_sources::DetectionScope::kAnchors};
}

knowledge_sources::KnowledgeSourceFactory execute_factory() {
  return [](const OptionValues& options) { return std::make_unique<Execute>(options); };
}

}  // namespace ipem::plugins::execute

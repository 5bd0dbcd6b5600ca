#include "plugins/execute/execute.h"

#include <algorithm>
#include <sstream>

#include "blackboard/plan_names.h"
#include "plugins/common/flaw_classes.h"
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
  for (bb::StepId before = 0; before < plan.step_count(); ++before)
    if (before != step && before != bb::kBeginStep && plan.alive(before) &&
        plan.state(before) == bb::StepState::kUnexecuted && plan.necessarily_before(before, step))
      return false;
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
  // precondition a live range from BEGIN supports. A candidate is detected
  // again when the changes reach it: its own record, orders, arguments or
  // ranges (touched_steps), a threat on one of its ranges by a step the
  // changes touched, a range changed that one of its effects could clobber,
  // or an executing step touched (they race).
  void affected_anchors(const bb::Plan& plan, const bb::PlanChanges& changes,
                        std::span<const Flaw> cached, AnchorSet& anchors) const override {
    // An execution, a time-out or an excision changes what comes first for
    // every step: rare, so the whole plan.
    if ((changes.kinds() & (bb::EventKind::kStepStateChanged | bb::EventKind::kStepRemoved)) != 0) {
      anchors.add_whole_plan();
      return;
    }
    const bb::IdSet& touched = changes.touched_steps();
    std::vector<bb::StepId> candidates;
    for (const Flaw& flaw : cached) candidates.push_back(flaw.key[0]);
    for (bb::StepId step = 0; step < plan.step_count(); ++step)
      if (unexecuted_action(plan, step) && supported_from_begin(plan, step))
        candidates.push_back(step);
    for (bb::StepId step : touched.ids())
      if (plan.alive(step) && plan.state(step) == bb::StepState::kExecuting) {
        anchors.add(candidates);  // what races it may have changed for all
        return;
      }
    // The (predicate, sign) keys of what touched steps may clobber, and of
    // the literals of the ranges changed: added, removed, or whose consumer
    // was rebound.
    const std::size_t predicates = plan.domain().predicates.size();
    std::vector<bool> clobbered_by_touched(2 * predicates, false);
    const auto key = [&](const bb::PlanLiteral& literal, bool as_clobber) {
      // An effect of one sign clobbers a literal of the other.
      return 2 * std::size_t{literal.predicate} + ((literal.positive != as_clobber) ? 1 : 0);
    };
    for (bb::StepId step : touched.ids())
      if (common::can_clobber(plan, step))
        for (const bb::PlanLiteral& effect : plan.effects(step))
          if (effect.predicate < predicates) clobbered_by_touched[key(effect, true)] = true;
    std::vector<bool> changed_literals(2 * predicates, false);
    const auto note_range = [&](bb::RangeId r) {
      const bb::PlanLiteral literal = plan.consumed_literal(r);
      if (literal.predicate < predicates) changed_literals[key(literal, false)] = true;
    };
    for (const std::span<const bb::RangeId> ranges :
         {changes.added_ranges(), changes.removed_ranges()})
      for (bb::RangeId r : ranges) note_range(r);
    if (!changes.rebound_steps().empty())
      for (bb::RangeId r = 0; r < plan.range_count(); ++r)
        if (plan.range_alive(r) && changes.rebound_steps().contains(plan.range(r).consumer))
          note_range(r);
    for (bb::StepId step : candidates) {
      bool reached = touched.contains(step);
      for (const std::span<const bb::RangeId> ranges :
           {plan.ranges_produced_by(step), plan.ranges_consumed_by(step)})
        for (bb::RangeId r = 0; !reached && r < ranges.size(); ++r) {
          const bb::PlanLiteral literal = plan.consumed_literal(ranges[r]);
          reached = (literal.predicate < predicates && clobbered_by_touched[key(literal, false)]) ||
                    changes.rebound_steps().contains(plan.range(ranges[r]).consumer);
        }
      if (!reached && common::can_clobber(plan, step))
        for (const bb::PlanLiteral& effect : plan.effects(step))
          if (effect.predicate < predicates && changed_literals[key(effect, true)]) reached = true;
      if (reached) anchors.add(step);
    }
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
      std::string(common::kUnexecutedAction),
      EventKind::kStepAdded | EventKind::kStepRemoved | EventKind::kOrderAdded |
          EventKind::kOrderRemoved | EventKind::kBindingAdded | EventKind::kSeparationAdded |
          EventKind::kBindingsWithdrawn | EventKind::kRangeAdded | EventKind::kRangeRemoved |
          EventKind::kCwdFactAdded | EventKind::kCwdFactRemoved | EventKind::kStepStateChanged |
          EventKind::kStepExpanded |
          // A settled Ivar is an argument the effector may need ground.
          EventKind::kIvarSettled,
      {knowledge_sources::enum_option(
          "codesignation", {"necessary", "possible"}, "necessary",
          "Which conflicts keep a step from being executed: those whose atoms necessarily "
          "codesignate (the paper) or possibly do (TWEAK); set it as linearize's option of the "
          "same name.")},
      {"execute"},
      /*may_report_dead_ends=*/false,
      /*fixes_may_keep_flaw=*/false,
      knowledge_sources::DetectionScope::kAnchors};
}

knowledge_sources::KnowledgeSourceFactory execute_factory() {
  return [](const OptionValues& options) { return std::make_unique<Execute>(options); };
}

}  // namespace ipem::plugins::execute

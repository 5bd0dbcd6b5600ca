#include "bind_variable.h"

#include <algorithm>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace bind_variable {
namespace {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;

// What one pass over the plan says about each codesignation class that
// holds an argument of a live step.
struct ClassUse {
  // The first argument of an unexecuted primitive step in the class: where
  // its flaw is anchored.
  bb::StepId step = bb::kNoStep;
  std::uint32_t argument = 0;
  // Some unsupported precondition or unexpanded compound step mentions the
  // class: a range or an expansion may still bind it.
  bool may_be_bound = false;
};

using ClassUses = std::unordered_map<bb::VarId, ClassUse>;

bool unexecuted_primitive(const bb::Plan& plan, bb::StepId step) {
  return plan.alive(step) && plan.kind(step) == bb::StepKind::kPrimitive &&
         plan.state(step) == bb::StepState::kUnexecuted;
}

// One pass over every live step, in id order, so the anchor of a class is
// the same whichever block of steps a detect call gets.
ClassUses scan(const bb::Plan& plan) {
  const bb::Codesignation& bindings = plan.bindings();
  ClassUses uses;
  const auto open_class = [&](bb::VarId v) { uses[bindings.find(v)].may_be_bound = true; };
  for (bb::StepId step = 0; step < plan.step_count(); ++step) {
    if (!plan.alive(step)) continue;
    if (plan.kind(step) == bb::StepKind::kCompound && !plan.expanded(step))
      for (bb::VarId v : plan.args(step)) open_class(v);
    // The preconditions no live range supports yet: reduce will link them,
    // and the link may bind what they mention.
    const std::span<const bb::PlanLiteral> preconditions = plan.preconditions(step);
    std::vector<bool> supported(preconditions.size(), false);
    for (bb::RangeId range : plan.ranges_consumed_by(step))
      if (plan.range_alive(range) && plan.range(range).precondition < supported.size())
        supported[plan.range(range).precondition] = true;
    for (std::size_t i = 0; i < preconditions.size(); ++i)
      if (!supported[i])
        for (bb::VarId v : preconditions[i].args) open_class(v);
    if (!unexecuted_primitive(plan, step)) continue;
    const std::span<const bb::VarId> args = plan.args(step);
    for (std::uint32_t i = 0; i < args.size(); ++i) {
      ClassUse& use = uses[bindings.find(args[i])];
      if (use.step == bb::kNoStep) {
        use.step = step;
        use.argument = i;
      }
    }
  }
  return uses;
}

class BindVariable final : public ks::KnowledgeSource {
 public:
  explicit BindVariable(const ks::OptionValues& options)
      : info_(bind_variable_info()), first_only_(options.get_string("values") == "first") {}

  const ks::KnowledgeSourceInfo& info() const override { return info_; }

  void detect(const bb::Plan& plan, ks::StepRange steps,
              std::vector<ks::Flaw>& out) const override {
    const bb::StepId last = std::min<bb::StepId>(steps.last, plan.step_count());
    if (steps.first >= last) return;
    const ClassUses uses = scan(plan);
    for (bb::StepId step = steps.first; step < last; ++step) {
      if (!unexecuted_primitive(plan, step)) continue;
      for (std::uint32_t i = 0; i < plan.args(step).size(); ++i)
        if (unbound(plan, uses, step, i)) out.push_back(ks::Flaw{0, {step, i, 0, 0}});
    }
  }

  std::vector<ks::Fix> fixes(const bb::Plan& plan, const ks::Flaw& flaw) const override {
    if (!holds(plan, flaw)) return {};
    std::vector<ks::Fix> out;
    for (bb::ObjectId object : plan.bindings().domain(variable(plan, flaw))) {
      out.push_back(ks::Fix{kBind, {object}, true, 0});
      if (first_only_) break;
    }
    return out;
  }

  bool apply(bb::Plan& plan, const ks::Flaw& flaw, const ks::Fix& fix) const override {
    if (fix.kind != kBind || !holds(plan, flaw)) return false;
    const bb::VarId v = variable(plan, flaw);
    const bb::ObjectId object = fix.data[0];
    if (!plan.bindings().can_denote(v, object)) return false;
    // Objects are the first nodes of the codesignation (Codesignation::
    // is_constant), so the object's node id is the object's id.
    return plan.codesignate(v, static_cast<bb::VarId>(object), bb::step_owner(flaw.key[0]));
  }

  std::string describe(const bb::Plan& plan, const ks::Flaw& flaw) const override {
    std::ostringstream out;
    out << "unbound variable: argument " << flaw.key[1] + 1;
    if (flaw.key[0] < plan.step_count() && plan.alive(flaw.key[0]))
      out << " of s" << flaw.key[0] << " " << plan.step_name(flaw.key[0]);
    out << " is bound by nothing in the plan";
    return out.str();
  }

 private:
  static bb::VarId variable(const bb::Plan& plan, const ks::Flaw& flaw) {
    return plan.args(flaw.key[0])[flaw.key[1]];
  }

  // Argument `argument` of `step` is the anchor of an unbound class that
  // nothing will bind.
  static bool unbound(const bb::Plan& plan, const ClassUses& uses, bb::StepId step,
                      std::uint32_t argument) {
    const bb::Codesignation& bindings = plan.bindings();
    const bb::VarId v = plan.args(step)[argument];
    if (bindings.value(v) || bindings.is_ivar(v)) return false;
    const auto use = uses.find(bindings.find(v));
    return use != uses.end() && !use->second.may_be_bound && use->second.step == step &&
           use->second.argument == argument;
  }

  // The flaw's step and argument still exist and still qualify.
  static bool holds(const bb::Plan& plan, const ks::Flaw& flaw) {
    const bb::StepId step = flaw.key[0];
    if (step >= plan.step_count() || !unexecuted_primitive(plan, step) ||
        flaw.key[1] >= plan.args(step).size())
      return false;
    return unbound(plan, scan(plan), step, flaw.key[1]);
  }

  ks::KnowledgeSourceInfo info_;
  bool first_only_;
};

}  // namespace

ks::KnowledgeSourceInfo bind_variable_info() {
  using bb::EventKind;
  ks::KnowledgeSourceInfo info;
  info.name = "bind-variable";
  info.version = "1.0";
  info.description =
      "Finds the variables of unexecuted steps that nothing in the plan will bind: no "
      "unsupported precondition and no unexpanded compound step mentions their class, so no "
      "range or expansion can. `execute` starts only ground actions, so such a step would "
      "never run. The fixes bind the variable to each object it may denote.";
  info.flaw_class = "unbound-variable";
  // What can leave a variable unbound for good, or let a range bind it.
  info.triggers = EventKind::kStepAdded | EventKind::kStepRemoved | EventKind::kBindingAdded |
                  EventKind::kSeparationAdded | EventKind::kBindingsWithdrawn |
                  EventKind::kRangeAdded | EventKind::kRangeRemoved | EventKind::kStepStateChanged |
                  EventKind::kStepExpanded | EventKind::kIvarSettled;
  info.options = {ks::enum_option("values", {"all", "first"}, "all",
                                  "all: one fix per object the variable may denote, so the "
                                  "search can take a choice back; first: only the first "
                                  "object (no branching).")};
  info.fix_kinds = {"bind"};
  return info;
}

ks::KnowledgeSourceFactory bind_variable_factory() {
  return [](const ks::OptionValues& options) { return std::make_unique<BindVariable>(options); };
}

}  // namespace bind_variable

#include "plugins/expand/expand.h"

#include <cassert>
#include <sstream>
#include <stdexcept>

#include "blackboard/method_preconditions.h"
#include "blackboard/plan_names.h"

namespace ipem::plugins::expand {
namespace {

namespace bb = ipem::blackboard;
using knowledge_sources::Fix;
using knowledge_sources::Flaw;
using knowledge_sources::KnowledgeSource;
using knowledge_sources::KnowledgeSourceInfo;
using knowledge_sources::OptionValues;
using knowledge_sources::StepRange;

bool unexpanded(const bb::Plan& plan, bb::StepId step) {
  return plan.alive(step) && plan.kind(step) == bb::StepKind::kCompound;
}

// Whether `method` decomposes the step's task with arguments that could
// agree with the step's.
bool method_fits(const bb::Plan& plan, bb::StepId step, bb::MethodId method) {
  const bb::Domain& domain = plan.domain();
  if (method >= domain.methods.size()) return false;
  const bb::Method& candidate = domain.methods[method];
  if (candidate.task.is_primitive() || candidate.task.index != plan.schema(step)) return false;
  const std::span<const bb::VarId> args = plan.args(step);
  const std::vector<bb::Term>& terms = candidate.task.args;
  if (terms.size() != args.size()) return false;
  const bb::Codesignation& bindings = plan.bindings();
  const auto& objects = plan.problem().objects;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    if (terms[i].is_constant()) {
      if (!bindings.possibly_codesignate(args[i], terms[i].index)) return false;
      continue;
    }
    if (terms[i].index >= candidate.parameters.size()) return false;
    const bb::TypeSpec& type = candidate.parameters[terms[i].index].type;
    bool fits = false;
    for (bb::ObjectId object : bindings.domain(args[i]))
      if (object < objects.size() && domain.fits(objects[object].types, type)) {
        fits = true;
        break;
      }
    if (!fits) return false;
    for (std::size_t j = 0; j < i; ++j)
      if (terms[j] == terms[i] && !bindings.possibly_codesignate(args[i], args[j])) return false;
  }
  return true;
}

class Expand final : public KnowledgeSource {
 public:
  explicit Expand(const OptionValues&) : info_(expand_info()) {}

  const KnowledgeSourceInfo& info() const override { return info_; }

  void detect(const bb::Plan& plan, StepRange steps, std::vector<Flaw>& out) const override {
    const auto last = std::min<bb::StepId>(steps.last, static_cast<bb::StepId>(plan.step_count()));
    for (bb::StepId step = steps.first; step < last; ++step)
      if (unexpanded(plan, step)) out.push_back(Flaw{0, {step, 0, 0, 0}});
  }

  // A compound's flaw is its own: only the steps changed themselves.
  void affected_anchors(const bb::Plan& /*plan*/, const bb::PlanChanges& changes,
                        std::span<const Flaw> /*cached*/,
                        knowledge_sources::AnchorSet& anchors) const override {
    anchors.add(changes.changed_steps().ids());
  }

  std::vector<Fix> fixes(const bb::Plan& plan, const Flaw& flaw) const override {
    const bb::StepId step = flaw.key[0];
    if (!unexpanded(plan, step)) return {};
    std::vector<Fix> out;
    for (bb::MethodId method : plan.domain().tasks[plan.schema(step)].methods)
      if (method_fits(plan, step, method))
        out.push_back(
            Fix{kMethod,
                {method},
                true,
                static_cast<double>(plan.domain().methods[method].network.subtasks.size())});
    return out;
  }

  bool apply(bb::Plan& plan, const Flaw& flaw, const Fix& fix) const override {
    const bb::StepId step = flaw.key[0];
    const bb::MethodId method_id = fix.data[0];
    if (fix.kind != kMethod || !unexpanded(plan, step) || !method_fits(plan, step, method_id))
      return false;
    // Compound steps have neither preconditions nor effects, so there are no
    // ranges of theirs to move to the expansion.
    assert(plan.ranges_produced_by(step).empty() && plan.ranges_consumed_by(step).empty());
    const bb::Domain& domain = plan.domain();
    const bb::Method& method = domain.methods[method_id];
    std::optional<bb::ActionId> precondition_action;
    if (blackboard::has_method_precondition(method)) {
      precondition_action = blackboard::method_precondition_action(domain, method_id);
      if (!precondition_action)
        throw std::logic_error("method " + domain.symbols.name(method.name) +
                               " has a precondition but no " +
                               std::string(blackboard::kMethodPreconditionPrefix) +
                               " action: call prepare_hierarchical_task on the task first");
    }
    // Read before Plan::expand takes the compound out of the order.
    std::vector<bb::StepId> predecessors;
    std::vector<bb::StepId> successors;
    for (const auto& [before, after] : plan.orders().edges()) {
      if (after == step && before != bb::kBeginStep) predecessors.push_back(before);
      if (before == step && after != bb::kEndStep) successors.push_back(after);
    }

    std::vector<bb::VarId> variables;
    for (const bb::Parameter& parameter : method.parameters)
      variables.push_back(plan.add_variable(parameter.type));
    auto node = [&](const bb::Term& term) {
      return term.is_constant() ? static_cast<bb::VarId>(term.index) : variables[term.index];
    };
    const bb::ConstraintOwner owner = bb::step_owner(step);
    const std::span<const bb::VarId> args = plan.args(step);
    const std::vector<bb::VarId> step_args(args.begin(), args.end());
    for (std::size_t i = 0; i < step_args.size(); ++i) {
      const bb::VarId task_node = node(method.task.args[i]);
      if (task_node != step_args[i] && !plan.codesignate(task_node, step_args[i], owner))
        return false;
    }
    for (const bb::Equality& constraint : method.network.constraints) {
      const bool posted = constraint.equal
                              ? plan.codesignate(node(constraint.lhs), node(constraint.rhs), owner)
                              : plan.separate(node(constraint.lhs), node(constraint.rhs), owner);
      if (!posted) return false;
    }

    std::vector<bb::StepId> children;
    for (const bb::Subtask& subtask : method.network.subtasks) {
      std::vector<bb::VarId> bind_to;
      for (const bb::Term& term : subtask.call.args) bind_to.push_back(node(term));
      const std::optional<bb::StepId> child =
          subtask.call.is_primitive() ? plan.add_primitive_step(subtask.call.index, bind_to)
                                      : plan.add_compound_step(subtask.call.index, bind_to);
      if (!child) return false;
      children.push_back(*child);
    }
    for (const auto& [before, after] : method.network.orderings)
      if (!plan.add_order(children[before], children[after])) return false;

    if (precondition_action) {
      const std::optional<bb::StepId> check =
          plan.add_primitive_step(*precondition_action, variables);
      if (!check) return false;
      for (bb::StepId child : children)
        if (!plan.add_order(*check, child)) return false;
      for (bb::StepId before : predecessors)
        if (!plan.add_order(before, *check)) return false;
      if (children.empty())
        for (bb::StepId after : successors)
          if (!plan.add_order(*check, after)) return false;
    }
    return plan.expand(step, method_id, std::move(children));
  }

  std::string describe(const bb::Plan& plan, const Flaw& flaw) const override {
    const bb::StepId step = flaw.key[0];
    std::ostringstream out;
    out << "unexpanded action ";
    if (step < plan.step_count()) {
      out << bb::PlanNamer(plan).labelled_step(step);
    } else {
      out << "s" << step;
    }
    return out.str();
  }

 private:
  KnowledgeSourceInfo info_;
};

}  // namespace

KnowledgeSourceInfo expand_info() {
  using bb::EventKind;
  return KnowledgeSourceInfo{
      "expand",
      "1.0",
      "Finds the compound steps not yet expanded (paper 3.2.3) and replaces each with an "
      "instance of one of its task's methods: fresh variables for the method's parameters, one "
      "step per subtask with the network's orderings and constraints, a step checking the "
      "method's precondition before the first subtask, and the compound's orders passed on.",
      "unexpanded-action",
      EventKind::kStepAdded | EventKind::kStepRemoved | EventKind::kStepExpanded,
      {},
      {"method"},
      /*may_report_dead_ends=*/true,
      /*fixes_may_keep_flaw=*/false,
      knowledge_sources::DetectionScope::kAnchors};
}

knowledge_sources::KnowledgeSourceFactory expand_factory() {
  return [](const OptionValues& options) { return std::make_unique<Expand>(options); };
}

}  // namespace ipem::plugins::expand

#include "blackboard/plan_names.h"

#include <limits>

namespace ipem::blackboard {

PlanNamer::PlanNamer(const Plan& plan) : plan_(plan) {
  const Codesignation& bindings = plan.bindings();
  smallest_member_.assign(bindings.node_count(), std::numeric_limits<VarId>::max());
  // Ascending, so the first variable seen in a class is its smallest.
  for (VarId v = static_cast<VarId>(bindings.object_count()); v < bindings.node_count(); ++v) {
    VarId& smallest = smallest_member_[bindings.find(v)];
    if (smallest == std::numeric_limits<VarId>::max()) smallest = v;
  }
}

std::string PlanNamer::object(ObjectId object) const {
  const Problem& problem = plan_.problem();
  if (object >= problem.objects.size()) return "#" + std::to_string(object);
  return plan_.domain().name_of(problem.objects[object]);
}

std::string PlanNamer::raw_node(VarId node) const {
  if (node < plan_.bindings().object_count()) return object(node);
  return "?x" + std::to_string(node);
}

std::string PlanNamer::node(VarId node) const {
  const Codesignation& bindings = plan_.bindings();
  if (node >= bindings.node_count()) return "#" + std::to_string(node);
  if (const std::optional<ObjectId> value = bindings.value(node)) return object(*value);
  return raw_node(smallest_member_[bindings.find(node)]);
}

std::string PlanNamer::literal(const PlanLiteral& literal) const {
  std::string text = literal.positive ? "" : "not ";
  text += plan_.domain().name_of(plan_.domain().predicates[literal.predicate]);
  text += "(";
  for (std::size_t i = 0; i < literal.args.size(); ++i) {
    if (i > 0) text += ", ";
    text += node(literal.args[i]);
  }
  return text + ")";
}

std::string PlanNamer::atom(const GroundAtom& atom) const {
  return literal({atom.predicate, true, std::span<const VarId>(atom.args)});
}

std::string PlanNamer::step(StepId step) const {
  if (step >= plan_.step_count()) return "#" + std::to_string(step);
  const Domain& domain = plan_.domain();
  const std::span<const VarId> args = plan_.args(step);
  std::string text;
  switch (plan_.kind(step)) {
    case StepKind::kBegin:
      return "BEGIN";
    case StepKind::kEnd:
      // A ground goal's END keeps its bare name; one with goal variables
      // shows them, so a reader sees what the plan bound them to.
      if (args.empty()) return "END";
      text = "END";
      break;
    case StepKind::kPrimitive:
      text = domain.name_of(domain.actions[plan_.schema(step)]);
      break;
    case StepKind::kCompound:
      text = domain.name_of(domain.tasks[plan_.schema(step)]);
      break;
  }
  text += "(";
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (i > 0) text += ", ";
    text += node(args[i]);
  }
  return text + ")";
}

std::string PlanNamer::labelled_step(StepId step) const {
  return "s" + std::to_string(step) + " " + this->step(step);
}

std::string PlanNamer::owner(ConstraintOwner owner) {
  if (owner == kNoOwner) return "none";
  if (owner >= kFirstRangeOwner) return "range r" + std::to_string(owner - kFirstRangeOwner);
  if (owner >= kFirstStepOwner) return "step s" + std::to_string(owner - kFirstStepOwner);
  return "owner " + std::to_string(owner);
}

}  // namespace ipem::blackboard

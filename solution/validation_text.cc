#include "solution/validation_text.h"

#include "solution/solution_plan.h"

namespace ipem::solution {

namespace bb = ipem::blackboard;

std::optional<bb::ObjectId> ground_term(const bb::Term& term, const Binding& binding) {
  if (term.is_constant()) return term.index;
  if (term.index >= binding.size()) return std::nullopt;
  return binding[term.index];
}

std::optional<bb::GroundAtom> ground_atom(const bb::Atom& atom, const Binding& binding) {
  bb::GroundAtom ground{atom.predicate, {}};
  for (const bb::Term& term : atom.args) {
    const std::optional<bb::ObjectId> value = ground_term(term, binding);
    if (!value) return std::nullopt;
    ground.args.push_back(*value);
  }
  return ground;
}

std::string SchemaText::term(const bb::Term& term, const Binding& binding) const {
  if (const std::optional<bb::ObjectId> value = ground_term(term, binding))
    return *value < task_.problem.objects.size() ? object_name(task_, *value)
                                                 : "<object " + std::to_string(*value) + ">";
  return "?" + task_.domain.symbols.name(parameters_[term.index].name);
}

std::string SchemaText::literal(const bb::Literal& literal, const Binding& binding) const {
  std::string text = "(" + task_.domain.name_of(task_.domain.predicates[literal.atom.predicate]);
  for (const bb::Term& t : literal.atom.args) text += " " + term(t, binding);
  text += ")";
  return literal.positive ? text : "(not " + text + ")";
}

std::string SchemaText::equality(const bb::Equality& equality, const Binding& binding) const {
  const std::string text =
      "(= " + term(equality.lhs, binding) + " " + term(equality.rhs, binding) + ")";
  return equality.equal ? text : "(not " + text + ")";
}

std::string SchemaText::parameter(std::uint32_t index) const {
  return "?" + task_.domain.symbols.name(parameters_[index].name) + " - " +
         type_text(task_.domain, parameters_[index].type);
}

std::string SchemaText::parameter_list(const std::vector<std::uint32_t>& indices) const {
  std::string text;
  for (std::uint32_t index : indices)
    text += (text.empty() ? "?" : ", ?") + task_.domain.symbols.name(parameters_[index].name);
  return text;
}

std::string SchemaText::bound_values(const Binding& binding) const {
  std::string text;
  for (std::uint32_t i = 0; i < binding.size() && i < parameters_.size(); ++i) {
    if (!binding[i]) continue;
    if (!text.empty()) text += ", ";
    text += "?" + task_.domain.symbols.name(parameters_[i].name) + " = " +
            term(bb::Term::parameter(i), binding);
  }
  return text;
}

std::string atom_text(const bb::PlanningTask& task, const bb::GroundAtom& atom) {
  std::string text = "(" + task.domain.name_of(task.domain.predicates[atom.predicate]);
  for (bb::ObjectId arg : atom.args) text += " " + object_name(task, arg);
  return text + ")";
}

std::string type_text(const bb::Domain& domain, const bb::TypeSpec& type) {
  auto name = [&](bb::TypeId t) {
    return t < domain.types.size() ? domain.name_of(domain.types[t]) : std::string("?");
  };
  if (type.alternatives.size() == 1) return name(type.alternatives[0]);
  std::string text = "(either";
  for (bb::TypeId t : type.alternatives) text += " " + name(t);
  return text + ")";
}

std::string state_name(std::size_t state) {
  return state == 0 ? "the initial state" : "the state after step " + std::to_string(state);
}

}  // namespace ipem::solution

#pragma once
// How the validator names what it checks: schema literals under a partial
// binding of their parameters, ground atoms, parameters with their types
// and states along the plan. Kept in one place so every message reads alike.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "blackboard/schema.h"

namespace ipem::solution {

// Values of a schema's parameters; nullopt while a parameter is unbound.
using Binding = std::vector<std::optional<blackboard::ObjectId>>;

std::optional<blackboard::ObjectId> ground_term(const blackboard::Term& term,
                                                const Binding& binding);
// Nullopt while an argument is unbound.
std::optional<blackboard::GroundAtom> ground_atom(const blackboard::Atom& atom,
                                                  const Binding& binding);

// Writes schema text with bound parameters replaced by their objects.
class SchemaText {
 public:
  SchemaText(const blackboard::PlanningTask& task,
             const std::vector<blackboard::Parameter>& parameters)
      : task_(task), parameters_(parameters) {}

  // An object's name, or `?p` while unbound.
  std::string term(const blackboard::Term& term, const Binding& binding) const;
  // `(at crate depot)`, `(not (at ?t ?l))`.
  std::string literal(const blackboard::Literal& literal, const Binding& binding) const;
  // `(= a b)`, `(not (= ?x c))`.
  std::string equality(const blackboard::Equality& equality, const Binding& binding) const;
  // `?t - truck`.
  std::string parameter(std::uint32_t index) const;
  // `?from, ?via`.
  std::string parameter_list(const std::vector<std::uint32_t>& indices) const;
  // `?p = crate, ?to = harbour` for the bound parameters.
  std::string bound_values(const Binding& binding) const;

 private:
  const blackboard::PlanningTask& task_;
  const std::vector<blackboard::Parameter>& parameters_;
};

// `(at crate depot)`.
std::string atom_text(const blackboard::PlanningTask& task, const blackboard::GroundAtom& atom);
// `truck`, `(either truck boat)`.
std::string type_text(const blackboard::Domain& domain, const blackboard::TypeSpec& type);
// `the initial state` or `the state after step K` (K 1-based).
std::string state_name(std::size_t state);

}  // namespace ipem::solution

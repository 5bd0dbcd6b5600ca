#include "plugins/common/literal_match.h"

namespace ipem::plugins::common {

namespace bb = ipem::blackboard;

bool necessarily_codesignate_all(const bb::Codesignation& bindings, std::span<const bb::VarId> a,
                                 std::span<const bb::VarId> b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!bindings.necessarily_codesignate(a[i], b[i])) return false;
  return true;
}

BoundArguments::BoundArguments(const bb::Codesignation& bindings, std::span<const bb::VarId> args)
    : BoundArguments() {
  for (std::size_t i = 0; i < kCompared && i < args.size(); ++i)
    values_[i] = bindings.value(args[i]).value_or(kUnbound);
}

BoundArguments BoundArguments::of_objects(std::span<const bb::ObjectId> objects) {
  BoundArguments bound;
  for (std::size_t i = 0; i < kCompared && i < objects.size(); ++i) bound.values_[i] = objects[i];
  return bound;
}

bool possibly_codesignate_all(const bb::Codesignation& bindings, std::span<const bb::VarId> a,
                              std::span<const bb::VarId> b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!bindings.possibly_codesignate(a[i], b[i])) return false;
  // Pairwise consistency within the literal: literals are short (arity
  // rarely above four), so the quadratic loop is cheaper than a trial merge.
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = i + 1; j < a.size(); ++j) {
      if (bindings.necessarily_codesignate(a[i], a[j]) &&
          !bindings.possibly_codesignate(b[i], b[j]))
        return false;
      if (bindings.necessarily_codesignate(b[i], b[j]) &&
          !bindings.possibly_codesignate(a[i], a[j]))
        return false;
    }
  }
  return true;
}

bool fresh_terms_could_match(const bb::Plan& plan, const std::vector<bb::Parameter>& parameters,
                             const std::vector<bb::Term>& terms, std::span<const bb::VarId> nodes) {
  if (terms.size() != nodes.size()) return false;
  const bb::Codesignation& bindings = plan.bindings();
  const bb::Domain& domain = plan.domain();
  const auto& objects = plan.problem().objects;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const bb::Term& term = terms[i];
    if (term.is_constant()) {
      if (!bindings.possibly_codesignate(nodes[i], term.index)) return false;
      continue;
    }
    if (term.index >= parameters.size()) return false;
    const bb::TypeSpec& type = parameters[term.index].type;
    bool fits = false;
    for (bb::ObjectId object : bindings.domain(nodes[i]))
      if (object < objects.size() && domain.fits(objects[object].types, type)) {
        fits = true;
        break;
      }
    if (!fits) return false;
    for (std::size_t j = 0; j < i; ++j)
      if (terms[j] == term && !bindings.possibly_codesignate(nodes[i], nodes[j])) return false;
  }
  return true;
}

}  // namespace ipem::plugins::common

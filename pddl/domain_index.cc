#include "pddl/domain_index.h"

#include <algorithm>

namespace ipem::pddl {

using blackboard::Domain;
using blackboard::TypeId;
using blackboard::TypeSpec;

DomainIndex::DomainIndex(const Domain& domain) {
  for (std::uint32_t i = 0; i < domain.types.size(); ++i) types.emplace(domain.types[i].name, i);
  for (std::uint32_t i = 0; i < domain.constants.size(); ++i)
    constants.emplace(domain.constants[i].name, i);
  for (std::uint32_t i = 0; i < domain.predicates.size(); ++i)
    predicates.emplace(domain.predicates[i].name, i);
  for (std::uint32_t i = 0; i < domain.actions.size(); ++i)
    actions.emplace(domain.actions[i].name, i);
  for (std::uint32_t i = 0; i < domain.tasks.size(); ++i) tasks.emplace(domain.tasks[i].name, i);
  for (std::uint32_t i = 0; i < domain.methods.size(); ++i)
    methods.emplace(domain.methods[i].name, i);
}

std::optional<std::uint32_t> DomainIndex::find(const Table& table,
                                               const blackboard::SymbolTable& symbols,
                                               std::string_view name) {
  const auto symbol = symbols.find(name);
  if (!symbol) return std::nullopt;
  auto it = table.find(*symbol);
  if (it == table.end()) return std::nullopt;
  return it->second;
}

TypeSpec resolve_type(const Source& source, const Domain& domain, const DomainIndex& index,
                      const Node* type) {
  if (type == nullptr) return TypeSpec{{0}};
  auto one = [&](const Node& name) -> TypeId {
    expect_name(source, name, "a type name");
    const auto id = DomainIndex::find(index.types, domain.symbols, name.text);
    if (!id) source.fail(name, "undefined type " + describe(name));
    return *id;
  };
  if (type->is_atom()) return TypeSpec{{one(*type)}};
  if (type->children.size() < 2)
    source.fail(type->end, "expected a type name in 'either', found ')'");
  TypeSpec spec;
  for (std::size_t i = 1; i < type->children.size(); ++i) {
    const TypeId id = one(type->children[i]);
    if (std::find(spec.alternatives.begin(), spec.alternatives.end(), id) ==
        spec.alternatives.end())
      spec.alternatives.push_back(id);
  }
  return spec;
}

std::string type_name(const Domain& domain, const std::vector<TypeId>& types) {
  if (types.size() == 1) return domain.name_of(domain.types[types[0]]);
  std::string out = "(either";
  for (TypeId t : types) out += " " + domain.name_of(domain.types[t]);
  return out + ")";
}

std::string type_name(const Domain& domain, const TypeSpec& spec) {
  return type_name(domain, spec.alternatives);
}

bool spec_fits(const Domain& domain, const TypeSpec& have, const TypeSpec& want) {
  for (TypeId h : have.alternatives) {
    bool below = false;
    for (TypeId w : want.alternatives) below = below || domain.is_subtype(h, w);
    if (!below) return false;
  }
  return true;
}

}  // namespace ipem::pddl

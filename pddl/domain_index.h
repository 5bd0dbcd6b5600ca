#pragma once
// Name lookup over a blackboard::Domain: the tables the readers consult to
// resolve a name in a body to its id. Built while the domain is read, or
// afterwards from a finished Domain (reading a problem for a domain that was
// read earlier). Internal to pddl.

#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>

#include "blackboard/schema.h"
#include "pddl/syntax.h"

namespace ipem::pddl {

// Symbol -> id tables, one per kind of declaration.
class DomainIndex {
 public:
  DomainIndex() = default;
  // Indexes every name already declared in `domain`.
  explicit DomainIndex(const blackboard::Domain& domain);

  using Table = std::unordered_map<blackboard::Symbol, std::uint32_t>;
  Table types;
  Table constants;
  Table predicates;
  Table actions;
  Table tasks;
  Table methods;

  // The id of `name` in `table`, if both the symbol and the entry exist.
  static std::optional<std::uint32_t> find(const Table& table,
                                           const blackboard::SymbolTable& symbols,
                                           std::string_view name);
};

// Resolves a type node of a typed list (a name or `(either ...)`; null means
// `object`) against the declared types; fails on an undefined type.
blackboard::TypeSpec resolve_type(const Source& source, const blackboard::Domain& domain,
                                  const DomainIndex& index, const Node* type);

// `block` or `(either block location)`, for messages.
std::string type_name(const blackboard::Domain& domain, const blackboard::TypeSpec& spec);
std::string type_name(const blackboard::Domain& domain,
                      const std::vector<blackboard::TypeId>& types);

// True when every alternative of `have` lies below one of `want`: a variable
// of type `have` can only ever be bound to objects that fit `want`.
bool spec_fits(const blackboard::Domain& domain, const blackboard::TypeSpec& have,
               const blackboard::TypeSpec& want);

}  // namespace ipem::pddl

#pragma once
// Reads a parsed `(define (domain ...) ...)` form into a checked
// blackboard::Domain. The sections are read in dependency order, whatever
// their order in the file: requirements, types, constants, predicates, task
// declarations, actions, then methods (which may call actions written after
// them). Internal to pddl; the public entry is reader.h.

#include <string_view>
#include <unordered_map>
#include <vector>

#include "blackboard/schema.h"
#include "pddl/diagnostic.h"
#include "pddl/domain_index.h"
#include "pddl/syntax.h"

namespace ipem::pddl {

// State shared by the parts of the domain reader while one domain is read.
struct DomainContext {
  const Source& source;
  blackboard::Domain& domain;
  DomainIndex index;
  std::vector<Diagnostic>* warnings = nullptr;  // may be null
  // Where predicates were declared, for "first defined at" (their table
  // has no location).
  std::unordered_map<blackboard::Symbol, Position> predicate_declared_at;

  void warn(Position at, std::string message) const;
};

blackboard::Domain read_domain_form(const Source& source, const Node& root,
                                    std::vector<Diagnostic>* warnings);

// `(?a ?b - t ...)`: the parameters of a schema, a task or the :htn block.
// Duplicate names are refused unless `context` is given, in which case they
// only raise a warning there (predicate declarations, whose parameter names
// mean nothing, e.g. logistics' `(in ?obj ?obj)`).
std::vector<blackboard::Parameter> read_parameters(const Source& source, blackboard::Domain& domain,
                                                   const DomainIndex& index, const Node& list,
                                                   const DomainContext* warn_only = nullptr);

// The schema sections (schema_reader.cc).
void read_task_declaration(DomainContext& context, const Node& form);
void read_action(DomainContext& context, const Node& form);
void read_method(DomainContext& context, const Node& form);

}  // namespace ipem::pddl

#include "pddl/domain_reader.h"

#include <algorithm>
#include <array>
#include <optional>
#include <utility>

#include "pddl/body_reader.h"
#include "pddl/graph_cycle.h"
#include "pddl/requirements.h"

namespace ipem::pddl {

using blackboard::Domain;
using blackboard::Object;
using blackboard::Parameter;
using blackboard::Predicate;
using blackboard::Symbol;
using blackboard::Type;
using blackboard::TypeId;

namespace {

struct Refusal {
  std::string_view keyword;
  std::string_view why;
};

// Sections outside the supported language, refused by name.
constexpr std::array<Refusal, 6> kUnsupportedSections{{
    {":functions", "numeric fluents"},
    {":derived", "derived predicates"},
    {":durative-action", "durative actions"},
    {":constraints", "trajectory constraints"},
    {":process", "PDDL+ processes"},
    {":event", "PDDL+ events"},
}};

constexpr std::array<std::string_view, 6> kProblemSections{":domain", ":objects", ":init",
                                                           ":goal",   ":htn",     ":metric"};

// The sections of a domain, sorted by kind, in file order within a kind.
struct Sections {
  const Node* requirements = nullptr;
  const Node* types = nullptr;
  const Node* constants = nullptr;
  const Node* predicates = nullptr;
  std::vector<const Node*> tasks;
  std::vector<const Node*> actions;
  std::vector<const Node*> methods;
};

Sections classify(const Source& source, const Node& root) {
  Sections s;
  auto single = [&](const Node*& slot, const Node& section) {
    if (slot != nullptr)
      source.fail(section.children.front(), "duplicate section " +
                                                describe(section.children.front()) + " (first at " +
                                                at(slot->position) + ")");
    slot = &section;
  };
  for (std::size_t i = 2; i < root.children.size(); ++i) {
    const Node& section = root.children[i];
    if (!section.is_list() || section.children.empty() || !is_keyword(section.children.front()))
      source.fail(section,
                  "expected a section such as '(:predicates ...)', found " + describe(section));
    const Node& keyword = section.children.front();
    if (keyword.is(":requirements")) {
      single(s.requirements, section);
    } else if (keyword.is(":types")) {
      single(s.types, section);
    } else if (keyword.is(":constants")) {
      single(s.constants, section);
    } else if (keyword.is(":predicates")) {
      single(s.predicates, section);
    } else if (keyword.is(":task")) {
      s.tasks.push_back(&section);
    } else if (keyword.is(":action")) {
      s.actions.push_back(&section);
    } else if (keyword.is(":method")) {
      s.methods.push_back(&section);
    } else {
      for (const Refusal& r : kUnsupportedSections)
        if (keyword.is(r.keyword))
          source.fail(keyword,
                      "unsupported section " + describe(keyword) + " (" + std::string(r.why) + ")");
      for (std::string_view p : kProblemSections)
        if (keyword.is(p))
          source.fail(keyword,
                      "section " + describe(keyword) + " belongs in a problem, not in a domain");
      source.fail(keyword, "unsupported section " + describe(keyword));
    }
  }
  return s;
}

void read_header(const Source& source, const Node& root, Domain& domain) {
  if (root.children.size() < 2) source.fail(root.end, "expected '(domain NAME)', found ')'");
  const Node& header = root.children[1];
  if (header.is_headed("problem"))
    source.fail(header, "expected '(domain NAME)', found " + describe(header) +
                            " (this is a problem file)");
  if (!header.is_headed("domain"))
    source.fail(header, "expected '(domain NAME)', found " + describe(header));
  if (header.children.size() != 2)
    source.fail(header.children.size() < 2 ? header.end : header.children[2].position,
                "expected '(domain NAME)', found " + describe(header));
  expect_name(source, header.children[1], "a domain name");
  domain.name = header.children[1].text;
  domain.location = source.location(header.children[1]);
}

// Types first named as a parent are declared implicitly (below `object`).
// Types form a DAG: a type declared again adds the parents of the new
// declaration to those it has (IPC 2020's UM-Translog writes
// `Regular_Truck - Regular_Vehicle  Regular_Truck - Truck` on purpose), and
// only a cycle is refused. `object` stands in for "no parent" and is dropped
// once a type has another parent, which already lies below `object`.
void read_types(DomainContext& c, const Node& section) {
  Domain& d = c.domain;
  std::vector<bool> explicit_type(d.types.size(), false);
  // Where each (type, parent) edge was first written, for the cycle message.
  std::unordered_map<std::uint64_t, Position> edge_declared_at;
  auto get_or_create = [&](const Node& name, bool declaring) -> TypeId {
    expect_name(c.source, name, "a type name");
    if (is_reserved_word(name))
      c.source.fail(name, "expected a type name, found " + describe(name));
    const Symbol symbol = declaring ? d.symbols.declare(name.text) : d.symbols.intern(name.text);
    if (auto it = c.index.types.find(symbol); it != c.index.types.end()) {
      if (declaring && !explicit_type[it->second]) d.types[it->second].spelling = name.text;
      return it->second;
    }
    const auto id = static_cast<TypeId>(d.types.size());
    d.types.push_back(Type{symbol, {}, name.text});
    explicit_type.push_back(false);
    c.index.types.emplace(symbol, id);
    return id;
  };

  for (const TypedName& entry : read_typed_list(c.source, section, 1, false)) {
    const TypeId id = get_or_create(*entry.name, true);
    std::vector<TypeId> parents;
    if (entry.type != nullptr && entry.type->is_atom()) {
      parents.push_back(get_or_create(*entry.type, false));
    } else if (entry.type != nullptr) {
      if (entry.type->children.size() < 2)
        c.source.fail(entry.type->end, "expected a type name in 'either', found ')'");
      for (std::size_t i = 1; i < entry.type->children.size(); ++i) {
        const TypeId parent = get_or_create(entry.type->children[i], false);
        if (std::find(parents.begin(), parents.end(), parent) == parents.end())
          parents.push_back(parent);
      }
    }
    if (id == 0) {
      if (!parents.empty() && parents != std::vector<TypeId>{0})
        c.source.fail(*entry.type, "type 'object' is the root of the hierarchy and has no parent");
      continue;
    }
    explicit_type[id] = true;
    if (parents.empty()) parents.push_back(0);
    std::vector<TypeId>& have = d.types[id].parents;
    for (TypeId parent : parents) {
      edge_declared_at.emplace(std::uint64_t{id} << 32 | parent, entry.name->position);
      if (std::find(have.begin(), have.end(), parent) == have.end()) have.push_back(parent);
    }
  }
  for (TypeId t = 1; t < d.types.size(); ++t) {
    std::vector<TypeId>& parents = d.types[t].parents;
    if (parents.size() > 1) std::erase(parents, TypeId{0});
    if (parents.empty()) parents = {0};
  }

  std::vector<std::pair<std::size_t, std::size_t>> edges;
  for (TypeId t = 0; t < d.types.size(); ++t)
    for (TypeId p : d.types[t].parents)
      if (t != 0) edges.emplace_back(t, p);
  if (auto cycle = find_cycle(d.types.size(), edges)) {
    // Reported where the cycle was closed, the last-written of its edges
    // (for a cycle made by a second parent, that declaration), and told
    // from there.
    auto declared_at = [&](std::size_t e) {
      return edge_declared_at.at(std::uint64_t{edges[e].first} << 32 |
                                 static_cast<std::uint64_t>(edges[e].second));
    };
    std::size_t closing = 0;
    for (std::size_t k = 1; k < cycle->size(); ++k) {
      const Position p = declared_at((*cycle)[k]);
      const Position q = declared_at((*cycle)[closing]);
      if (p.line > q.line || (p.line == q.line && p.column > q.column)) closing = k;
    }
    std::string text;
    for (std::size_t k = 0; k < cycle->size(); ++k)
      text += d.name_of(d.types[edges[(*cycle)[(closing + k) % cycle->size()]].first]) + " - ";
    text += d.name_of(d.types[edges[(*cycle)[closing]].first]);
    const Position closed_at = declared_at((*cycle)[closing]);
    c.source.fail(closed_at, "cyclic type hierarchy: " + text);
  }
}

void read_constants(DomainContext& c, const Node& section) {
  Domain& d = c.domain;
  for (const TypedName& entry : read_typed_list(c.source, section, 1, false)) {
    if (entry.type != nullptr && entry.type->is_list())
      c.source.fail(*entry.type, "unsupported construct 'either' in an object declaration");
    const Symbol symbol = d.symbols.declare(entry.name->text);
    if (auto it = c.index.constants.find(symbol); it != c.index.constants.end())
      c.source.fail(*entry.name, "duplicate constant " + describe(*entry.name) +
                                     " (first defined at " + at(d.constants[it->second].location) +
                                     ")");
    const auto type = resolve_type(c.source, d, c.index, entry.type);
    c.index.constants.emplace(symbol, static_cast<std::uint32_t>(d.constants.size()));
    d.constants.push_back(
        Object{symbol, type.alternatives, c.source.location(*entry.name), entry.name->text});
  }
}

void read_predicates(DomainContext& c, const Node& section) {
  Domain& d = c.domain;
  for (std::size_t i = 1; i < section.children.size(); ++i) {
    const Node& item = section.children[i];
    if (!item.is_list() || item.children.empty())
      c.source.fail(
          item, "expected a predicate declaration such as '(on ?x ?y)', found " + describe(item));
    const Node& name = item.children.front();
    expect_name(c.source, name, "a predicate name");
    if (is_reserved_word(name))
      c.source.fail(name, describe(name) + " is a reserved word and cannot name a predicate");
    const Symbol symbol = d.symbols.declare(name.text);
    if (c.index.predicates.count(symbol))
      c.source.fail(name, "duplicate predicate " + describe(name) + " (first defined at " +
                              at(c.predicate_declared_at.at(symbol)) + ")");
    Predicate predicate{symbol, read_parameters(c.source, d, c.index, item, &c), name.text};
    c.predicate_declared_at.emplace(symbol, name.position);
    c.index.predicates.emplace(symbol, static_cast<std::uint32_t>(d.predicates.size()));
    d.predicates.push_back(std::move(predicate));
  }
}

}  // namespace

void DomainContext::warn(Position at, std::string message) const {
  if (warnings != nullptr) warnings->push_back(source.diagnostic(at, std::move(message)));
}

std::vector<Parameter> read_parameters(const Source& source, Domain& domain,
                                       const DomainIndex& index, const Node& list,
                                       const DomainContext* warn_only) {
  expect_list(source, list, "a parameter list such as '(?x - block)'");
  // A predicate declaration `(on ?x ?y)` carries its name first.
  const std::size_t first = warn_only != nullptr ? 1 : 0;
  std::vector<Parameter> parameters;
  for (const TypedName& entry : read_typed_list(source, list, first, true)) {
    const Symbol symbol = domain.symbols.intern(variable_name(*entry.name));
    for (const Parameter& p : parameters) {
      if (p.name != symbol) continue;
      if (warn_only == nullptr)
        source.fail(*entry.name, "duplicate parameter " + describe(*entry.name));
      warn_only->warn(entry.name->position, "duplicate parameter " + describe(*entry.name) +
                                                " (harmless in a predicate declaration)");
    }
    parameters.push_back(Parameter{symbol, resolve_type(source, domain, index, entry.type)});
  }
  return parameters;
}

Domain read_domain_form(const Source& source, const Node& root, std::vector<Diagnostic>* warnings) {
  Domain domain;
  read_header(source, root, domain);
  const Sections sections = classify(source, root);
  DomainContext context{source, domain, DomainIndex{}, warnings, {}};

  if (sections.requirements) read_requirements(source, *sections.requirements, domain.requirements);
  const Symbol object = domain.symbols.intern("object");
  domain.types.push_back(Type{object, {}});
  context.index.types.emplace(object, 0);
  if (sections.types) read_types(context, *sections.types);
  domain.compute_subtype_closure();
  if (sections.constants) read_constants(context, *sections.constants);
  if (sections.predicates) read_predicates(context, *sections.predicates);
  for (const Node* task : sections.tasks) read_task_declaration(context, *task);
  for (const Node* action : sections.actions) read_action(context, *action);
  for (const Node* method : sections.methods) read_method(context, *method);
  return domain;
}

}  // namespace ipem::pddl

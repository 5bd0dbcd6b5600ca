#include "pddl/problem_reader.h"

#include <algorithm>
#include <array>
#include <set>
#include <unordered_set>
#include <utility>

#include "pddl/body_reader.h"
#include "pddl/domain_index.h"
#include "pddl/domain_reader.h"
#include "pddl/network_reader.h"
#include "pddl/requirements.h"

namespace ipem::pddl {

using blackboard::Domain;
using blackboard::GroundAtom;
using blackboard::Object;
using blackboard::Problem;
using blackboard::Symbol;
using blackboard::TypeId;

namespace {

struct Refusal {
  std::string_view keyword;
  std::string_view why;
};

constexpr std::array<Refusal, 4> kUnsupportedSections{{
    {":metric", "plan metrics"},
    {":constraints", "trajectory constraints"},
    {":length", "plan length"},
    {":htnti", "HTN planning with task insertion"},
}};

constexpr std::array<std::string_view, 7> kDomainSections{
    ":types", ":constants", ":predicates", ":action", ":task", ":method", ":functions"};

struct Sections {
  const Node* domain = nullptr;
  const Node* requirements = nullptr;
  const Node* objects = nullptr;
  const Node* htn = nullptr;
  const Node* init = nullptr;
  const Node* goal = nullptr;
};

Sections classify(const Source& source, const Node& root) {
  Sections s;
  for (std::size_t i = 2; i < root.children.size(); ++i) {
    const Node& section = root.children[i];
    if (!section.is_list() || section.children.empty() || !is_keyword(section.children.front()))
      source.fail(section, "expected a section such as '(:init ...)', found " + describe(section));
    const Node& keyword = section.children.front();
    const Node** slot = keyword.is(":domain")         ? &s.domain
                        : keyword.is(":requirements") ? &s.requirements
                        : keyword.is(":objects")      ? &s.objects
                        : keyword.is(":htn")          ? &s.htn
                        : keyword.is(":init")         ? &s.init
                        : keyword.is(":goal")         ? &s.goal
                                                      : nullptr;
    if (slot == nullptr) {
      for (const Refusal& r : kUnsupportedSections)
        if (keyword.is(r.keyword))
          source.fail(keyword,
                      "unsupported section " + describe(keyword) + " (" + std::string(r.why) + ")");
      for (std::string_view d : kDomainSections)
        if (keyword.is(d))
          source.fail(keyword,
                      "section " + describe(keyword) + " belongs in a domain, not in a problem");
      source.fail(keyword, "unsupported section " + describe(keyword));
    }
    if (*slot != nullptr)
      source.fail(keyword, "duplicate section " + describe(keyword) + " (first at " +
                               at((*slot)->position) + ")");
    *slot = &section;
  }
  return s;
}

void read_header(const Source& source, const Node& root, Problem& problem) {
  if (root.children.size() < 2) source.fail(root.end, "expected '(problem NAME)', found ')'");
  const Node& header = root.children[1];
  if (header.is_headed("domain"))
    source.fail(header, "expected '(problem NAME)', found " + describe(header) +
                            " (this is a domain file)");
  if (!header.is_headed("problem") || header.children.size() != 2)
    source.fail(header, "expected '(problem NAME)', found " + describe(header));
  expect_name(source, header.children[1], "a problem name");
  problem.name = header.children[1].text;
  problem.location = source.location(header.children[1]);
}

void check_domain_name(const Source& source, const Domain& domain, const Node& section,
                       Problem& problem, const ReadOptions& options) {
  if (section.children.size() != 2)
    source.fail(section, "expected '(:domain NAME)', found " + describe(section));
  const Node& name = section.children[1];
  expect_name(source, name, "a domain name");
  problem.domain_name = name.text;
  using blackboard::SymbolTable;
  if (SymbolTable::fold(problem.domain_name) == SymbolTable::fold(domain.name)) return;
  std::string message = "problem is for domain " + quote(problem.domain_name) +
                        ", but the domain is " + quote(domain.name);
  // Every competition tool reads such a pair (IPC 2020's HTN problems often
  // name a stand-in: transport-po says `domain_htn`), so only a caller that
  // asks for strictness is refused.
  if (options.strict_domain_name) source.fail(name, message + " (refused under --strict)");
  if (options.warnings != nullptr)
    options.warnings->push_back(
        source.diagnostic(name.position, message + " (read anyway; --strict refuses it)"));
}

// Objects that repeat a domain constant add their types to it (so a problem
// may list its domain's constants); any other repetition is an error.
void read_objects(const Source& source, Domain& domain, const DomainIndex& index,
                  const Node& section, Problem& problem, DomainIndex::Table& object_index) {
  std::unordered_set<std::uint32_t> listed;
  for (const TypedName& entry : read_typed_list(source, section, 1, false)) {
    if (entry.type != nullptr && entry.type->is_list())
      source.fail(*entry.type, "unsupported construct 'either' in an object declaration");
    const auto type = resolve_type(source, domain, index, entry.type);
    const Symbol symbol = domain.symbols.declare(entry.name->text);
    if (auto it = object_index.find(symbol); it != object_index.end()) {
      Object& object = problem.objects[it->second];
      if (it->second >= domain.constants.size() || listed.count(it->second))
        source.fail(*entry.name, "duplicate object " + describe(*entry.name) +
                                     " (first defined at " + at(object.location) + ")");
      listed.insert(it->second);
      for (TypeId t : type.alternatives)
        if (std::find(object.types.begin(), object.types.end(), t) == object.types.end())
          object.types.push_back(t);
      continue;
    }
    object_index.emplace(symbol, static_cast<std::uint32_t>(problem.objects.size()));
    problem.objects.push_back(
        Object{symbol, type.alternatives, source.location(*entry.name), entry.name->text});
  }
}

void read_init(const Source& source, const BodyReader& reader, const Node& section,
               Problem& problem) {
  std::set<GroundAtom> seen;
  for (std::size_t i = 1; i < section.children.size(); ++i) {
    const Node& item = section.children[i];
    if (item.is_list() && !item.children.empty()) {
      const Node& head = item.children.front();
      if (head.is("not"))
        source.fail(head, "negative literals are not allowed in ':init' (it lists what holds)");
      if (head.is("=")) source.fail(head, "unsupported construct '=' in ':init' (numeric fluents)");
      if (head.is("at") && item.children.size() > 1 && is_number(item.children[1]))
        source.fail(head, "unsupported construct 'at' (timed initial literals)");
      refuse_unsupported_construct(source, head);
    }
    const blackboard::Atom atom = reader.atom(item);
    GroundAtom ground{atom.predicate, {}};
    for (const auto& term : atom.args) ground.args.push_back(term.index);
    if (seen.insert(ground).second) problem.init.push_back(std::move(ground));
  }
}

void read_htn(const Source& source, Domain& domain, const DomainIndex& index, const Node& section,
              Problem& problem, const DomainIndex::Table& object_index) {
  static const KeywordSpec kSpecs[] = {
      {{":parameters"}, false},
      {{":subtasks", ":tasks", ":ordered-subtasks", ":ordered-tasks"}, false},
      {{":ordering", ":order"}, false},
      {{":constraints"}, false}};
  const auto values = read_keywords(source, section, 1, kSpecs, ":htn");
  std::vector<blackboard::Parameter> parameters;
  if (values[0]) parameters = read_parameters(source, domain, index, *values[0].value);
  const BodyReader reader(source, domain, index,
                          Scope{&parameters, &problem.objects, &object_index, "object", ""});
  NetworkSyntax network{values[1], false, values[2], values[3]};
  network.ordered = values[1] && (values[1].keyword->is(":ordered-subtasks") ||
                                  values[1].keyword->is(":ordered-tasks"));
  problem.htn = read_network(reader, domain.symbols, network);
  problem.htn.parameters = std::move(parameters);
  problem.has_htn = true;
}

// Reads the :goal: a conjunction whose conjuncts may be existential blocks
// `(exists (?x - t ...) GD)`, at the top level only (under `and`s and other
// such blocks; `exists` anywhere else, `not` around one included, stays
// refused by BodyReader). Each block appends its variables to
// problem.goal_parameters, so sibling blocks that reuse a name make two
// variables, and terms of the goal index that list.
class GoalReader {
 public:
  GoalReader(const Source& source, Domain& domain, const DomainIndex& index, Problem& problem,
             const DomainIndex::Table& object_index)
      : source_(source),
        domain_(domain),
        index_(index),
        problem_(problem),
        object_index_(object_index) {}

  // `visible`: indices into goal_parameters of the variables in scope,
  // innermost block first (BodyReader resolves a name to its first match,
  // so an inner block's variable hides an outer one of the same name).
  void read(const Node& node, const std::vector<std::uint32_t>& visible) {
    if (node.is_headed("and")) {
      for (std::size_t i = 1; i < node.children.size(); ++i) read(node.children[i], visible);
      return;
    }
    if (node.is_headed("exists")) {
      read_exists(node, visible);
      return;
    }
    read_literals(node, visible);
  }

 private:
  void read_exists(const Node& node, const std::vector<std::uint32_t>& visible) {
    if (node.children.size() != 3)
      source_.fail(node.children.front(), "'exists' takes a variable list and a formula, found " +
                                              std::to_string(node.children.size() - 1));
    std::vector<blackboard::Parameter> block =
        read_parameters(source_, domain_, index_, node.children[1]);
    std::vector<std::uint32_t> inner;
    for (blackboard::Parameter& parameter : block) {
      inner.push_back(static_cast<std::uint32_t>(problem_.goal_parameters.size()));
      problem_.goal_parameters.push_back(std::move(parameter));
    }
    inner.insert(inner.end(), visible.begin(), visible.end());
    read(node.children[2], inner);
  }

  // A conjunct without `exists`: read in a scope of the visible variables,
  // then its parameter terms renumbered into goal_parameters.
  void read_literals(const Node& node, const std::vector<std::uint32_t>& visible) {
    std::vector<blackboard::Parameter> scope_parameters;
    for (const std::uint32_t global : visible)
      scope_parameters.push_back(problem_.goal_parameters[global]);
    const BodyReader reader(source_, domain_, index_,
                            Scope{visible.empty() ? nullptr : &scope_parameters, &problem_.objects,
                                  &object_index_, "object", "in a goal outside 'exists'"});
    blackboard::Condition condition = reader.condition(node);
    auto renumber = [&](blackboard::Term& term) {
      if (term.is_parameter()) term.index = visible[term.index];
    };
    for (blackboard::Literal& literal : condition.literals) {
      for (blackboard::Term& term : literal.atom.args) renumber(term);
      problem_.goal.literals.push_back(std::move(literal));
    }
    for (blackboard::Equality& equality : condition.equalities) {
      renumber(equality.lhs);
      renumber(equality.rhs);
      problem_.goal.equalities.push_back(equality);
    }
  }

  const Source& source_;
  Domain& domain_;
  const DomainIndex& index_;
  Problem& problem_;
  const DomainIndex::Table& object_index_;
};

}  // namespace

Problem read_problem_form(const Source& source, Domain& domain, const Node& root,
                          const ReadOptions& options) {
  Problem problem;
  read_header(source, root, problem);
  const Sections sections = classify(source, root);
  if (sections.domain == nullptr)
    source.fail(root.children[1],
                "problem " + quote(problem.name) + " has no '(:domain NAME)' section");
  check_domain_name(source, domain, *sections.domain, problem, options);
  if (sections.requirements) {
    blackboard::Requirements ignored;  // checked only: every supported construct is accepted anyway
    read_requirements(source, *sections.requirements, ignored);
  }

  const DomainIndex index(domain);
  DomainIndex::Table object_index = index.constants;
  problem.objects = domain.constants;
  if (sections.objects)
    read_objects(source, domain, index, *sections.objects, problem, object_index);

  if (sections.htn) read_htn(source, domain, index, *sections.htn, problem, object_index);
  if (sections.init == nullptr) source.fail(root.end, "expected '(:init ...)', found ')'");
  read_init(source,
            BodyReader(source, domain, index,
                       Scope{nullptr, &problem.objects, &object_index, "object", "in ':init'"}),
            *sections.init, problem);
  if (sections.goal) {
    if (sections.goal->children.size() != 2)
      source.fail(
          sections.goal->children.front(),
          "':goal' takes one formula, found " + std::to_string(sections.goal->children.size() - 1));
    GoalReader(source, domain, index, problem, object_index).read(sections.goal->children[1], {});
    problem.has_goal = true;
  }
  if (!problem.has_goal && !problem.has_htn)
    source.fail(root.end, "expected '(:goal ...)' or '(:htn ...)', found ')'");
  return problem;
}

}  // namespace ipem::pddl

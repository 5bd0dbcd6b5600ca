#include "pddl/body_reader.h"

#include <algorithm>
#include <array>
#include <utility>

namespace ipem::pddl {

using blackboard::Atom;
using blackboard::Condition;
using blackboard::Equality;
using blackboard::Literal;
using blackboard::Parameter;
using blackboard::TaskCall;
using blackboard::Term;
using blackboard::TypeSpec;

namespace {

struct Construct {
  std::string_view word;
  std::string_view meaning;
};

// Words of PDDL/HDDL outside the supported language. They are refused by
// name wherever a formula, effect or constraint may stand, so that a file
// using them fails loudly instead of being read as something else.
constexpr std::array<Construct, 28> kUnsupported{{
    {"or", "disjunction"},
    {"imply", "implication"},
    {"forall", "universal quantification"},
    {"exists", "existential quantification"},
    {"when", "conditional effect"},
    {"increase", "numeric effect"},
    {"decrease", "numeric effect"},
    {"assign", "numeric effect"},
    {"scale-up", "numeric effect"},
    {"scale-down", "numeric effect"},
    {"<", "numeric comparison"},
    {">", "numeric comparison"},
    {"<=", "numeric comparison"},
    {">=", "numeric comparison"},
    {"+", "numeric expression"},
    {"-", "numeric expression"},
    {"*", "numeric expression"},
    {"/", "numeric expression"},
    {"preference", "preference"},
    {"always", "trajectory constraint"},
    {"sometime", "trajectory constraint"},
    {"within", "trajectory constraint"},
    {"at-most-once", "trajectory constraint"},
    {"sometime-after", "trajectory constraint"},
    {"sometime-before", "trajectory constraint"},
    {"always-within", "trajectory constraint"},
    {"hold-during", "trajectory constraint"},
    {"hold-after", "trajectory constraint"},
}};

// HDDL's type constraints, refused where :constraints are read (elsewhere
// these words are ordinary predicate names).
constexpr std::array<std::string_view, 4> kTypeConstraints{"sort", "sortof", "type", "typeof"};

bool is_connective(const Node& list) {
  return list.is_headed("and") || list.is_headed("not") || list.is_headed("=");
}

}  // namespace

void refuse_unsupported_construct(const Source& source, const Node& head) {
  if (!head.is_atom()) return;
  for (const Construct& c : kUnsupported)
    if (head.is(c.word))
      source.fail(head,
                  "unsupported construct " + describe(head) + " (" + std::string(c.meaning) + ")");
}

bool is_reserved_word(const Node& name) {
  if (name.is("and") || name.is("not") || name.is("=") || name.is("either")) return true;
  for (const Construct& c : kUnsupported)
    if (name.is(c.word)) return true;
  return false;
}

Term BodyReader::term(const Node& node) const {
  if (node.is_list())
    source_.fail(node, "expected a variable or a " + std::string(scope_.object_word) + ", found " +
                           describe(node));
  if (is_number(node))
    source_.fail(node, "unsupported number " + describe(node) + " (numeric fluents)");
  if (is_keyword(node))
    source_.fail(node, "expected a variable or a " + std::string(scope_.object_word) + ", found " +
                           describe(node));
  if (node.text == "?") source_.fail(node, "expected a variable name after '?'");
  if (is_variable(node)) {
    if (scope_.parameters == nullptr)
      source_.fail(node, "variables are not allowed " + std::string(scope_.place) + ", found " +
                             describe(node));
    if (const auto symbol = domain_.symbols.find(variable_name(node))) {
      const auto& params = *scope_.parameters;
      for (std::uint32_t i = 0; i < params.size(); ++i)
        if (params[i].name == *symbol) return Term::parameter(i);
    }
    source_.fail(node, "undefined variable " + describe(node));
  }
  if (scope_.object_index != nullptr)
    if (const auto id = DomainIndex::find(*scope_.object_index, domain_.symbols, node.text))
      return Term::constant(*id);
  source_.fail(node, "undefined " + std::string(scope_.object_word) + " " + describe(node));
}

void BodyReader::check_fits(const Node& node, const Term& term, const TypeSpec& want,
                            std::string_view callee, std::size_t position) const {
  std::string what;
  std::string have;
  if (term.is_parameter()) {
    const TypeSpec& type = (*scope_.parameters)[term.index].type;
    if (spec_fits(domain_, type, want)) return;
    what = "variable";
    have = type_name(domain_, type);
  } else {
    const auto& types = (*scope_.objects)[term.index].types;
    if (domain_.fits(types, want)) return;
    what = std::string(scope_.object_word);
    have = type_name(domain_, types);
  }
  source_.fail(node, what + " " + describe(node) + " of type '" + have +
                         "' does not fit parameter " + std::to_string(position + 1) + " of '" +
                         std::string(callee) + "' (expected '" + type_name(domain_, want) + "')");
}

void BodyReader::check_arguments(const Node& list, std::string_view kind, std::string_view name,
                                 const std::vector<Parameter>& parameters,
                                 std::vector<Term>& args) const {
  const std::size_t found = list.children.size() - 1;
  if (found != parameters.size())
    source_.fail(list.children.front(), std::string(kind) + " '" + std::string(name) + "' takes " +
                                            count_of(parameters.size(), "argument") + ", found " +
                                            std::to_string(found));
  for (std::size_t i = 0; i < found; ++i) {
    const Node& arg = list.children[i + 1];
    const Term t = term(arg);
    check_fits(arg, t, parameters[i].type, name, i);
    args.push_back(t);
  }
}

Atom BodyReader::atom(const Node& list) const {
  if (!list.is_list() || list.children.empty())
    source_.fail(list, "expected an atom, found " + describe(list));
  const Node& head = list.children.front();
  refuse_unsupported_construct(source_, head);
  expect_name(source_, head, "a predicate name");
  const auto id = DomainIndex::find(index_.predicates, domain_.symbols, head.text);
  if (!id) source_.fail(head, "undefined predicate " + describe(head));
  Atom atom;
  atom.predicate = *id;
  const auto& predicate = domain_.predicates[*id];
  check_arguments(list, "predicate", domain_.name_of(predicate), predicate.parameters, atom.args);
  return atom;
}

Equality BodyReader::equality(const Node& list, bool equal) const {
  const std::size_t found = list.children.size() - 1;
  for (std::size_t i = 1; i < list.children.size(); ++i)
    if (list.children[i].is_list())
      source_.fail(list.children[i],
                   "unsupported construct '=' on a function term (numeric fluents)");
  if (found != 2)
    source_.fail(list.children.front(), "'=' takes 2 terms, found " + std::to_string(found));
  return Equality{term(list.children[1]), term(list.children[2]), equal};
}

Condition BodyReader::condition(const Node& node, IvarRule ivars) const {
  Condition out;
  add_condition(node, out, ivars);
  return out;
}

void BodyReader::add_condition(const Node& node, Condition& out, IvarRule ivars) const {
  if (node.is_atom()) source_.fail(node, "expected a formula, found " + describe(node));
  if (node.children.empty()) return;  // `()`: the empty conjunction
  const Node& head = node.children.front();
  if (head.is_list()) source_.fail(node, "expected a formula, found " + describe(node));
  if (head.is("and")) {
    for (std::size_t i = 1; i < node.children.size(); ++i)
      add_condition(node.children[i], out, ivars);
    return;
  }
  if (head.is("not")) {
    if (node.children.size() != 2)
      source_.fail(head,
                   "'not' takes one formula, found " + std::to_string(node.children.size() - 1));
    const Node& inner = node.children[1];
    if (inner.is_headed("=")) {
      out.equalities.push_back(equality(inner, false));
      return;
    }
    if (inner.is_headed("and") || inner.is_headed("not"))
      source_.fail(head, "unsupported construct 'not' around " + describe(inner.children.front()) +
                             " (only atoms and '=' can be negated)");
    if (inner.is_list() && !inner.children.empty())
      refuse_unsupported_construct(source_, inner.children.front());
    out.literals.push_back(Literal{atom(inner), false});
    return;
  }
  if (head.is("=")) {
    const Equality e = equality(node, true);
    if (ivars.ivars != nullptr && e.lhs.is_parameter() != e.rhs.is_parameter()) {
      const Term& variable = e.lhs.is_parameter() ? e.lhs : e.rhs;
      const std::size_t var_pos = e.lhs.is_parameter() ? 1 : 2;
      if (std::binary_search(ivars.ivars->begin(), ivars.ivars->end(), variable.index))
        source_.fail(node, "ivar " + describe(node.children[var_pos]) + " of action '" +
                               std::string(ivars.action) + "' may not be equated with the " +
                               std::string(scope_.object_word) + " " +
                               describe(node.children[3 - var_pos]));
    }
    out.equalities.push_back(e);
    return;
  }
  out.literals.push_back(Literal{atom(node), true});
}

std::vector<Literal> BodyReader::effects(const Node& node) const {
  std::vector<Literal> out;
  add_effect(node, out);
  return out;
}

void BodyReader::add_effect(const Node& node, std::vector<Literal>& out) const {
  if (node.is_atom()) source_.fail(node, "expected an effect, found " + describe(node));
  if (node.children.empty()) return;
  const Node& head = node.children.front();
  if (head.is_list()) source_.fail(node, "expected an effect, found " + describe(node));
  if (head.is("and")) {
    for (std::size_t i = 1; i < node.children.size(); ++i) add_effect(node.children[i], out);
    return;
  }
  if (head.is("=")) source_.fail(head, "'=' is a condition and may not appear in an effect");
  if (head.is("not")) {
    if (node.children.size() != 2)
      source_.fail(head, "'not' takes one atom, found " + std::to_string(node.children.size() - 1));
    const Node& inner = node.children[1];
    if (inner.is_headed("="))
      source_.fail(inner, "'=' is a condition and may not appear in an effect");
    if (inner.is_list() && is_connective(inner))
      source_.fail(inner, "expected an atom inside 'not', found " + describe(inner));
    if (inner.is_list() && !inner.children.empty())
      refuse_unsupported_construct(source_, inner.children.front());
    out.push_back(Literal{atom(inner), false});
    return;
  }
  out.push_back(Literal{atom(node), true});
}

TaskCall BodyReader::task_call(const Node& list, bool allow_primitive) const {
  if (!list.is_list() || list.children.empty())
    source_.fail(list, "expected a task, found " + describe(list));
  const Node& head = list.children.front();
  expect_name(source_, head, "a task name");
  TaskCall call;
  if (const auto task = DomainIndex::find(index_.tasks, domain_.symbols, head.text)) {
    call.kind = TaskCall::Kind::kCompound;
    call.index = *task;
    const auto& t = domain_.tasks[*task];
    check_arguments(list, "task", domain_.name_of(t), t.parameters, call.args);
    return call;
  }
  const auto action = DomainIndex::find(index_.actions, domain_.symbols, head.text);
  if (action && !allow_primitive)
    source_.fail(head, describe(head) + " is an action, not a compound task");
  if (!action)
    source_.fail(head,
                 std::string(allow_primitive ? "undefined task or action " : "undefined task ") +
                     describe(head));
  call.kind = TaskCall::Kind::kPrimitive;
  call.index = *action;
  const auto& a = domain_.actions[*action];
  check_arguments(list, "action", domain_.name_of(a), a.parameters, call.args);
  return call;
}

std::vector<Equality> BodyReader::constraints(const Node& node) const {
  std::vector<Equality> out;
  add_constraint(node, out);
  return out;
}

void BodyReader::add_constraint(const Node& node, std::vector<Equality>& out) const {
  const std::string expected = "expected '(= a b)' or '(not (= a b))', found ";
  if (node.is_atom()) source_.fail(node, expected + describe(node));
  if (node.children.empty()) return;
  const Node& head = node.children.front();
  if (head.is("and")) {
    for (std::size_t i = 1; i < node.children.size(); ++i) add_constraint(node.children[i], out);
    return;
  }
  if (head.is("=")) {
    out.push_back(equality(node, true));
    return;
  }
  if (head.is("not") && node.children.size() == 2 && node.children[1].is_headed("=")) {
    out.push_back(equality(node.children[1], false));
    return;
  }
  const Node& inner = head.is("not") && node.children.size() == 2 && node.children[1].is_list() &&
                              !node.children[1].children.empty()
                          ? node.children[1].children.front()
                          : head;
  for (std::string_view word : kTypeConstraints)
    if (inner.is(word))
      source_.fail(inner, "unsupported construct " + describe(inner) + " (type constraint)");
  refuse_unsupported_construct(source_, inner);
  source_.fail(node, expected + describe(node));
}

}  // namespace ipem::pddl

#include "sim/scenario_syntax.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <utility>

#include "pddl/diagnostic.h"

namespace ipem::sim::scenario_syntax {

namespace bb = ipem::blackboard;

namespace {

constexpr std::size_t kMaxShown = 40;

std::string fold(std::string_view text) { return bb::SymbolTable::fold(text); }

std::string shorten(std::string_view text) {
  return text.size() > kMaxShown ? std::string(text.substr(0, kMaxShown)) + "..."
                                 : std::string(text);
}

// A number spelled completely by `text` (std::from_chars: no '+', no hex).
bool parse_number(const std::string& text, double& value) {
  const char* end = text.data() + text.size();
  auto [stop, error] = std::from_chars(text.data(), end, value);
  return error == std::errc() && stop == end && std::isfinite(value);
}

const std::string& name_of(const bb::PlanningTask& task, bb::Symbol symbol) {
  return task.domain.symbols.name(symbol);
}

std::string term_as_written(const bb::PlanningTask& task, const bb::ActionSchema& schema,
                            const bb::Term& term) {
  if (term.is_parameter()) return "?" + name_of(task, schema.parameters[term.index].name);
  return name_of(task, task.problem.objects[term.index].name);
}

// A literal's shape before its names are resolved: sign, the atom's list.
struct LiteralShape {
  bool positive = true;
  const Node* atom = nullptr;
};

LiteralShape literal_shape(const Source& source, const Node& node, std::string_view example) {
  const std::string expected = "expected a literal such as " + std::string(example);
  if (!node.is_list() || node.children.empty()) {
    source.fail(node, expected + ", found " + describe(node));
  }
  LiteralShape shape{true, &node};
  if (node.is_headed("not")) {
    if (node.children.size() != 2 || !node.children[1].is_list() ||
        node.children[1].children.empty()) {
      source.fail(node,
                  "expected '(not (predicate ...))' with one atom inside, found " + describe(node));
    }
    shape = {false, &node.children[1]};
  }
  const Node& head = shape.atom->children.front();
  if (!is_name(head)) source.fail(head, "expected a predicate name, found " + describe(head));
  return shape;
}

bb::PredicateId find_predicate(const Source& source, const bb::PlanningTask& task,
                               const Node& name) {
  const std::string folded = fold(name.text);
  std::vector<std::string> known;
  for (bb::PredicateId i = 0; i < task.domain.predicates.size(); ++i) {
    const std::string& predicate = name_of(task, task.domain.predicates[i].name);
    if (fold(predicate) == folded) return i;
    known.push_back(predicate);
  }
  source.fail(name,
              "unknown predicate " + describe(name) + "; the domain has " + join_names(known));
}

}  // namespace

void Source::fail(pddl::Position at, std::string message) const {
  throw pddl::ReadError({file_, at.line, at.column, std::move(message)});
}

std::string describe(const Node& node) {
  if (node.is_atom()) return "'" + shorten(node.text) + "'";
  if (node.children.empty()) return "'()'";
  const Node& head = node.children.front();
  if (head.is_list()) return "'((...) ...)'";
  return "'(" + shorten(head.text) + (node.children.size() > 1 ? " ...)'" : ")'");
}

std::string at(pddl::Position position) {
  return std::to_string(position.line) + ":" + std::to_string(position.column);
}

std::string join_names(const std::vector<std::string>& names, std::size_t limit,
                       std::string_view conjunction) {
  if (names.empty()) return "none";
  const std::size_t shown = std::min(names.size(), limit);
  std::string out;
  for (std::size_t i = 0; i < shown; ++i) {
    if (i > 0) {
      out +=
          (i + 1 == shown && shown == names.size()) ? " " + std::string(conjunction) + " " : ", ";
    }
    out += names[i];
  }
  if (shown < names.size()) out += ", ...";
  return out;
}

std::string show_time(Time time) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", time);
  return text;
}

bool is_keyword(const Node& node) {
  return node.is_atom() && node.text.size() > 1 && node.text.front() == ':';
}

bool is_variable(const Node& node) {
  return node.is_atom() && node.text.size() > 1 && node.text.front() == '?';
}

bool is_name(const Node& node) {
  double ignored = 0;
  return node.is_atom() && !node.text.empty() && node.text.front() != ':' &&
         node.text.front() != '?' && !parse_number(node.text, ignored);
}

Time read_time(const Source& source, const Node& node, std::string_view what) {
  double value = 0;
  if (!node.is_atom() || !parse_number(node.text, value) || value < 0) {
    source.fail(node,
                "expected " + std::string(what) + " (a number >= 0), found " + describe(node));
  }
  return value;
}

Time read_positive_time(const Source& source, const Node& node, std::string_view what) {
  double value = 0;
  if (!node.is_atom() || !parse_number(node.text, value) || value <= 0) {
    source.fail(node, "expected " + std::string(what) + " (a number > 0), found " + describe(node));
  }
  return value;
}

double read_probability(const Source& source, const Node& node) {
  double value = 0;
  if (!node.is_atom() || !parse_number(node.text, value) || value < 0 || value > 1) {
    source.fail(node, "expected a probability (a number in [0, 1]), found " + describe(node));
  }
  return value;
}

std::uint64_t read_count(const Source& source, const Node& node, std::string_view what) {
  std::uint64_t value = 0;
  const char* begin = node.text.data();
  const char* end = begin + node.text.size();
  auto [stop, error] = std::from_chars(begin, end, value);
  if (!node.is_atom() || node.text.empty() || error != std::errc() || stop != end) {
    source.fail(
        node, "expected " + std::string(what) + " (a whole number >= 0), found " + describe(node));
  }
  return value;
}

std::vector<Option> read_options(const Source& source, const Node& form, std::size_t first,
                                 std::span<const OptionSpec> specs, std::string_view form_name) {
  std::vector<std::string> known;
  for (const OptionSpec& spec : specs) known.push_back(std::string(spec.keyword));
  std::vector<Option> options;
  const auto& items = form.children;
  for (std::size_t i = first; i < items.size();) {
    const Node& keyword = items[i];
    if (!is_keyword(keyword)) {
      source.fail(keyword, "expected a keyword of " + std::string(form_name) + " (" +
                               join_names(known, 12, "or") + "), found " + describe(keyword));
    }
    const std::string folded = fold(keyword.text);
    auto spec = std::find_if(specs.begin(), specs.end(),
                             [&](const OptionSpec& s) { return s.keyword == folded; });
    if (spec == specs.end()) {
      source.fail(keyword, "unknown keyword " + describe(keyword) + " in " +
                               std::string(form_name) + "; expected " +
                               join_names(known, 12, "or"));
    }
    if (!spec->repeatable) {
      for (const Option& seen : options) {
        if (fold(seen.keyword->text) == folded) {
          source.fail(keyword, describe(keyword) + " is given twice in " + std::string(form_name) +
                                   " (first at " + at(seen.keyword->position) + ")");
        }
      }
    }
    Option option{&keyword, {}};
    for (std::size_t v = 1; v <= spec->values; ++v) {
      if (i + v >= items.size() || is_keyword(items[i + v])) {
        source.fail(i + v < items.size() ? items[i + v].position : form.end,
                    describe(keyword) + " needs " + std::to_string(spec->values) +
                        (spec->values == 1 ? " value" : " values") + ", found " +
                        (i + v < items.size() ? describe(items[i + v]) : "')'"));
      }
      option.values.push_back(&items[i + v]);
    }
    options.push_back(std::move(option));
    i += 1 + spec->values;
  }
  return options;
}

bb::ActionId find_action(const Source& source, const bb::PlanningTask& task, const Node& name) {
  if (!is_name(name)) source.fail(name, "expected an action name, found " + describe(name));
  const std::string folded = fold(name.text);
  std::vector<std::string> known;
  for (bb::ActionId i = 0; i < task.domain.actions.size(); ++i) {
    if (fold(name_of(task, task.domain.actions[i].name)) == folded) return i;
    known.push_back(name_of(task, task.domain.actions[i].name));
  }
  source.fail(
      name, "unknown action " + describe(name) + "; the domain's actions are " + join_names(known));
}

bb::ObjectId find_object(const Source& source, const bb::PlanningTask& task, const Node& name) {
  if (!is_name(name)) {
    source.fail(name, "expected an object name, found " + describe(name) +
                          (is_variable(name) ? " (literals here are ground)" : ""));
  }
  const std::string folded = fold(name.text);
  std::vector<std::string> known;
  for (bb::ObjectId i = 0; i < task.problem.objects.size(); ++i) {
    if (fold(name_of(task, task.problem.objects[i].name)) == folded) return i;
    known.push_back(name_of(task, task.problem.objects[i].name));
  }
  source.fail(name, "unknown object " + describe(name) + "; the problem's objects are " +
                        join_names(known, 20));
}

std::string action_name(const bb::PlanningTask& task, bb::ActionId action) {
  return name_of(task, task.domain.actions[action].name);
}

std::string type_name(const bb::PlanningTask& task, const bb::TypeSpec& spec) {
  if (spec.alternatives.size() == 1) {
    return name_of(task, task.domain.types[spec.alternatives.front()].name);
  }
  std::string out = "(either";
  for (bb::TypeId type : spec.alternatives)
    out += " " + name_of(task, task.domain.types[type].name);
  return out + ")";
}

std::vector<GroundLiteral> read_ground_literals(const Source& source, const bb::PlanningTask& task,
                                                const Node& node) {
  std::vector<const Node*> items;
  if (node.is_headed("and")) {
    if (node.children.size() < 2) {
      source.fail(node, "expected at least one literal in '(and ...)', found '(and)'");
    }
    for (std::size_t i = 1; i < node.children.size(); ++i) items.push_back(&node.children[i]);
  } else {
    items.push_back(&node);
  }
  std::vector<GroundLiteral> literals;
  for (const Node* item : items) {
    const LiteralShape shape = literal_shape(source, *item, "'(on a b)' or '(not (on a b))'");
    const Node& head = shape.atom->children.front();
    GroundLiteral literal;
    literal.positive = shape.positive;
    literal.atom.predicate = find_predicate(source, task, head);
    const bb::Predicate& predicate = task.domain.predicates[literal.atom.predicate];
    const std::size_t arity = shape.atom->children.size() - 1;
    if (arity != predicate.parameters.size()) {
      source.fail(*shape.atom, "(" + name_of(task, predicate.name) + " ...) takes " +
                                   std::to_string(predicate.parameters.size()) +
                                   " arguments, found " + std::to_string(arity));
    }
    for (std::size_t i = 0; i < arity; ++i) {
      const Node& arg = shape.atom->children[i + 1];
      const bb::ObjectId object = find_object(source, task, arg);
      const bb::TypeSpec& wanted = predicate.parameters[i].type;
      if (!task.domain.fits(task.problem.objects[object].types, wanted)) {
        source.fail(arg, "object " + describe(arg) + " is not a " + type_name(task, wanted) +
                             ", as argument " + std::to_string(i + 1) + " of (" +
                             name_of(task, predicate.name) + " ...) requires");
      }
      literal.atom.args.push_back(object);
    }
    literals.push_back(std::move(literal));
  }
  return literals;
}

std::string written_effect(const bb::PlanningTask& task, bb::ActionId action,
                           std::uint32_t effect) {
  const bb::ActionSchema& schema = task.domain.actions[action];
  const bb::Literal& literal = schema.effects[effect];
  std::string atom = "(" + name_of(task, task.domain.predicates[literal.atom.predicate].name);
  for (const bb::Term& term : literal.atom.args) atom += " " + term_as_written(task, schema, term);
  atom += ")";
  return literal.positive ? atom : "(not " + atom + ")";
}

std::vector<std::uint32_t> match_effect(const Source& source, const bb::PlanningTask& task,
                                        bb::ActionId action, const Node& node) {
  const LiteralShape shape =
      literal_shape(source, node, "'(clear ?from)' or '(not (on ?b ?from))'");
  const bb::ActionSchema& schema = task.domain.actions[action];
  const auto& written = shape.atom->children;
  std::vector<std::uint32_t> matches;
  std::vector<std::string> effects;
  for (std::uint32_t e = 0; e < schema.effects.size(); ++e) {
    effects.push_back(written_effect(task, action, e));
    const bb::Literal& literal = schema.effects[e];
    if (literal.positive != shape.positive || literal.atom.args.size() + 1 != written.size() ||
        name_of(task, task.domain.predicates[literal.atom.predicate].name) !=
            fold(written.front().text)) {
      continue;
    }
    bool same = true;
    for (std::size_t i = 0; same && i < literal.atom.args.size(); ++i) {
      same = written[i + 1].is_atom() &&
             fold(term_as_written(task, schema, literal.atom.args[i])) == fold(written[i + 1].text);
    }
    if (same) matches.push_back(e);
  }
  if (matches.empty()) {
    source.fail(node, "action '" + action_name(task, action) + "' has no effect written " +
                          describe(node) + "; its effects are " + join_names(effects, 50));
  }
  return matches;
}

std::vector<std::uint32_t> match_effects(const Source& source, const bb::PlanningTask& task,
                                         bb::ActionId action, const Node& node) {
  if (!node.is_list()) {
    source.fail(node, "expected a list of effects such as '((clear ?from))' or '()', found " +
                          describe(node));
  }
  // `(clear ?from)` alone is one effect; `((clear ?from) ...)` and
  // `(and ...)` are lists of them.
  if (!node.children.empty() && node.children.front().is_atom() && !node.is_headed("and")) {
    return match_effect(source, task, action, node);
  }
  std::vector<std::uint32_t> indices;
  for (std::size_t i = node.is_headed("and") ? 1 : 0; i < node.children.size(); ++i) {
    for (std::uint32_t e : match_effect(source, task, action, node.children[i])) {
      if (std::find(indices.begin(), indices.end(), e) == indices.end()) indices.push_back(e);
    }
  }
  return indices;
}

}  // namespace ipem::sim::scenario_syntax

#include "pddl/syntax.h"

#include <cctype>
#include <cstdlib>

namespace ipem::pddl {
namespace {

constexpr std::size_t kMaxShown = 40;

std::string alternatives(const std::vector<std::string>& words) {
  std::string out;
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (i > 0) out += i + 1 == words.size() ? " or " : ", ";
    out += words[i];
  }
  return out;
}

bool matches(const KeywordSpec& spec, const Node& node) {
  for (std::string_view spelling : spec.spellings)
    if (node.is(spelling)) return true;
  return false;
}

}  // namespace

Diagnostic Source::diagnostic(Position at, std::string message) const {
  return {file_, at.line, at.column, std::move(message)};
}

void Source::fail(Position at, std::string message) const {
  throw ReadError(diagnostic(at, std::move(message)));
}

blackboard::SourceLocation Source::location(const Node& node) const {
  return {file_, node.position.line, node.position.column};
}

std::string quote(std::string_view text) {
  if (text.size() > kMaxShown) return "'" + std::string(text.substr(0, kMaxShown)) + "...'";
  return "'" + std::string(text) + "'";
}

std::string describe(const Node& node) {
  if (node.is_atom()) return quote(node.text);
  if (node.children.empty()) return "'()'";
  const Node& head = node.children.front();
  if (head.is_list()) return "'((...) ...)'";
  std::string text =
      head.text.size() > kMaxShown ? head.text.substr(0, kMaxShown) + "..." : head.text;
  return "'(" + text + (node.children.size() > 1 ? " ...)'" : ")'");
}

std::string at(Position position) {
  return std::to_string(position.line) + ":" + std::to_string(position.column);
}

std::string at(const blackboard::SourceLocation& location) {
  return at(Position{location.line, location.column});
}

std::string count_of(std::size_t n, std::string_view singular) {
  return std::to_string(n) + " " + std::string(singular) + (n == 1 ? "" : "s");
}

bool is_variable(const Node& node) {
  return node.is_atom() && node.text.size() > 1 && node.text.front() == '?';
}

bool is_keyword(const Node& node) {
  return node.is_atom() && node.text.size() > 1 && node.text.front() == ':';
}

bool is_number(const Node& node) {
  if (!node.is_atom() || node.text.empty()) return false;
  const std::string& t = node.text;
  std::size_t i = (t[0] == '-' || t[0] == '+') ? 1 : 0;
  bool digit = false;
  bool dot = false;
  for (; i < t.size(); ++i) {
    if (std::isdigit(static_cast<unsigned char>(t[i]))) {
      digit = true;
    } else if (t[i] == '.' && !dot) {
      dot = true;
    } else {
      return false;
    }
  }
  return digit;
}

std::string_view variable_name(const Node& node) { return std::string_view(node.text).substr(1); }

void expect_name(const Source& source, const Node& node, std::string_view what) {
  if (node.is_atom() && node.text.front() != '?' && node.text.front() != ':' && !is_number(node) &&
      node.text != "-")
    return;
  source.fail(node, "expected " + std::string(what) + ", found " + describe(node));
}

void expect_list(const Source& source, const Node& node, std::string_view what) {
  if (node.is_list()) return;
  source.fail(node, "expected " + std::string(what) + ", found " + describe(node));
}

std::vector<KeywordValue> read_keywords(const Source& source, const Node& form, std::size_t first,
                                        std::span<const KeywordSpec> specs,
                                        std::string_view form_name) {
  std::vector<KeywordValue> values(specs.size());
  std::size_t next_spec = 0;
  // What may come next: the optional specs up to and including the first
  // required one, or ')' when none is required any more.
  auto expected_here = [&]() {
    std::vector<std::string> words;
    for (std::size_t s = next_spec; s < specs.size(); ++s) {
      words.push_back("'" + std::string(specs[s].spellings.front()) + "'");
      if (specs[s].required) return alternatives(words);
    }
    words.push_back("')'");
    return alternatives(words);
  };

  const auto& items = form.children;
  for (std::size_t i = first; i < items.size(); i += 2) {
    const Node& keyword = items[i];
    if (!is_keyword(keyword))
      source.fail(keyword, "expected " + expected_here() + ", found " + describe(keyword));
    std::size_t found = next_spec;
    while (found < specs.size() && !matches(specs[found], keyword)) ++found;
    if (found == specs.size()) {
      for (std::size_t s = 0; s < next_spec; ++s)
        if (matches(specs[s], keyword))
          source.fail(keyword, "expected " + expected_here() + ", found " + describe(keyword) +
                                   " (repeated or out of order)");
      source.fail(keyword, "unsupported keyword " + describe(keyword) + " in '" +
                               std::string(form_name) + "'");
    }
    for (std::size_t s = next_spec; s < found; ++s)
      if (specs[s].required)
        source.fail(keyword, "expected '" + std::string(specs[s].spellings.front()) + "', found " +
                                 describe(keyword));
    if (i + 1 >= items.size())
      source.fail(form.end, "expected a value after " + describe(keyword) + ", found ')'");
    if (is_keyword(items[i + 1]))
      source.fail(items[i + 1], "expected a value after " + describe(keyword) + ", found " +
                                    describe(items[i + 1]));
    values[found] = {&keyword, &items[i + 1]};
    next_spec = found + 1;
  }
  for (std::size_t s = next_spec; s < specs.size(); ++s)
    if (specs[s].required)
      source.fail(form.end,
                  "expected '" + std::string(specs[s].spellings.front()) + "', found ')'");
  return values;
}

std::vector<TypedName> read_typed_list(const Source& source, const Node& list, std::size_t first,
                                       bool variables) {
  std::vector<TypedName> entries;
  std::size_t untyped_from = 0;  // first entry still waiting for its type
  const auto& items = list.children;
  for (std::size_t i = first; i < items.size(); ++i) {
    const Node& item = items[i];
    if (item.is("-")) {
      if (untyped_from == entries.size())
        source.fail(
            item, std::string("expected ") + (variables ? "a variable" : "a name") + " before '-'");
      if (i + 1 >= items.size()) source.fail(list.end, "expected a type after '-', found ')'");
      const Node& type = items[++i];
      if (type.is_atom()) {
        expect_name(source, type, "a type after '-'");
      } else if (!type.is_headed("either")) {
        source.fail(type, "expected a type after '-', found " + describe(type));
      }
      for (std::size_t e = untyped_from; e < entries.size(); ++e) entries[e].type = &type;
      untyped_from = entries.size();
      continue;
    }
    if (item.is("?")) source.fail(item, "expected a variable name after '?'");
    if (variables) {
      if (!is_variable(item)) source.fail(item, "expected a variable, found " + describe(item));
    } else {
      expect_name(source, item, "a name");
    }
    entries.push_back({&item, nullptr});
  }
  return entries;
}

}  // namespace ipem::pddl

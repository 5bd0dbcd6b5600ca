#pragma once
// Shared vocabulary of the domain and problem readers: raising errors at a
// node, describing what was found, walking `:keyword value` forms in their
// grammar order, and splitting typed lists. Internal to pddl.

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "blackboard/schema.h"
#include "pddl/diagnostic.h"
#include "pddl/sexpr.h"

namespace ipem::pddl {

// The file being read: turns positions into Diagnostics and ReadErrors.
class Source {
 public:
  explicit Source(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  Diagnostic diagnostic(Position at, std::string message) const;
  [[noreturn]] void fail(Position at, std::string message) const;
  [[noreturn]] void fail(const Node& at, std::string message) const {
    fail(at.position, std::move(message));
  }
  blackboard::SourceLocation location(const Node& node) const;

 private:
  std::string file_;
};

// `'text'` for an atom (shortened when long), `'(head ...)'` for a list:
// what an error message shows after "found".
std::string describe(const Node& node);
// `'text'`, shortened when long.
std::string quote(std::string_view text);
// "line:col", for messages that mention a second place.
std::string at(Position position);
std::string at(const blackboard::SourceLocation& location);
// "1 argument" / "3 arguments".
std::string count_of(std::size_t n, std::string_view singular);

bool is_variable(const Node& node);  // `?name`
bool is_keyword(const Node& node);   // `:name`
bool is_number(const Node& node);    // `3`, `-2.5`, `.5`
// The name of a variable atom without its leading '?'.
std::string_view variable_name(const Node& node);

// Fails unless `node` is a plain name (not a list, variable, keyword or
// number); `what` says what was expected, e.g. "a predicate name".
void expect_name(const Source& source, const Node& node, std::string_view what);
// Fails unless `node` is a list.
void expect_list(const Source& source, const Node& node, std::string_view what);

// One `:keyword value` slot of a form, in grammar order. `spellings` are
// synonyms (`:subtasks`, `:tasks`, ...).
struct KeywordSpec {
  std::vector<std::string_view> spellings;
  bool required = false;
};

// What read_keywords found for one spec: the keyword atom and its value, or
// both null when an optional slot was absent.
struct KeywordValue {
  const Node* keyword = nullptr;
  const Node* value = nullptr;
  explicit operator bool() const { return value != nullptr; }
};

// Reads `form.children[first..]` as `:keyword value` pairs that must follow
// `specs` in order. Refuses a missing required keyword ("expected
// ':parameters', found ':precondition'"), a repeated or misplaced one, a
// keyword without value, and any keyword not in `specs` ("unsupported
// keyword ':duration' in ':action'"). `form_name` names the form in messages.
std::vector<KeywordValue> read_keywords(const Source& source, const Node& form, std::size_t first,
                                        std::span<const KeywordSpec> specs,
                                        std::string_view form_name);

// One entry of a typed list `a b - t c`: the name and its type node (null
// when untyped, which means `object`).
struct TypedName {
  const Node* name = nullptr;
  const Node* type = nullptr;
};

// Splits `items[first..]` as a PDDL typed list. With `variables`, every name
// must be `?x`; otherwise a plain name.
std::vector<TypedName> read_typed_list(const Source& source, const Node& list, std::size_t first,
                                       bool variables);

}  // namespace ipem::pddl

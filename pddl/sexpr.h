#pragma once
// The second stage of the reader: tokens to a tree of s-expressions. Every
// node keeps where it starts (and a list where it ends), which is what lets
// the domain and problem readers name file:line:col in each message.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "pddl/lexer.h"

namespace ipem::pddl {

// An atom (name, variable, keyword, number...) or a parenthesised list.
struct Node {
  enum class Kind : std::uint8_t { kAtom, kList };
  Kind kind = Kind::kAtom;
  std::string text;   // the atom as written; empty for lists
  Position position;  // the atom's first byte or the list's '('
  Position end;       // the list's ')'; for an atom, its position
  std::vector<Node> children;

  bool is_atom() const { return kind == Kind::kAtom; }
  bool is_list() const { return kind == Kind::kList; }
  // True for an atom spelled `word`, ignoring case (`word` is lower case).
  bool is(std::string_view word) const;
  // True for a list whose first child is the atom `word` (ignoring case).
  bool is_headed(std::string_view word) const;
};

// Lists nest at most this deep; deeper input is refused rather than risking
// the stack of a reader that recurses over the tree.
inline constexpr std::size_t kMaxNesting = 512;

// Parses `text`, which must hold exactly one list (a PDDL file is one
// `(define ...)` form), and returns it. Throws ReadError on unbalanced
// parentheses, naming where the unclosed list opened or where the stray ')'
// is, on anything after the form, and on nesting beyond kMaxNesting.
Node parse_document(std::string_view text, const std::string& file);

}  // namespace ipem::pddl

#include "pddl/sexpr.h"

#include <optional>
#include <utility>

#include "pddl/diagnostic.h"

namespace ipem::pddl {
namespace {

bool equals_folded(std::string_view text, std::string_view lower_word) {
  if (text.size() != lower_word.size()) return false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    if (c != lower_word[i]) return false;
  }
  return true;
}

std::string at(Position p) { return std::to_string(p.line) + ":" + std::to_string(p.column); }

[[noreturn]] void fail(const std::string& file, Position p, std::string message) {
  throw ReadError({file, p.line, p.column, "unbalanced parentheses: " + std::move(message)});
}

// A section such as `(:action` sits directly inside the top-level form. One
// found deeper almost always means a ')' is missing in the section around
// it, which is a far better hint than the position of `(define`.
struct MisplacedSection {
  Position section;    // the nested `(:keyword`
  Position enclosing;  // the top-level section it ended up inside
  std::string keyword;
};

}  // namespace

bool Node::is(std::string_view word) const { return is_atom() && equals_folded(text, word); }

bool Node::is_headed(std::string_view word) const {
  return is_list() && !children.empty() && children.front().is(word);
}

Node parse_document(std::string_view text, const std::string& file) {
  Lexer lexer(text, file);
  std::vector<Node> open;  // open[0] is the top-level form
  std::optional<MisplacedSection> misplaced;

  for (Token token = lexer.next();; token = lexer.next()) {
    switch (token.kind) {
      case Token::Kind::kOpen: {
        if (open.size() >= kMaxNesting)
          throw ReadError({file, token.position.line, token.position.column,
                           "lists nest deeper than " + std::to_string(kMaxNesting) + " levels"});
        Node list;
        list.kind = Node::Kind::kList;
        list.position = token.position;
        open.push_back(std::move(list));
        break;
      }
      case Token::Kind::kAtom: {
        if (open.empty())
          throw ReadError({file, token.position.line, token.position.column,
                           "expected '(', found '" + std::string(token.text) + "'"});
        Node& parent = open.back();
        if (parent.children.empty() && open.size() >= 3 && token.text.size() > 1 &&
            token.text.front() == ':' && !misplaced)
          misplaced = MisplacedSection{parent.position, open[1].position, std::string(token.text)};
        Node atom;
        atom.text = std::string(token.text);
        atom.position = atom.end = token.position;
        parent.children.push_back(std::move(atom));
        break;
      }
      case Token::Kind::kClose: {
        if (open.empty()) fail(file, token.position, "unexpected ')'");
        Node list = std::move(open.back());
        open.pop_back();
        list.end = token.position;
        if (!open.empty()) {
          open.back().children.push_back(std::move(list));
          break;
        }
        // The top-level form is complete; only white space and comments
        // may follow.
        const Token after = lexer.next();
        if (after.kind == Token::Kind::kEnd) return list;
        if (after.kind == Token::Kind::kClose) fail(file, after.position, "unexpected ')'");
        if (after.kind == Token::Kind::kOpen && list.children.size() > 0 &&
            list.children.front().is("define") && equals_folded(lexer.next().text, "define"))
          throw ReadError({file, after.position.line, after.position.column,
                           "a second '(define' after the one closed at " + at(token.position) +
                               ": a file holds one domain or one problem"});
        fail(file, token.position,
             "this ')' closes the '(' opened at " + at(list.position) +
                 ", but the file goes on at " + at(after.position) +
                 " (is there a ')' too many before here?)");
      }
      case Token::Kind::kEnd: {
        if (open.empty())
          throw ReadError({file, token.position.line, token.position.column,
                           "expected '(', found end of file"});
        if (misplaced)
          fail(file, misplaced->enclosing,
               "'(' opened here is not closed before '(" + misplaced->keyword + "' at " +
                   at(misplaced->section));
        fail(file, open.back().position, "'(' opened here is never closed");
      }
    }
  }
}

}  // namespace ipem::pddl

#include "pddl/lexer.h"

#include <cstdio>
#include <utility>

#include "pddl/diagnostic.h"

namespace ipem::pddl {
namespace {

bool is_space(unsigned char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

// Bytes below 0x20 other than white space, and DEL: binary data.
bool is_control(unsigned char c) { return (c < 0x20 && !is_space(c)) || c == 0x7f; }

bool ends_atom(unsigned char c) {
  return is_space(c) || c == '(' || c == ')' || c == ';' || is_control(c);
}

}  // namespace

Lexer::Lexer(std::string_view text, std::string file) : text_(text), file_(std::move(file)) {
  // A UTF-8 byte order mark, as some editors write, is not part of the text.
  if (text_.substr(0, 3) == "\xEF\xBB\xBF") offset_ = 3;
}

void Lexer::advance() {
  if (text_[offset_] == '\n') {
    ++position_.line;
    position_.column = 1;
  } else {
    ++position_.column;
  }
  ++offset_;
}

void Lexer::skip_space_and_comments() {
  while (offset_ < text_.size()) {
    const auto c = static_cast<unsigned char>(text_[offset_]);
    if (is_space(c)) {
      advance();
    } else if (c == ';') {
      while (offset_ < text_.size() && text_[offset_] != '\n') advance();
    } else {
      return;
    }
  }
}

Token Lexer::next() {
  skip_space_and_comments();
  Token token;
  token.position = position_;
  if (offset_ >= text_.size()) return token;  // kEnd

  const auto c = static_cast<unsigned char>(text_[offset_]);
  if (is_control(c)) {
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02x", c);
    throw ReadError({file_, position_.line, position_.column,
                     std::string("unexpected byte ") + hex + " (not a PDDL text file?)"});
  }
  const std::size_t start = offset_;
  if (c == '(' || c == ')') {
    token.kind = c == '(' ? Token::Kind::kOpen : Token::Kind::kClose;
    advance();
  } else {
    token.kind = Token::Kind::kAtom;
    // `?` cannot occur inside a name, so `(aircraft?a)`, which IPC domains
    // contain, is the name `aircraft` and the variable `?a`. A quoted word
    // (a scenario's file name) is no name and keeps its `?`.
    const bool quoted = c == '"';
    while (offset_ < text_.size() && !ends_atom(static_cast<unsigned char>(text_[offset_])) &&
           (quoted || offset_ == start || text_[offset_] != '?'))
      advance();
  }
  token.text = text_.substr(start, offset_ - start);
  return token;
}

}  // namespace ipem::pddl

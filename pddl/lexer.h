#pragma once
// The first stage of the reader: PDDL/HDDL text to tokens, each with the
// line and column it starts at, so that every later error can point at the
// exact place in the source.

#include <cstdint>
#include <string>
#include <string_view>

namespace ipem::pddl {

// A 1-based line and column (in bytes) inside one source file.
struct Position {
  std::uint32_t line = 1;
  std::uint32_t column = 1;
};

// One lexeme: a parenthesis, an atom, or the end of the text.
struct Token {
  enum class Kind : std::uint8_t { kOpen, kClose, kAtom, kEnd };
  Kind kind = Kind::kEnd;
  std::string_view text;  // a view into the lexed text; empty for kEnd
  Position position;
};

// Splits text into parentheses and atoms, skipping white space and `;`
// comments. An atom is any run of other printable bytes, so names, `?x`,
// `:keyword`, `-`, `<` and numbers all arrive the same way and the readers
// decide what they mean; a `?` after an atom's first byte starts the next
// atom (`name?x` is `name` and `?x`: no name contains `?`). Control bytes are refused: they only
// occur in files that are not PDDL text at all.
class Lexer {
 public:
  // `file` names the text in error messages; `text` must outlive the lexer
  // and the tokens it returns.
  Lexer(std::string_view text, std::string file);

  // The next token; kEnd (at the end-of-file position) once the text is
  // exhausted, and on every call after that. Throws ReadError on a control
  // byte.
  Token next();

  const std::string& file() const { return file_; }

 private:
  void skip_space_and_comments();
  void advance();  // one byte, keeping line and column

  std::string_view text_;
  std::string file_;
  std::size_t offset_ = 0;
  Position position_;
};

}  // namespace ipem::pddl

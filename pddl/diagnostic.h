#pragma once
// What the reader reports: a message tied to a place in a source file. Every
// refusal of the reader is a ReadError carrying one Diagnostic, so callers
// (the `ipem` command, the scenario reader, tests) can print or inspect it
// without parsing a string.

#include <cstdint>
#include <stdexcept>
#include <string>

namespace ipem::pddl {

// A message about a file position. Line and column are 1-based; column counts
// bytes (a tab is one column). Line 0 means "the file as a whole" (it could
// not be read), and then str() omits line and column.
struct Diagnostic {
  std::string file;
  std::uint32_t line = 0;
  std::uint32_t column = 0;
  std::string message;

  // "file:line:col" or just "file" when line is 0.
  std::string where() const;
  // "file:line:col: message" (or "file: message").
  std::string str() const;
};

// Thrown by every reader entry point for malformed, unsupported or
// unreadable input; what() is diagnostic().str().
class ReadError : public std::runtime_error {
 public:
  explicit ReadError(Diagnostic diagnostic);
  const Diagnostic& diagnostic() const { return diagnostic_; }

 private:
  Diagnostic diagnostic_;
};

}  // namespace ipem::pddl

#include "pddl/diagnostic.h"

#include <utility>

namespace ipem::pddl {

std::string Diagnostic::where() const {
  if (line == 0) return file;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

std::string Diagnostic::str() const { return where() + ": " + message; }

ReadError::ReadError(Diagnostic diagnostic)
    : std::runtime_error(diagnostic.str()), diagnostic_(std::move(diagnostic)) {}

}  // namespace ipem::pddl

#pragma once
// Helpers shared by the reader tests: paths of the project's example files
// and a check that reading fails with one exact message.

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>

#include "blackboard/schema.h"
#include "pddl/reader.h"

namespace ipem::pddl::testing {

inline std::filesystem::path examples_dir() {
  return std::filesystem::path(IPEM_SOURCE_DIR) / "examples" / "domains";
}

inline std::string example(const std::string& relative) {
  return (examples_dir() / relative).string();
}

// Runs `read` and returns the ReadError's str(), or a text saying that no
// ReadError came (which can then never equal an expected message).
inline std::string read_error_of(const std::function<void()>& read) {
  try {
    read();
  } catch (const ReadError& e) {
    return e.diagnostic().str();
  }
  return "<no ReadError>";
}

inline std::string domain_error(const std::string& text) {
  return read_error_of([&] { read_domain(text, "d.pddl"); });
}

inline std::string problem_error(const std::string& domain_text, const std::string& problem_text) {
  return read_error_of([&] { read_strings(domain_text, problem_text, "d.pddl", "p.pddl"); });
}

inline const std::string& name_of(const blackboard::Domain& d, blackboard::Symbol s) {
  return d.symbols.name(s);
}

}  // namespace ipem::pddl::testing

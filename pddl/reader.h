#pragma once
// The PDDL/HDDL reader: domain and problem text to a checked
// blackboard::PlanningTask. Text is lexed (lexer.h), parsed into located
// s-expressions (sexpr.h) and read by a domain reader and a problem reader
// that check every name, arity and type as they build. Anything malformed or
// outside the supported language (docs/language.md) is refused with a
// ReadError naming file, line and column; nothing is silently skipped.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "blackboard/schema.h"
#include "pddl/diagnostic.h"

namespace ipem::pddl {

// How lenient to be, and where to put warnings.
struct ReadOptions {
  // Refuse a problem whose `(:domain NAME)` differs from the domain's name.
  // Off by default: such a pair is read with a warning, as every competition
  // tool reads it (IPC 2020's Transport problems name `domain_htn` for the
  // domain `transport`); `--strict` turns it on.
  bool strict_domain_name = false;
  // Receives warnings (findings that do not stop reading) when not null.
  std::vector<Diagnostic>* warnings = nullptr;
};

// Reads both files. Throws ReadError; a file that cannot be read is reported
// as "PATH: cannot read file: REASON" with line 0.
blackboard::PlanningTask read_files(const std::filesystem::path& domain,
                                    const std::filesystem::path& problem,
                                    const ReadOptions& options = {});

// The same from text in memory; the names are used in messages only.
blackboard::PlanningTask read_strings(std::string_view domain_text, std::string_view problem_text,
                                      std::string domain_name = "domain.pddl",
                                      std::string problem_name = "problem.pddl",
                                      const ReadOptions& options = {});

// A domain alone.
blackboard::Domain read_domain(std::string_view text, std::string file_name = "domain.pddl",
                               const ReadOptions& options = {});
blackboard::Domain read_domain_file(const std::filesystem::path& path,
                                    const ReadOptions& options = {});

// A problem for a domain read before; its names are interned in
// `domain.symbols`, which is all that changes in `domain`.
blackboard::Problem read_problem(blackboard::Domain& domain, std::string_view text,
                                 std::string file_name = "problem.pddl",
                                 const ReadOptions& options = {});
blackboard::Problem read_problem_file(blackboard::Domain& domain, const std::filesystem::path& path,
                                      const ReadOptions& options = {});

// The whole content of a file; throws ReadError "PATH: cannot read file: ...".
std::string read_text_file(const std::filesystem::path& path);

}  // namespace ipem::pddl

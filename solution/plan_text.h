#pragma once
// The pieces both plan formats are read with: plan text cut into lines of
// tokens that remember their columns, and the lookup of action, task,
// method and object names of one PlanningTask. Every refusal is a
// pddl::ReadError naming file:line:col, like the domain reader's.

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "blackboard/schema.h"
#include "solution/plan_reader.h"
#include "solution/solution_plan.h"

namespace ipem::solution {

// One token of a plan line. Parentheses and '[' stand alone; everything
// else between white space is a word. `;` ends the line's content.
struct PlanToken {
  enum class Kind : std::uint8_t { kWord, kOpen, kClose, kBracket };
  Kind kind = Kind::kWord;
  std::string_view text;
  std::uint32_t column = 0;  // 1-based, in bytes
};

// Walks plan text line by line and fails at positions within it.
class PlanSource {
 public:
  PlanSource(std::string_view text, std::string file);

  // Moves to the next line; false once the text is exhausted.
  bool next_line();
  std::uint32_t line_number() const { return line_; }
  const std::vector<PlanToken>& tokens() const { return tokens_; }
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(std::uint32_t column, const std::string& message) const;
  [[noreturn]] void fail_at(std::uint32_t line, std::uint32_t column,
                            const std::string& message) const;
  // At the position just after the last byte of the text.
  [[noreturn]] void fail_at_end(const std::string& message) const;

 private:
  std::string_view text_;
  std::size_t bom_size_ = 0;  // a UTF-8 byte order mark is no line's content
  std::string file_;
  std::size_t offset_ = 0;  // start of the next line
  std::uint32_t line_ = 0;
  std::vector<PlanToken> tokens_;
};

// `'x'` for a token, `end of line` for none.
std::string describe_token(const PlanToken* token);
// Where "found end of line" points: just after the last token (1 when none).
std::uint32_t end_column(const std::vector<PlanToken>& tokens);
// A non-negative decimal id that fits a TaskId.
std::optional<TaskId> parse_task_id(std::string_view word);

// Names of one PlanningTask for the plan readers. The lookups are
// case-insensitive; `spelled` then holds a found name to the spelling of
// its declaration as the options ask.
class PlanNames {
 public:
  PlanNames(const blackboard::PlanningTask& task, const PlanReadOptions& options);

  std::optional<blackboard::ActionId> action(std::string_view name) const;
  std::optional<blackboard::CompoundTaskId> compound_task(std::string_view name) const;
  std::optional<blackboard::MethodId> method(std::string_view name) const;
  std::optional<blackboard::ObjectId> object(std::string_view name) const;

  // `token` names what `declared` spells; a different spelling is refused
  // with case-sensitive names, and otherwise a warning, once per spelling.
  void spelled(const PlanSource& source, const PlanToken& token, std::string_view what,
               const std::string& declared) const;
  const blackboard::PlanningTask& task() const { return *task_; }

 private:
  using Table = std::unordered_map<blackboard::Symbol, std::uint32_t>;
  std::optional<std::uint32_t> find(const Table& table, std::string_view name) const;

  const blackboard::PlanningTask* task_;
  const blackboard::SymbolTable* symbols_;
  PlanReadOptions options_;
  mutable std::set<std::string> warned_;  // spellings already reported
  Table actions_;
  Table tasks_;
  Table methods_;
  Table objects_;
};

// A call read from a line: its schema (action or task) and arguments.
struct ReadCall {
  std::uint32_t schema = 0;
  std::vector<blackboard::ObjectId> args;
};

// Reads the objects of tokens [*position, end) up to (not including) the
// first token for which `stop` is true, checking each name; advances
// *position past them. Refuses parentheses and brackets among them. A name
// that is no object once `arity` objects were read is refused as "expected
// `after_arguments`": it is more likely a missing separator than a typo.
std::vector<blackboard::ObjectId> read_objects(const PlanSource& source, const PlanNames& names,
                                               std::size_t* position,
                                               bool (*stop)(const PlanToken& token),
                                               std::size_t arity,
                                               const std::string& after_arguments);

// Refuses `found` arguments for a schema that takes `expected`, at `name`.
void check_arity(const PlanSource& source, const PlanToken& name, std::string_view what,
                 std::size_t expected, std::size_t found);

}  // namespace ipem::solution

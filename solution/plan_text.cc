#include "solution/plan_text.h"

#include <algorithm>
#include <charconv>

#include "pddl/diagnostic.h"

namespace ipem::solution {

namespace bb = ipem::blackboard;

namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
bool is_delimiter(char c) { return is_space(c) || c == '(' || c == ')' || c == '[' || c == ';'; }

}  // namespace

PlanSource::PlanSource(std::string_view text, std::string file)
    : text_(text), file_(std::move(file)) {
  if (text_.substr(0, 3) == "\xEF\xBB\xBF") bom_size_ = offset_ = 3;
}

bool PlanSource::next_line() {
  // The text ends after its last line break, or after the last byte when
  // the last line has none.
  const bool ended_with_break = offset_ == text_.size() && !text_.empty() && text_.back() == '\n';
  if (text_.empty() || offset_ > text_.size() || ended_with_break) return false;
  const std::size_t end = std::min(text_.find('\n', offset_), text_.size());
  const std::string_view line = text_.substr(offset_, end - offset_);
  offset_ = end + 1;
  ++line_;
  tokens_.clear();
  for (std::size_t i = 0; i < line.size();) {
    const char c = line[i];
    if (is_space(c)) {
      ++i;
      continue;
    }
    if (c == ';') break;
    PlanToken token;
    token.column = static_cast<std::uint32_t>(i + 1);
    if (c == '(' || c == ')' || c == '[') {
      token.kind = c == '(' ? PlanToken::Kind::kOpen
                            : (c == ')' ? PlanToken::Kind::kClose : PlanToken::Kind::kBracket);
      token.text = line.substr(i, 1);
      ++i;
    } else {
      std::size_t j = i;
      while (j < line.size() && !is_delimiter(line[j])) ++j;
      token.text = line.substr(i, j - i);
      i = j;
    }
    tokens_.push_back(token);
  }
  return true;
}

void PlanSource::fail(std::uint32_t column, const std::string& message) const {
  fail_at(line_, column, message);
}

void PlanSource::fail_at(std::uint32_t line, std::uint32_t column,
                         const std::string& message) const {
  throw pddl::ReadError({file_, line, column, message});
}

void PlanSource::fail_at_end(const std::string& message) const {
  std::uint32_t line = 1;
  std::uint32_t column = 1;
  for (char c : text_.substr(bom_size_)) {
    if (c == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  fail_at(line, column, message);
}

std::string describe_token(const PlanToken* token) {
  if (token == nullptr) return "end of line";
  return "'" + std::string(token->text) + "'";
}

std::uint32_t end_column(const std::vector<PlanToken>& tokens) {
  if (tokens.empty()) return 1;
  return tokens.back().column + static_cast<std::uint32_t>(tokens.back().text.size());
}

std::optional<TaskId> parse_task_id(std::string_view word) {
  if (word.empty()) return std::nullopt;
  for (char c : word)
    if (c < '0' || c > '9') return std::nullopt;
  TaskId id = 0;
  const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), id);
  if (error != std::errc() || end != word.data() + word.size()) return std::nullopt;
  return id;
}

PlanNames::PlanNames(const bb::PlanningTask& task, const PlanReadOptions& options)
    : task_(&task), symbols_(&task.domain.symbols), options_(options) {
  const bb::Domain& domain = task.domain;
  for (std::uint32_t i = 0; i < domain.actions.size(); ++i)
    actions_.emplace(domain.actions[i].name, i);
  for (std::uint32_t i = 0; i < domain.tasks.size(); ++i) tasks_.emplace(domain.tasks[i].name, i);
  for (std::uint32_t i = 0; i < domain.methods.size(); ++i)
    methods_.emplace(domain.methods[i].name, i);
  for (std::uint32_t i = 0; i < task.problem.objects.size(); ++i)
    objects_.emplace(task.problem.objects[i].name, i);
}

std::optional<std::uint32_t> PlanNames::find(const Table& table, std::string_view name) const {
  const std::optional<bb::Symbol> symbol = symbols_->find(name);
  if (!symbol) return std::nullopt;
  const auto it = table.find(*symbol);
  if (it == table.end()) return std::nullopt;
  return it->second;
}

void PlanNames::spelled(const PlanSource& source, const PlanToken& token, std::string_view what,
                        const std::string& declared) const {
  if (token.text == declared) return;
  const std::string message =
      std::string(what) + " '" + std::string(token.text) + "' is declared as '" + declared + "'";
  if (options_.case_sensitive_names)
    source.fail(token.column, message + " (names are compared as written)");
  if (options_.warnings == nullptr || !warned_.insert(std::string(token.text)).second) return;
  options_.warnings->push_back(
      {source.file(), source.line_number(), token.column,
       message + ": the IPC 2020 HTN verifier, which compares names as written, rejects it"});
}

std::optional<bb::ActionId> PlanNames::action(std::string_view name) const {
  return find(actions_, name);
}
std::optional<bb::CompoundTaskId> PlanNames::compound_task(std::string_view name) const {
  return find(tasks_, name);
}
std::optional<bb::MethodId> PlanNames::method(std::string_view name) const {
  return find(methods_, name);
}
std::optional<bb::ObjectId> PlanNames::object(std::string_view name) const {
  return find(objects_, name);
}

std::vector<bb::ObjectId> read_objects(const PlanSource& source, const PlanNames& names,
                                       std::size_t* position, bool (*stop)(const PlanToken& token),
                                       std::size_t arity, const std::string& after_arguments) {
  const std::vector<PlanToken>& tokens = source.tokens();
  std::vector<bb::ObjectId> objects;
  for (; *position < tokens.size() && !stop(tokens[*position]); ++*position) {
    const PlanToken& token = tokens[*position];
    if (token.kind != PlanToken::Kind::kWord)
      source.fail(token.column, "expected an object, found " + describe_token(&token));
    const std::optional<bb::ObjectId> object = names.object(token.text);
    if (!object && objects.size() >= arity)
      source.fail(token.column,
                  "expected " + after_arguments + ", found " + describe_token(&token));
    if (!object) source.fail(token.column, "unknown object '" + std::string(token.text) + "'");
    names.spelled(source, token, "object",
                  names.task().domain.name_of(names.task().problem.objects[*object]));
    objects.push_back(*object);
  }
  return objects;
}

void check_arity(const PlanSource& source, const PlanToken& name, std::string_view what,
                 std::size_t expected, std::size_t found) {
  if (expected == found) return;
  source.fail(name.column, std::string(what) + " '" + std::string(name.text) + "' takes " +
                               std::to_string(expected) + " argument" + (expected == 1 ? "" : "s") +
                               ", found " + std::to_string(found));
}

}  // namespace ipem::solution

// The sequential (PDDL) plan format, and the choice between the formats.
#include "solution/plan_reader.h"

#include "pddl/reader.h"
#include "solution/plan_text.h"

namespace ipem::solution {

namespace bb = ipem::blackboard;

namespace {

// `0:`, `12:`, `0.000:`: the time stamps planners print before each step.
bool is_time_stamp(std::string_view word) {
  if (word.size() < 2 || word.back() != ':') return false;
  word.remove_suffix(1);
  const std::size_t dot = word.find('.');
  const std::string_view whole = word.substr(0, dot);
  const std::string_view fraction = dot == std::string_view::npos ? "" : word.substr(dot + 1);
  if (whole.empty() || (dot != std::string_view::npos && fraction.empty())) return false;
  for (std::string_view part : {whole, fraction})
    for (char c : part)
      if (c < '0' || c > '9') return false;
  return true;
}

bool is_close(const PlanToken& token) { return token.kind == PlanToken::Kind::kClose; }

PrimitiveStep read_step_line(const PlanSource& source, const PlanNames& names,
                             const bb::PlanningTask& task) {
  const std::vector<PlanToken>& tokens = source.tokens();
  std::size_t i = 0;
  if (tokens[i].kind == PlanToken::Kind::kWord && tokens[i].text.back() == ':') {
    if (!is_time_stamp(tokens[i].text))
      source.fail(tokens[i].column,
                  "expected a time stamp such as '0:', found " + describe_token(&tokens[i]));
    ++i;
  }
  const PlanToken* open = i < tokens.size() ? &tokens[i] : nullptr;
  if (open == nullptr || open->kind != PlanToken::Kind::kOpen) {
    std::string message = "expected '(' to start an action, found " + describe_token(open);
    if (open != nullptr && open->text == "==>")
      message += " (an HTN plan, but the problem has no initial task network)";
    source.fail(open != nullptr ? open->column : end_column(tokens), message);
  }
  ++i;
  const PlanToken* name = i < tokens.size() ? &tokens[i] : nullptr;
  if (name == nullptr || name->kind != PlanToken::Kind::kWord)
    source.fail(name != nullptr ? name->column : end_column(tokens),
                "expected an action name, found " + describe_token(name));
  const std::optional<bb::ActionId> action = names.action(name->text);
  if (!action) {
    std::string message = "unknown action '" + std::string(name->text) + "'";
    if (names.compound_task(name->text)) message += " (a compound task, not an action)";
    source.fail(name->column, message);
  }
  names.spelled(source, *name, "action", task.domain.name_of(task.domain.actions[*action]));
  ++i;
  PrimitiveStep step;
  step.action = *action;
  step.args =
      read_objects(source, names, &i, &is_close, task.domain.actions[*action].parameters.size(),
                   "')' to close the action");
  if (i == tokens.size())
    source.fail(end_column(tokens), "expected ')' to close the action, found end of line");
  check_arity(source, *name, "action", task.domain.actions[*action].parameters.size(),
              step.args.size());
  ++i;
  if (i < tokens.size()) {
    if (tokens[i].kind == PlanToken::Kind::kBracket)
      source.fail(tokens[i].column,
                  "durations are not supported (plans are sequential), found '['");
    source.fail(tokens[i].column,
                "expected end of line after the action, found " + describe_token(&tokens[i]));
  }
  return step;
}

}  // namespace

SolutionPlan read_sequential_plan(const bb::PlanningTask& task, std::string_view text,
                                  std::string file_name, const PlanReadOptions& options) {
  PlanSource source(text, std::move(file_name));
  const PlanNames names(task, options);
  SolutionPlan plan;
  while (source.next_line()) {
    if (source.tokens().empty()) continue;
    PrimitiveStep step = read_step_line(source, names, task);
    step.id = static_cast<TaskId>(plan.steps.size());
    plan.steps.push_back(std::move(step));
  }
  return plan;
}

SolutionPlan read_plan(const bb::PlanningTask& task, std::string_view text, std::string file_name,
                       const PlanReadOptions& options) {
  if (task.problem.has_htn)
    return read_hierarchical_plan(task, text, std::move(file_name), options);
  return read_sequential_plan(task, text, std::move(file_name), options);
}

SolutionPlan read_plan_file(const bb::PlanningTask& task, const std::filesystem::path& path,
                            const PlanReadOptions& options) {
  return read_plan(task, pddl::read_text_file(path), path.string(), options);
}

}  // namespace ipem::solution

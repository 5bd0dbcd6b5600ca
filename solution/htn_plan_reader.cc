// The IPC 2020 HTN track plan format (see plan_reader.h and docs/plans.md):
// primitive lines, the root line, decomposition lines, between `==>` and
// `<==`. Ids are resolved and the decomposition checked for cycles once the
// whole text is read, so a line may name ids defined further down.
#include <algorithm>
#include <unordered_map>

#include "solution/plan_reader.h"
#include "solution/plan_text.h"

namespace ipem::solution {

namespace bb = ipem::blackboard;

namespace {

// The artificial root the format allows instead of listing the initial
// tasks: `N __top -> __top_method CHILD ...`.
constexpr std::string_view kTopTask = "__top";
constexpr std::string_view kTopMethod = "__top_method";

// An id as it stands in a root or decomposition line.
struct IdUse {
  TaskId id = 0;
  std::uint32_t line = 0;
  std::uint32_t column = 0;
};

struct IdDefinition {
  std::uint32_t line = 0;
  bool primitive = false;
  std::size_t index = 0;  // into steps or decompositions
};

bool is_arrow(const PlanToken& token) {
  return token.kind == PlanToken::Kind::kWord && token.text == "->";
}
bool is_close_or_arrow(const PlanToken& token) {
  return token.kind == PlanToken::Kind::kClose || is_arrow(token);
}
// Keywords are case-insensitive like every name.
bool is_word(const PlanToken& token, std::string_view word) {
  return token.kind == PlanToken::Kind::kWord && bb::SymbolTable::fold(token.text) == word;
}

// Reads one HTN plan text: a line at a time by section, then the checks
// that need the whole text.
class HtnPlanReader {
 public:
  HtnPlanReader(const bb::PlanningTask& task, std::string_view text, std::string file_name,
                const PlanReadOptions& options)
      : task_(task), source_(text, std::move(file_name)), names_(task, options) {}

  SolutionPlan read() {
    plan_.hierarchical = true;
    Section section = Section::kPreamble;
    while (source_.next_line()) {
      if (source_.tokens().empty()) continue;
      section = read_line(section);
    }
    switch (section) {
      case Section::kPreamble:
        source_.fail_at_end("expected '==>' (the start of an HTN plan), found the end of the file");
      case Section::kPrimitives:
        source_.fail_at_end("expected a step id or 'root', found the end of the file");
      case Section::kDecompositions:
        source_.fail_at_end("expected '<==' (the end of the plan), found the end of the file");
      case Section::kDone:
        break;
    }
    resolve_ids();
    replace_top_task();
    refuse_cycles();
    return std::move(plan_);
  }

 private:
  enum class Section : std::uint8_t { kPreamble, kPrimitives, kDecompositions, kDone };

  const std::vector<PlanToken>& tokens() const { return source_.tokens(); }
  const PlanToken* token(std::size_t i) const {
    return i < tokens().size() ? &tokens()[i] : nullptr;
  }
  [[noreturn]] void fail_expected(std::size_t i, const std::string& expected) const {
    const PlanToken* found = token(i);
    source_.fail(found != nullptr ? found->column : end_column(tokens()),
                 "expected " + expected + ", found " + describe_token(found));
  }
  void expect_line_end(std::size_t i, const std::string& after) const {
    if (i < tokens().size()) fail_expected(i, "end of line after " + after);
  }

  Section read_line(Section section) {
    const PlanToken& first = tokens().front();
    switch (section) {
      case Section::kPreamble:
        if (!is_word(first, "==>")) fail_expected(0, "'==>' (the start of an HTN plan)");
        expect_line_end(1, "'==>'");
        return Section::kPrimitives;
      case Section::kPrimitives:
        if (is_word(first, "root")) {
          read_root_line();
          return Section::kDecompositions;
        }
        if (is_word(first, "<==")) fail_expected(0, "'root' and the decomposition before '<=='");
        read_primitive_line();
        return section;
      case Section::kDecompositions:
        if (is_word(first, "<==")) {
          expect_line_end(1, "'<=='");
          return Section::kDone;
        }
        read_decomposition_line();
        return section;
      case Section::kDone:
        fail_expected(0, "the end of the file after '<=='");
    }
    return section;
  }

  TaskId define_id(bool primitive, std::size_t index) {
    const PlanToken& id_token = tokens().front();
    const TaskId id = *parse_task_id(id_token.text);
    const auto [it, fresh] =
        definitions_.emplace(id, IdDefinition{source_.line_number(), primitive, index});
    if (!fresh)
      source_.fail(id_token.column, "id " + std::to_string(id) + " is used twice (first on line " +
                                        std::to_string(it->second.line) + ")");
    return id;
  }

  void read_primitive_line() {
    if (!parse_task_id(tokens().front().text)) fail_expected(0, "a step id or 'root'");
    std::size_t i = 1;
    const bool braced = token(i) != nullptr && token(i)->kind == PlanToken::Kind::kOpen;
    if (braced) ++i;
    const PlanToken* name = token(i);
    if (name == nullptr || name->kind != PlanToken::Kind::kWord) fail_expected(i, "an action name");
    const std::optional<bb::ActionId> action = names_.action(name->text);
    if (!action) {
      if (names_.compound_task(name->text))
        source_.fail(name->column, "'" + std::string(name->text) +
                                       "' is a compound task, not an action: primitive lines "
                                       "come before the 'root' line");
      source_.fail(name->column, "unknown action '" + std::string(name->text) + "'");
    }
    names_.spelled(source_, *name, "action", task_.domain.name_of(task_.domain.actions[*action]));
    ++i;
    PrimitiveStep step;
    step.action = *action;
    step.args = read_objects(source_, names_, &i, &is_close_or_arrow,
                             task_.domain.actions[*action].parameters.size(),
                             braced ? "')' to close the action" : "end of line after the action");
    if (braced) {
      if (token(i) == nullptr || token(i)->kind != PlanToken::Kind::kClose)
        fail_expected(i, "')' to close the action");
      ++i;
    }
    if (token(i) != nullptr) fail_expected(i, "end of line after the action");
    check_arity(source_, *name, "action", task_.domain.actions[*action].parameters.size(),
                step.args.size());
    step.id = define_id(true, plan_.steps.size());
    plan_.steps.push_back(std::move(step));
  }

  std::vector<IdUse> read_ids(std::size_t i, const std::string& what) const {
    std::vector<IdUse> ids;
    for (; i < tokens().size(); ++i) {
      const std::optional<TaskId> id = tokens()[i].kind == PlanToken::Kind::kWord
                                           ? parse_task_id(tokens()[i].text)
                                           : std::nullopt;
      if (!id) fail_expected(i, what);
      ids.push_back({*id, source_.line_number(), tokens()[i].column});
    }
    return ids;
  }

  void read_root_line() { root_uses_ = read_ids(1, "a task id"); }

  void read_decomposition_line() {
    if (!parse_task_id(tokens().front().text)) fail_expected(0, "a task id or '<=='");
    std::size_t i = 1;
    const bool braced = token(i) != nullptr && token(i)->kind == PlanToken::Kind::kOpen;
    if (braced) ++i;
    const PlanToken* name = token(i);
    if (name == nullptr || name->kind != PlanToken::Kind::kWord) fail_expected(i, "a task name");
    const std::optional<bb::CompoundTaskId> compound = names_.compound_task(name->text);
    const bool top = !compound && bb::SymbolTable::fold(name->text) == kTopTask;
    if (!compound && !top) {
      if (names_.action(name->text))
        source_.fail(name->column, "'" + std::string(name->text) +
                                       "' is a primitive action: decomposition lines name "
                                       "compound tasks");
      source_.fail(name->column, "unknown task '" + std::string(name->text) + "'");
    }
    if (compound)
      names_.spelled(source_, *name, "task", task_.domain.name_of(task_.domain.tasks[*compound]));
    ++i;
    Decomposition decomposition;
    const std::size_t arity = top ? 0 : task_.domain.tasks[*compound].parameters.size();
    decomposition.args = read_objects(source_, names_, &i, &is_close_or_arrow, arity,
                                      braced ? "')' to close the task" : "'->' after the task");
    if (braced) {
      if (token(i) == nullptr || token(i)->kind != PlanToken::Kind::kClose)
        fail_expected(i, "')' to close the task");
      ++i;
    }
    if (token(i) == nullptr || !is_arrow(*token(i))) fail_expected(i, "'->' after the task");
    ++i;
    if (top) {
      check_arity(source_, *name, "task", 0, decomposition.args.size());
      if (token(i) == nullptr || bb::SymbolTable::fold(token(i)->text) != kTopMethod)
        fail_expected(i, "'__top_method' after '__top ->'");
    } else {
      check_arity(source_, *name, "task", task_.domain.tasks[*compound].parameters.size(),
                  decomposition.args.size());
      decomposition.task = *compound;
      const PlanToken* method = token(i);
      if (method == nullptr || method->kind != PlanToken::Kind::kWord)
        fail_expected(i, "a method name after '->'");
      const std::optional<bb::MethodId> found = names_.method(method->text);
      if (!found)
        source_.fail(method->column, "unknown method '" + std::string(method->text) + "'");
      names_.spelled(source_, *method, "method",
                     task_.domain.name_of(task_.domain.methods[*found]));
      decomposition.method = *found;
    }
    ++i;
    std::vector<IdUse> children = read_ids(i, "a task id");
    for (const IdUse& child : children) decomposition.children.push_back(child.id);
    decomposition.id = define_id(false, plan_.decompositions.size());
    if (top) {
      if (top_)
        source_.fail(name->column,
                     "'__top' is defined twice (first on line " + std::to_string(top_->line) + ")");
      top_ = IdUse{decomposition.id, source_.line_number(), tokens().front().column};
    }
    plan_.decompositions.push_back(std::move(decomposition));
    child_uses_.push_back(std::move(children));
  }

  void resolve_ids() const {
    auto check = [&](const IdUse& use) {
      if (!definitions_.contains(use.id))
        source_.fail_at(use.line, use.column,
                        "id " + std::to_string(use.id) + " does not exist (no line defines it)");
    };
    for (const IdUse& use : root_uses_) check(use);
    for (const std::vector<IdUse>& uses : child_uses_)
      for (const IdUse& use : uses) check(use);
  }

  // `root T` with `T __top -> __top_method A B` means `root A B`.
  void replace_top_task() {
    if (!top_) return;
    for (const std::vector<IdUse>& uses : child_uses_)
      for (const IdUse& use : uses)
        if (use.id == top_->id)
          source_.fail_at(use.line, use.column, "'__top' cannot be a subtask");
    if (root_uses_.size() != 1 || root_uses_[0].id != top_->id)
      source_.fail_at(top_->line, top_->column, "'__top' must be the only root task");
    const std::size_t index = definitions_.at(top_->id).index;
    plan_.roots = plan_.decompositions[index].children;
    plan_.decompositions.erase(plan_.decompositions.begin() + static_cast<std::ptrdiff_t>(index));
    child_uses_.erase(child_uses_.begin() + static_cast<std::ptrdiff_t>(index));
    definitions_.erase(top_->id);
    for (auto& [id, definition] : definitions_)
      if (!definition.primitive && definition.index > index) --definition.index;
  }

  // Depth-first over the decomposition lines (iteratively: a recursive
  // domain's plans nest deeply); a child on the current path closes a cycle.
  void refuse_cycles() {
    if (!top_)
      for (const IdUse& use : root_uses_) plan_.roots.push_back(use.id);
    enum class Mark : std::uint8_t { kNew, kOnPath, kDone };
    std::vector<Mark> marks(plan_.decompositions.size(), Mark::kNew);
    struct Frame {
      std::size_t decomposition;
      std::size_t next_child;
    };
    for (std::size_t start = 0; start < plan_.decompositions.size(); ++start) {
      if (marks[start] != Mark::kNew) continue;
      std::vector<Frame> path{{start, 0}};
      marks[start] = Mark::kOnPath;
      while (!path.empty()) {
        Frame& frame = path.back();
        const std::vector<IdUse>& uses = child_uses_[frame.decomposition];
        if (frame.next_child == uses.size()) {
          marks[frame.decomposition] = Mark::kDone;
          path.pop_back();
          continue;
        }
        const IdUse& use = uses[frame.next_child++];
        const IdDefinition& child = definitions_.at(use.id);
        if (child.primitive || marks[child.index] == Mark::kDone) continue;
        if (marks[child.index] == Mark::kOnPath) fail_cycle(path, child.index, use);
        marks[child.index] = Mark::kOnPath;
        path.push_back({child.index, 0});
      }
    }
  }

  template <typename Path>
  [[noreturn]] void fail_cycle(const Path& path, std::size_t again, const IdUse& use) const {
    std::string cycle;
    bool on_cycle = false;
    for (const auto& frame : path) {
      on_cycle = on_cycle || frame.decomposition == again;
      if (on_cycle) cycle += std::to_string(plan_.decompositions[frame.decomposition].id) + " -> ";
    }
    cycle += std::to_string(use.id);
    source_.fail_at(
        use.line, use.column,
        "decomposition cycle: task " + std::to_string(use.id) + " is below itself (" + cycle + ")");
  }

  const bb::PlanningTask& task_;
  PlanSource source_;
  PlanNames names_;
  SolutionPlan plan_;
  std::unordered_map<TaskId, IdDefinition> definitions_;
  std::vector<IdUse> root_uses_;
  std::vector<std::vector<IdUse>> child_uses_;  // per decomposition, as read
  std::optional<IdUse> top_;
};

}  // namespace

SolutionPlan read_hierarchical_plan(const bb::PlanningTask& task, std::string_view text,
                                    std::string file_name, const PlanReadOptions& options) {
  return HtnPlanReader(task, text, std::move(file_name), options).read();
}

}  // namespace ipem::solution

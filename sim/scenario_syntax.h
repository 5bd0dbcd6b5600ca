#pragma once
// The vocabulary of the scenario reader (sim/scenario.cc): errors at a node,
// numbers, `:keyword value...` options, names resolved against the task, and
// literals, both ground (events, side effects) and "as written" in an action
// schema (delays, failure effects). Internal to the scenario reader; the PDDL
// reader's own helpers (pddl/syntax.h) are internal to it, so the
// few this reader needs are restated here rather than reached into.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "blackboard/schema.h"
#include "pddl/sexpr.h"
#include "sim/effector.h"
#include "sim/world.h"

namespace ipem::sim::scenario_syntax {

using pddl::Node;

// The scenario file being read: every error goes through here, so each one
// is a pddl::ReadError with `file:line:col`.
class Source {
 public:
  explicit Source(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }
  [[noreturn]] void fail(pddl::Position at, std::string message) const;
  [[noreturn]] void fail(const Node& at, std::string message) const {
    fail(at.position, std::move(message));
  }

 private:
  std::string file_;
};

// What an error message shows after "found": `'text'` or `'(head ...)'`.
std::string describe(const Node& node);
// "line:col", for a message that mentions a second place.
std::string at(pddl::Position position);
// "a, b and c" (or "a, b or c"); at most `limit` names, then ", ...".
std::string join_names(const std::vector<std::string>& names, std::size_t limit = 12,
                       std::string_view conjunction = "and");
// A time as a person writes it: "2", "0.5".
std::string show_time(Time time);

bool is_keyword(const Node& node);   // `:name`
bool is_variable(const Node& node);  // `?name`
// A plain name: an atom that is neither a keyword, a variable nor a number.
bool is_name(const Node& node);

// Numbers, each refused with "expected ..., found ..." at the node. `what`
// names the value in messages ("the duration of move").
Time read_time(const Source& source, const Node& node, std::string_view what);  // finite, >= 0
Time read_positive_time(const Source& source, const Node& node, std::string_view what);  // > 0
double read_probability(const Source& source, const Node& node);  // in [0, 1]
std::uint64_t read_count(const Source& source, const Node& node, std::string_view what);  // >= 0

// One option of a section: its keyword and how many values follow it.
struct OptionSpec {
  std::string_view keyword;  // ":duration", lower case
  std::size_t values = 1;
  bool repeatable = false;
};

// One option found: the keyword node and its values, in file order.
struct Option {
  const Node* keyword = nullptr;
  std::vector<const Node*> values;
};

// Reads `form.children[first..]` as options in any order. Refuses a
// non-keyword where a keyword is due, an unknown keyword (listing the known
// ones), a missing value and a repeated non-repeatable option.
std::vector<Option> read_options(const Source& source, const Node& form, std::size_t first,
                                 std::span<const OptionSpec> specs, std::string_view form_name);

// Names resolved against the task, with errors listing what exists.
blackboard::ActionId find_action(const Source& source, const blackboard::PlanningTask& task,
                                 const Node& name);
blackboard::ObjectId find_object(const Source& source, const blackboard::PlanningTask& task,
                                 const Node& name);
std::string action_name(const blackboard::PlanningTask& task, blackboard::ActionId action);
// "block", "(either block place)".
std::string type_name(const blackboard::PlanningTask& task, const blackboard::TypeSpec& spec);

// `(on a b)`, `(not (on a b))` or `(and literal...)` (at least one), ground:
// predicates and objects known, arities and types right.
std::vector<GroundLiteral> read_ground_literals(const Source& source,
                                                const blackboard::PlanningTask& task,
                                                const Node& node);

// The indices of the effects of `action` written as `node`, e.g.
// `(clear ?from)` or `(not (on ?b ?from))`: same sign, predicate and
// arguments (parameter names or constants) as in the domain. Every match is
// returned, so a schema repeating an effect gets it everywhere. Refuses an
// effect the schema does not have, listing the ones it has.
std::vector<std::uint32_t> match_effect(const Source& source, const blackboard::PlanningTask& task,
                                        blackboard::ActionId action, const Node& node);
// The same for a list of effects: `()`, `((clear ?from) ...)`, `(and ...)`,
// or a single effect.
std::vector<std::uint32_t> match_effects(const Source& source, const blackboard::PlanningTask& task,
                                         blackboard::ActionId action, const Node& node);
// An effect of a schema as a scenario writes it: "(not (on ?b ?from))".
std::string written_effect(const blackboard::PlanningTask& task, blackboard::ActionId action,
                           std::uint32_t effect);

}  // namespace ipem::sim::scenario_syntax

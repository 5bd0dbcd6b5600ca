#pragma once
// Reads the bodies of schemas and problems: terms, atoms, conditions,
// effects, task calls and variable constraints, resolving every name and
// checking arity and types as it goes. One BodyReader serves one scope (an
// action, a method, the problem's goal, the :htn block). Internal to
// pddl.

#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "blackboard/schema.h"
#include "pddl/domain_index.h"
#include "pddl/syntax.h"

namespace ipem::pddl {

// What names in a body may refer to.
struct Scope {
  // Variables `?x` resolve to these; null where variables are not allowed
  // (the problem's :init and :goal).
  const std::vector<blackboard::Parameter>* parameters = nullptr;
  // Plain names resolve to these: domain constants in a domain, problem
  // objects (constants first) in a problem.
  const std::vector<blackboard::Object>* objects = nullptr;
  const std::unordered_map<blackboard::Symbol, std::uint32_t>* object_index = nullptr;
  std::string_view object_word = "constant";  // "constant" or "object" in messages
  std::string_view place = "";                // e.g. "in a goal", for "no variables" errors
};

// The Ivar rule of an action's precondition (docs/language.md): an
// information variable may not be equated with a constant.
struct IvarRule {
  const std::vector<std::uint32_t>* ivars = nullptr;
  std::string_view action;
};

// Reads formulas, effects and task calls in one Scope; every method fails
// with a ReadError at the offending node.
class BodyReader {
 public:
  BodyReader(const Source& source, const blackboard::Domain& domain, const DomainIndex& index,
             Scope scope)
      : source_(source), domain_(domain), index_(index), scope_(scope) {}

  // A variable or a name; fails on undefined ones, numbers and lists.
  blackboard::Term term(const Node& node) const;
  // Fails unless the term's type fits `want`, the `position`-th (0-based)
  // parameter of `callee`.
  void check_fits(const Node& node, const blackboard::Term& term, const blackboard::TypeSpec& want,
                  std::string_view callee, std::size_t position) const;

  // `(p t1 ... tn)` for a declared predicate p.
  blackboard::Atom atom(const Node& list) const;
  // `:precondition` / `:goal`: `()`, `(and ...)`, literals and (in)equalities.
  blackboard::Condition condition(const Node& node, IvarRule ivars = {}) const;
  // `:effect`: `()`, `(and ...)` of literals.
  std::vector<blackboard::Literal> effects(const Node& node) const;
  // `(name t1 ... tn)` of a compound task or (when `allow_primitive`) an action.
  blackboard::TaskCall task_call(const Node& list, bool allow_primitive) const;
  // HDDL `:constraints`: `()`, `(and ...)` of `(= a b)` and `(not (= a b))`.
  std::vector<blackboard::Equality> constraints(const Node& node) const;

  const Source& source() const { return source_; }
  const blackboard::Domain& domain() const { return domain_; }

 private:
  void add_condition(const Node& node, blackboard::Condition& out, IvarRule ivars) const;
  void add_effect(const Node& node, std::vector<blackboard::Literal>& out) const;
  void add_constraint(const Node& node, std::vector<blackboard::Equality>& out) const;
  blackboard::Equality equality(const Node& list, bool equal) const;
  void check_arguments(const Node& list, std::string_view kind, std::string_view name,
                       const std::vector<blackboard::Parameter>& parameters,
                       std::vector<blackboard::Term>& args) const;

  const Source& source_;
  const blackboard::Domain& domain_;
  const DomainIndex& index_;
  Scope scope_;
};

// Refuses a construct outside the supported language: if `head` is a word
// such as `forall`, `or` or `increase`, fails with "unsupported construct
// 'forall' (universal quantification)".
void refuse_unsupported_construct(const Source& source, const Node& head);

// True for words that cannot name a predicate, task or action: the
// connectives and the unsupported constructs above.
bool is_reserved_word(const Node& name);

}  // namespace ipem::pddl

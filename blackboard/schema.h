#pragma once
// The planning domain and problem as the blackboard sees them: a checked,
// interned model that the PDDL/HDDL reader (pddl) produces and
// every knowledge source reads. Nothing here refers back to source text
// except the SourceLocation kept for error messages of later stages.

#include <cstdint>
#include <string>
#include <vector>

#include "blackboard/symbols.h"

namespace ipem::blackboard {

using TypeId = std::uint32_t;
using ObjectId = std::uint32_t;
using PredicateId = std::uint32_t;
using ActionId = std::uint32_t;
using CompoundTaskId = std::uint32_t;
using MethodId = std::uint32_t;

// Where a declaration was read from: file, 1-based line and column.
struct SourceLocation {
  std::string file;
  std::uint32_t line = 0;
  std::uint32_t column = 0;
};

// A type of the hierarchy. `object` is always TypeId 0 and the root. Types
// form a DAG: a type declared under `(either a b)`, or declared again under
// another parent (`truck - vehicle  truck - machine`), has several parents,
// and an object of a type is of all its ancestors (subtype_closure).
struct Type {
  Symbol name = 0;
  std::vector<TypeId> parents;
  std::string spelling{};  // as declared; see Domain::name_of
};

// The type of a parameter or object: one type, or several under `either`.
// An object fits a TypeSpec when one of its types is a subtype of one listed.
struct TypeSpec {
  std::vector<TypeId> alternatives;  // never empty; {0} means `object`
};

// A domain constant or a problem object. Domain constants come first in
// Problem::objects, so ObjectIds of constants are the same in both.
struct Object {
  Symbol name = 0;
  std::vector<TypeId> types;  // declared types; an object may be declared twice
  SourceLocation location;
  std::string spelling{};  // as declared; see Domain::name_of
};

struct Parameter {
  Symbol name = 0;  // without the leading '?'
  TypeSpec type;
};

// An argument in a schema: the i-th parameter of the enclosing schema, or a
// constant object.
struct Term {
  enum class Kind : std::uint8_t { kParameter, kConstant };
  Kind kind = Kind::kParameter;
  std::uint32_t index = 0;  // parameter index or ObjectId

  static Term parameter(std::uint32_t i) { return {Kind::kParameter, i}; }
  static Term constant(ObjectId o) { return {Kind::kConstant, o}; }
  bool is_parameter() const { return kind == Kind::kParameter; }
  bool is_constant() const { return kind == Kind::kConstant; }
  friend bool operator==(const Term&, const Term&) = default;
};

struct Predicate {
  Symbol name = 0;
  std::vector<Parameter> parameters;
  std::string spelling{};  // as declared; see Domain::name_of
};

struct Atom {
  PredicateId predicate = 0;
  std::vector<Term> args;
  friend bool operator==(const Atom&, const Atom&) = default;
};

// A literal of a precondition or effect; a negative effect is a delete.
struct Literal {
  Atom atom;
  bool positive = true;
  friend bool operator==(const Literal&, const Literal&) = default;
};

// `(= a b)` or `(not (= a b))` in a precondition or an HDDL constraint.
struct Equality {
  Term lhs;
  Term rhs;
  bool equal = true;
  friend bool operator==(const Equality&, const Equality&) = default;
};

// A conjunctive condition: what `:precondition` and `:goal` may say here.
struct Condition {
  std::vector<Literal> literals;
  std::vector<Equality> equalities;
};

// A primitive action schema. `ivars` lists the parameters that are the
// paper's information variables (section 5): bound by sensing at execution,
// never to a constant by planning. See docs/language.md.
struct ActionSchema {
  Symbol name = 0;
  std::vector<Parameter> parameters;
  Condition precondition;
  std::vector<Literal> effects;
  std::vector<std::uint32_t> ivars;  // parameter indices, ascending
  SourceLocation location;
  std::string spelling{};  // as declared; see Domain::name_of
};

// An HDDL abstract task: a name and parameters, achieved by methods.
struct CompoundTask {
  Symbol name = 0;
  std::vector<Parameter> parameters;
  std::vector<MethodId> methods;  // methods whose :task is this task
  SourceLocation location;
  std::string spelling{};  // as declared; see Domain::name_of
};

// A call of a primitive action or of a compound task with arguments, as it
// stands in a method's subtasks, a method's :task or the problem's :htn.
struct TaskCall {
  enum class Kind : std::uint8_t { kPrimitive, kCompound };
  Kind kind = Kind::kCompound;
  std::uint32_t index = 0;  // ActionId or CompoundTaskId
  std::vector<Term> args;
  bool is_primitive() const { return kind == Kind::kPrimitive; }
  friend bool operator==(const TaskCall&, const TaskCall&) = default;
};

// One subtask of a task network; `id` is the HDDL task id (t1 ...) or, when
// the source gave none, a generated one that cannot clash (`_1`, `_2`, ...).
struct Subtask {
  Symbol id = 0;
  TaskCall call;
};

// A partially ordered task network: subtasks, `before` pairs of subtask
// indices (acyclic, checked), and variable constraints.
struct TaskNetwork {
  std::vector<Parameter> parameters;  // the :htn block's; methods use theirs
  std::vector<Subtask> subtasks;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> orderings;  // (before, after)
  std::vector<Equality> constraints;
};

struct Method {
  Symbol name = 0;
  std::vector<Parameter> parameters;
  TaskCall task;  // the compound task it decomposes, over the method's parameters
  Condition precondition;
  TaskNetwork network;  // network.parameters is empty: terms index `parameters`
  SourceLocation location;
  std::string spelling{};  // as declared; see Domain::name_of
};

// Requirement flags; the reader refuses every requirement not listed here.
struct Requirements {
  bool strips = false;
  bool typing = false;
  bool negative_preconditions = false;
  bool equality = false;
  bool hierarchy = false;
  bool method_preconditions = false;
  // :existential-preconditions, or :quantified-preconditions (which also
  // announces `forall`; that stays refused where it stands). Only the
  // goal's top-level `exists` is read (docs/language.md).
  bool existential_preconditions = false;
  std::vector<std::string> declared;  // as written, lower case, in order
};

struct Domain {
  std::string name;  // as written; compared case-insensitively
  SourceLocation location;
  SymbolTable symbols;
  Requirements requirements;
  std::vector<Type> types;  // types[0] is `object`
  std::vector<Object> constants;
  std::vector<Predicate> predicates;
  std::vector<ActionSchema> actions;
  std::vector<CompoundTask> tasks;
  std::vector<Method> methods;

  bool is_hierarchical() const { return !tasks.empty() || !methods.empty(); }

  // The name output prints for a declaration (a Type, Object, Predicate,
  // ActionSchema, CompoundTask or Method): as that declaration spells it,
  // which may differ from another kind's declaration of the same folded
  // name (type `Truck`, object `truck`). One built in code without a
  // spelling prints its symbol's (SymbolTable::name).
  template <class Declaration>
  const std::string& name_of(const Declaration& declaration) const {
    return declaration.spelling.empty() ? symbols.name(declaration.name) : declaration.spelling;
  }
  // True when `sub` is `super` or below it in the type hierarchy.
  bool is_subtype(TypeId sub, TypeId super) const;
  // True when an object with `types` fits `spec`.
  bool fits(const std::vector<TypeId>& types, const TypeSpec& spec) const;

  // Derived tables the reader fills after parsing: subtype_closure[t][u] is
  // true when t is a subtype of u.
  std::vector<std::vector<bool>> subtype_closure;
  void compute_subtype_closure();
};

// A ground atom of the initial state or of the CWD.
struct GroundAtom {
  PredicateId predicate = 0;
  std::vector<ObjectId> args;
  friend bool operator==(const GroundAtom&, const GroundAtom&) = default;
  friend auto operator<=>(const GroundAtom&, const GroundAtom&) = default;
};

struct Problem {
  std::string name;         // as written
  std::string domain_name;  // as written in (:domain NAME)
  SourceLocation location;
  std::vector<Object> objects;  // the domain's constants first, then :objects
  std::vector<GroundAtom> init;
  // The goal's variables: one per variable of each top-level `exists` of
  // the :goal, in the order written (a name reused by two blocks is two
  // variables). Terms of `goal` index this list as a schema's terms index
  // its parameters; empty for a ground goal. The goal holds in a state when
  // some assignment of objects fitting these types satisfies `goal`'s
  // equalities and makes every literal true; END carries one variable each.
  std::vector<Parameter> goal_parameters;
  Condition goal;  // over goal_parameters and objects
  bool has_goal = false;
  bool has_htn = false;
  TaskNetwork htn;  // terms index htn.parameters or are constants
};

// The pair the reader returns; the domain owns the symbol table the problem's
// names are interned in.
struct PlanningTask {
  Domain domain;
  Problem problem;
};

}  // namespace ipem::blackboard

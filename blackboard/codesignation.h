#pragma once
// Codesignation constraints on plan variables (TWEAK's binding constraints):
// a union-find with undo over variable and constant nodes, with types,
// non-codesignation and the paper's Ivars.

#include <cstdint>
#include <cstddef>
#include <optional>
#include <vector>

#include "blackboard/schema.h"

namespace ipem::blackboard {

// A node of the codesignation graph. Nodes [0, object count) are the
// problem's objects (so the node of object o is o); variables come after.
using VarId = std::uint32_t;

// Who posted a constraint, so that it can be withdrawn later (excising a
// range withdraws the bindings it made, as the paper says in 3.3.1).
using ConstraintOwner = std::uint32_t;
inline constexpr ConstraintOwner kNoOwner = 0;

// Equivalence classes of nodes that necessarily codesignate. Each class
// carries the objects its members may still denote (the intersection of their
// types), the constant it is bound to if any, and whether it holds an Ivar.
// Invariants: a class holds at most one constant; a class with an Ivar holds
// no constant; no two classes linked by a non-codesignation are merged; every
// class can still denote at least one object.
//
// find() is union by rank without path compression (so undo is exact), i.e.
// O(log n) worst case and near O(1) in practice. Every mutation is on an
// internal trail: mark() / undo_to(mark) restore the exact state (LIFO).
class Codesignation {
 public:
  // Creates one constant node per object of `problem` (types from there).
  Codesignation(const Domain& domain, const Problem& problem);

  VarId add_variable(const TypeSpec& type, bool is_ivar = false);

  // Posts a == b. Returns false, changing nothing, when it is inconsistent:
  // two different constants, an Ivar class meeting a constant, a
  // non-codesignation between the classes, or no object left for both types.
  bool codesignate(VarId a, VarId b, ConstraintOwner owner = kNoOwner);
  // Posts a != b. Returns false, changing nothing, when a and b already
  // necessarily codesignate.
  bool separate(VarId a, VarId b, ConstraintOwner owner = kNoOwner);
  // Withdraws every constraint posted by `owner` and rebuilds the classes
  // from those that remain. Undoable like any other mutation.
  void withdraw(ConstraintOwner owner);

  bool necessarily_codesignate(VarId a, VarId b) const;
  // True when codesignate(a, b) would succeed now.
  bool possibly_codesignate(VarId a, VarId b) const;
  // The constant a node is bound to, if any.
  std::optional<ObjectId> value(VarId v) const;
  bool is_ivar(VarId v) const;
  bool is_constant(VarId v) const { return v < object_count_; }
  VarId find(VarId v) const;
  // The objects v may still denote, ascending.
  std::vector<ObjectId> domain(VarId v) const;
  std::size_t node_count() const;
  std::size_t object_count() const { return object_count_; }

  std::size_t mark() const;
  void undo_to(std::size_t mark);

 private:
  // Implementation state is the implementer's choice; the public interface
  // above is the contract.
  std::size_t object_count_ = 0;
};

}  // namespace ipem::blackboard

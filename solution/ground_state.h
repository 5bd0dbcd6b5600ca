#pragma once
// Ground states for the validator, kept apart from the partial plan's
// structures on purpose: the validator must not share code paths with the
// planner it checks. Atoms get dense numbers as they are met; the timeline
// stores the current state as bits and, per atom, the states at which its
// truth changed, so the state before any step can be asked for later (method
// preconditions) without copying a state per step.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "blackboard/schema.h"

namespace ipem::solution {

// Hashes a ground atom for the atom table.
struct GroundAtomKeyHash {
  std::size_t operator()(const blackboard::GroundAtom& atom) const noexcept;
};

// Dense numbers for the ground atoms one validation meets.
class AtomTable {
 public:
  using AtomId = std::uint32_t;

  AtomId intern(const blackboard::GroundAtom& atom);
  std::optional<AtomId> find(const blackboard::GroundAtom& atom) const;
  const blackboard::GroundAtom& atom(AtomId id) const { return atoms_[id]; }
  std::size_t size() const { return atoms_.size(); }

 private:
  std::vector<blackboard::GroundAtom> atoms_;
  std::unordered_map<blackboard::GroundAtom, AtomId, GroundAtomKeyHash> ids_;
};

// What one step changed: atoms that became false, then atoms that became
// true (each only when its truth really changed).
struct StateChange {
  std::vector<blackboard::GroundAtom> removed;
  std::vector<blackboard::GroundAtom> added;
};

// The states along a sequential plan under the closed world assumption:
// state 0 is the initial state, state k the state after k steps.
class StateTimeline {
 public:
  explicit StateTimeline(const std::vector<blackboard::GroundAtom>& init);

  // True in the latest state.
  bool holds(const blackboard::GroundAtom& atom) const;
  // True in state `state` (0 <= state <= steps applied).
  bool holds_at(const blackboard::GroundAtom& atom, std::size_t state) const;
  // Moves to the next state: deletes first, then adds, so an atom both
  // deleted and added ends true (standard PDDL semantics).
  StateChange apply(const std::vector<blackboard::GroundAtom>& deletes,
                    const std::vector<blackboard::GroundAtom>& adds);
  std::size_t latest_state() const { return latest_; }
  // The first state after `state` in which the atom (or some atom of the
  // predicate) differs from the state before; kNever if none does.
  static constexpr std::size_t kNever = static_cast<std::size_t>(-1);
  std::size_t next_change(const blackboard::GroundAtom& atom, std::size_t state) const;
  std::size_t next_change(blackboard::PredicateId predicate, std::size_t state) const;
  // The atoms true in the latest state, in table order.
  std::vector<blackboard::GroundAtom> true_atoms() const;

 private:
  AtomTable atoms_;
  std::vector<bool> initial_;
  std::vector<bool> current_;
  // Per atom, ascending: the states k whose truth differs from state k - 1.
  std::vector<std::vector<std::uint32_t>> changes_;
  // Per predicate, ascending and without repeats: the states in which some
  // of its atoms changed.
  std::vector<std::vector<std::uint32_t>> predicate_changes_;
  std::size_t latest_ = 0;
};

}  // namespace ipem::solution

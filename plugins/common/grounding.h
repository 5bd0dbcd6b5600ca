#pragma once
// Grounding under the delete relaxation, shared by reduce's reachability
// pruning and the relaxed cost heuristics: the ground atoms reached from the
// initial state when deletes are ignored, and the enumeration of an action's
// instances whose positive preconditions are all among them.
//
// Computed by grounding, not on the lifted level: a fixpoint over the
// reached ground atoms in which each action's positive precondition literals
// are joined against the atoms reached so far (the Datalog exploration of
// Fast Downward's translator, evaluated naively round by round), typed
// parameters ranging over the objects of their types, equalities checked,
// negative preconditions ignored as the relaxation allows.

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <unordered_map>
#include <utility>
#include <vector>

#include "blackboard/plan.h"
#include "blackboard/schema.h"

namespace ipem::plugins::common {

using AtomId = std::uint32_t;
inline constexpr AtomId kNoAtom = std::numeric_limits<AtomId>::max();

// Ground atoms with dense ids in the order they were added, listed by
// predicate for joins and hashed for lookups. Ids are never reused.
class GroundAtomIndex {
 public:
  explicit GroundAtomIndex(std::size_t predicate_count) : by_predicate_(predicate_count) {}

  // The atom's id and whether it is new; {kNoAtom, false} for a predicate
  // the index was not made for.
  std::pair<AtomId, bool> add(const blackboard::GroundAtom& atom);
  std::optional<AtomId> find(const blackboard::GroundAtom& atom) const;
  bool contains(const blackboard::GroundAtom& atom) const { return ids_.contains(atom); }
  const blackboard::GroundAtom& atom(AtomId id) const { return atoms_[id]; }
  // Ids of the predicate's atoms in the order they were added.
  std::span<const AtomId> of_predicate(blackboard::PredicateId predicate) const;
  std::size_t size() const { return atoms_.size(); }
  std::size_t predicate_count() const { return by_predicate_.size(); }

 private:
  std::vector<blackboard::GroundAtom> atoms_;
  std::vector<std::vector<AtomId>> by_predicate_;
  std::unordered_map<blackboard::GroundAtom, AtomId, blackboard::GroundAtomHash> ids_;
};

// Enumerates the instances of one action whose positive preconditions are
// all in an index: a backtracking join that always extends the literal with
// the most arguments already bound (a fully bound one is a hash lookup).
// Parameters no positive precondition mentions range over their types. The
// index must not change while run() is going on.
class InstanceEnumerator {
 public:
  // Receives one binding per instance (one object per parameter); returns
  // false to stop the enumeration.
  using Callback = std::function<bool(std::span<const blackboard::ObjectId> binding)>;

  InstanceEnumerator(const blackboard::Domain& domain, const blackboard::Problem& problem,
                     const blackboard::ActionSchema& action, const GroundAtomIndex& atoms);

  // False when the callback stopped the enumeration.
  bool run(const Callback& on_instance);

 private:
  static constexpr blackboard::ObjectId kUnbound = std::numeric_limits<blackboard::ObjectId>::max();

  blackboard::ObjectId value(const blackboard::Term& term) const {
    return term.is_constant() ? term.index : binding_[term.index];
  }
  bool equalities_hold() const;
  bool join(std::size_t matched);
  bool unify(const blackboard::Atom& atom, const blackboard::GroundAtom& fact,
             std::vector<std::uint32_t>& newly_bound);
  bool bind_rest(std::uint32_t parameter);

  const blackboard::ActionSchema& action_;
  const GroundAtomIndex& atoms_;
  std::vector<const blackboard::Literal*> literals_;  // the positive preconditions
  std::vector<bool> used_;
  std::vector<std::vector<bool>> fits_;                     // per parameter, per object
  std::vector<std::vector<blackboard::ObjectId>> fitting_;  // per parameter
  std::vector<blackboard::ObjectId> binding_;
  blackboard::GroundAtom probe_;  // a fully bound literal, for the lookup
  const Callback* on_instance_ = nullptr;
};

// The relaxed fixpoint: every ground atom reachable when deletes are
// ignored, and which actions have a reachable instance.
struct RelaxedExploration {
  explicit RelaxedExploration(std::size_t predicate_count) : atoms(predicate_count) {}

  GroundAtomIndex atoms;        // the problem's init first: ids [0, init_count)
  std::size_t init_count = 0;   // distinct init atoms
  std::vector<bool> reachable;  // per ActionId
};

RelaxedExploration explore_relaxed(const blackboard::PlanningTask& task);
// The same fixpoint from another start (a state met during execution, say):
// `start` takes the place of the problem's init, ids [0, init_count).
RelaxedExploration explore_relaxed(const blackboard::PlanningTask& task,
                                   std::span<const blackboard::GroundAtom> start);

// The atom an effect or precondition literal denotes under a binding of
// its action's parameters, written into `out` (whose storage is reused).
void ground_atom(const blackboard::Atom& atom, std::span<const blackboard::ObjectId> binding,
                 blackboard::GroundAtom& out);

}  // namespace ipem::plugins::common

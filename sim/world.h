#pragma once
// The simulated world: the set of ground atoms that are true, starting from
// the problem's init. Only the simulator writes it; an executive sees it only
// through observations, so this class has no notion of time or executions.

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "blackboard/schema.h"

namespace ipem::sim {

// A ground atom to make true (positive) or false: an effect, an exogenous
// change, a side effect of a bumped manipulator.
struct GroundLiteral {
  blackboard::GroundAtom atom;
  bool positive = true;
  friend bool operator==(const GroundLiteral&, const GroundLiteral&) = default;
};

class World {
 public:
  World() = default;
  explicit World(const blackboard::Problem& problem);
  explicit World(const std::vector<blackboard::GroundAtom>& atoms);

  bool holds(const blackboard::GroundAtom& atom) const { return atoms_.contains(atom); }
  // Ordered, so two worlds compare and print the same way everywhere.
  const std::set<blackboard::GroundAtom>& atoms() const { return atoms_; }

  // Applies `changes` as one PDDL effect: deletes first, then adds, so an
  // atom both deleted and added ends up true. Returns what actually changed,
  // deletions first (each in the order given); a literal that is already so
  // changes nothing and is not returned.
  std::vector<GroundLiteral> apply(const std::vector<GroundLiteral>& changes);

  friend bool operator==(const World&, const World&) = default;

 private:
  std::set<blackboard::GroundAtom> atoms_;
};

// The schema atom `atom` with its parameters replaced by `args`.
blackboard::GroundAtom ground(const blackboard::Atom& atom,
                              const std::vector<blackboard::ObjectId>& args);

// The first part of `condition` that does not hold in `world` under `args`,
// written for a person, or none when all of it holds. Negative literals hold
// when the atom is absent (closed world).
std::optional<std::string> unmet(const blackboard::PlanningTask& task,
                                 const blackboard::Condition& condition,
                                 const std::vector<blackboard::ObjectId>& args, const World& world);

// "(on a b)" / "(not (on a b))" for messages and test output.
std::string describe(const blackboard::PlanningTask& task, const blackboard::GroundAtom& atom);
std::string describe(const blackboard::PlanningTask& task, const GroundLiteral& literal);

}  // namespace ipem::sim

#pragma once
// The additive heuristic h_add (Bonet & Geffner 2001; VHPOP's "ADD") over
// the ground atoms of a task, for strategies that rate partial plans by the
// cost of their open conditions.
//
// Delete relaxation: an init atom costs 0; a ground action instance whose
// positive preconditions are all reachable costs 1 + the sum of their
// costs (negative preconditions are ignored, equalities and parameter types
// respected); an atom costs the least over the instances that add it;
// anything unreachable costs infinity. Synthetic actions (`__` names, see
// method_preconditions.h) are never achievers. Costs are those of the
// problem's initial state: the world changing the CWD during execution does
// not change them.
//
// Built once per task by grounding (grounding.h) and a Dijkstra-style
// fixpoint over the instances; afterwards every query is const, reads only
// immutable tables and Plan's const accessors, and allocates nothing for
// literals of up to eight arguments, so concurrent estimates are safe.
//
// The fixpoint also keeps each reached atom's best achiever (FF's best
// supporter): the instance of least cost that adds it, first found on ties.
// Only instances that are some atom's best achiever are kept, each as its
// action and its positive preconditions, so the graph is no larger than the
// reached atoms and their achievers' preconditions. relaxed_plan.h extracts
// relaxed plans from it.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "blackboard/plan.h"
#include "blackboard/schema.h"

namespace ipem::plugins::common {
struct RelaxedExploration;
}  // namespace ipem::plugins::common

namespace ipem::plugins::heuristics {

inline constexpr double kInfiniteCost = std::numeric_limits<double>::infinity();

// A reached atom, numbered densely over [0, RelaxedCosts::reached_count()).
using ReachedAtom = std::uint32_t;
// A kept best achiever, numbered densely over [0, best_achiever_count()).
using AchieverId = std::uint32_t;
inline constexpr AchieverId kNoAchiever = std::numeric_limits<AchieverId>::max();

// h_add tables of one PlanningTask (which need not outlive them).
class RelaxedCosts {
 public:
  explicit RelaxedCosts(const blackboard::PlanningTask& task);

  // h_add of a ground atom: 0 in init, kInfiniteCost when unreachable.
  double cost(const blackboard::GroundAtom& atom) const;
  // h_add of `(not atom)`: 0 when the atom is false in init, else the least
  // cost of an instance that deletes it, kInfiniteCost when none does.
  double negated_cost(const blackboard::GroundAtom& atom) const;
  // The least cost of a ground instance of the schema, 1 + h_add of its
  // positive preconditions (so the preconditions alone cost one less);
  // kInfiniteCost when no instance is reachable, or for an unknown id.
  double schema_cost(blackboard::ActionId action) const;

  // h_add of a literal of `plan` (whose task these tables were built from)
  // under the plan's current bindings: for a positive literal, the least cost
  // of a reached atom of its predicate that the arguments may still denote
  // (argument i's bound object, or an object in bindings().domain(arg i);
  // positions whose arguments codesignate need the same object, positions
  // whose arguments are separated need different ones). A negative literal
  // costs 0 unless it is fully bound to an atom of init (the simplest sound
  // test of "may be false in init"); then negated_cost(atom).
  double estimate(const blackboard::Plan& plan, const blackboard::PlanLiteral& literal) const;

  // The atom estimate() prices a positive literal by: the cheapest reached
  // atom the literal may still denote, ties to the least objects; nullopt
  // when none (the estimate is then infinite) or the literal is negative.
  std::optional<ReachedAtom> cheapest_atom(const blackboard::Plan& plan,
                                           const blackboard::PlanLiteral& literal) const;
  // The reached atom with these objects, if reached.
  std::optional<ReachedAtom> reached_atom(const blackboard::GroundAtom& atom) const;
  double cost(ReachedAtom atom) const;
  blackboard::GroundAtom ground(ReachedAtom atom) const;

  // The atom's best achiever; kNoAchiever for the atoms of init.
  AchieverId best_achiever(ReachedAtom atom) const { return best_achiever_[atom]; }
  blackboard::ActionId achiever_action(AchieverId achiever) const {
    return achiever_actions_[achiever];
  }
  // The achiever's distinct positive preconditions, all reached.
  std::span<const ReachedAtom> achiever_preconditions(AchieverId achiever) const {
    return {achiever_preconditions_.data() + achiever_begin_[achiever],
            achiever_preconditions_.data() + achiever_begin_[achiever + 1]};
  }
  std::size_t best_achiever_count() const { return achiever_actions_.size(); }

  // Atoms with a finite cost (= the relaxed-reachable atoms).
  std::size_t reached_count() const { return reached_count_; }
  // Ground instances of achievers (non-synthetic actions with add effects).
  std::size_t achiever_instance_count() const { return achiever_instance_count_; }

 private:
  // The reached atoms of one predicate. Atom k's objects are
  // args[k * arity, (k + 1) * arity); atoms are ordered by ascending cost, so
  // the first match of a scan is the cheapest.
  struct PredicateTable {
    std::uint32_t arity = 0;
    std::vector<blackboard::ObjectId> args;
    std::vector<double> costs;
    std::vector<double> delete_costs;          // meaningful for init atoms (cost 0)
    std::vector<std::uint32_t> lexicographic;  // atom numbers by ascending objects
    // For position i and object o, the atoms with o at i (ascending, hence by
    // cost) are postings[begin[i * (objects + 1) + o], begin[... + o + 1]).
    std::vector<std::uint32_t> posting_begin;
    std::vector<std::uint32_t> postings;

    std::size_t size() const { return costs.size(); }
    std::span<const blackboard::ObjectId> atom(std::uint32_t k) const {
      return {args.data() + std::size_t{k} * arity, arity};
    }
    std::span<const std::uint32_t> with_object(std::uint32_t position, blackboard::ObjectId object,
                                               std::size_t object_count) const;
  };

  // The atom number of `objects` in the table, if reached.
  static std::optional<std::uint32_t> find(const PredicateTable& table,
                                           std::span<const blackboard::ObjectId> objects);
  // The table atom number of cheapest_atom().
  std::optional<std::uint32_t> cheapest_in_table(const PredicateTable& table,
                                                 const blackboard::Plan& plan,
                                                 const blackboard::PlanLiteral& literal) const;
  // Fills predicates_ and first_reached_ from the reached atoms of each
  // predicate (ids of `exploration`), their costs and, per init atom, the
  // cost of deleting it. Returns the ReachedAtom of every reached atom id.
  std::vector<ReachedAtom> build_tables(const blackboard::Domain& domain,
                                        const common::RelaxedExploration& exploration,
                                        const std::vector<std::vector<std::uint32_t>>& by_predicate,
                                        const std::vector<double>& atom_costs,
                                        const std::vector<double>& delete_costs);

  std::size_t object_count_ = 0;
  std::vector<PredicateTable> predicates_;  // per PredicateId
  // Reached atom r is atom r - first_reached_[p] of predicate p's table.
  std::vector<ReachedAtom> first_reached_;  // per PredicateId, then the total
  std::vector<AchieverId> best_achiever_;   // per ReachedAtom
  std::vector<blackboard::ActionId> achiever_actions_;
  std::vector<std::uint32_t> achiever_begin_{0};
  std::vector<ReachedAtom> achiever_preconditions_;
  std::vector<double> schema_costs_;  // per ActionId
  std::size_t reached_count_ = 0;
  std::size_t achiever_instance_count_ = 0;
};

}  // namespace ipem::plugins::heuristics

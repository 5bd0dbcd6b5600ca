#pragma once
// The relaxed plan estimate (FF's h_FF, Hoffmann & Nebel 2001; RePOP's and
// AltAlt's estimate of a set of open conditions): rather than adding up
// h_add per goal, which prices a subgoal shared by several goals once per
// goal, extract one relaxed plan for all goals together and count its
// distinct ground action instances.
//
// Extraction walks backwards from the goals' atoms through the best
// achievers RelaxedCosts keeps (its least-cost instance per atom, so the
// walk is acyclic: an achiever's preconditions are all cheaper than what it
// adds). Atoms of init need nothing; every other atom brings in its best
// achiever once, and that achiever's preconditions in turn. The cost is the
// number of achievers brought in.
//
// The tables are read-only; all mutable state lives in a RelaxedPlanScratch,
// so calls that each use their own scratch may run concurrently.

#include <cstdint>
#include <span>
#include <vector>

#include "blackboard/plan.h"
#include "blackboard/schema.h"
#include "plugins/heuristics/relaxed_costs.h"

namespace ipem::plugins::heuristics {

// Reusable working memory of relaxed plan extraction: marks over atoms and
// achievers, cleared in constant time by a generation count, and the
// achievers of the last extraction. Works with any RelaxedCosts; one scratch
// per thread.
class RelaxedPlanScratch {
 public:
  // The distinct best achievers of the last extraction, in the order the
  // walk first reached them (deterministic for given tables and goals).
  std::span<const AchieverId> achievers() const { return achievers_; }

 private:
  friend class RelaxedPlanExtraction;

  std::vector<std::uint32_t> atom_mark_;      // per ReachedAtom
  std::vector<std::uint32_t> achiever_mark_;  // per AchieverId
  std::vector<ReachedAtom> pending_;
  std::vector<AchieverId> achievers_;
  std::uint32_t generation_ = 0;
};

// The number of distinct actions of a relaxed plan for all `goals` (reached
// atoms); 0 when all hold in init.
double relaxed_plan_cost(const RelaxedCosts& costs, std::span<const ReachedAtom> goals,
                         RelaxedPlanScratch& scratch);

// The same for ground atoms; kInfiniteCost when one is unreachable.
double relaxed_plan_cost(const RelaxedCosts& costs, std::span<const blackboard::GroundAtom> goals,
                         RelaxedPlanScratch& scratch);

// The relaxed plan estimate of literals of `plan` (whose task `costs` was
// built from) under its bindings. Each positive literal stands for the atom
// RelaxedCosts::cheapest_atom picks, and the atoms share one relaxed plan; a
// negative literal adds its own estimate() (0, or the cost of deleting the
// init atom it is bound to), since deletes are outside the relaxation.
// kInfiniteCost when any literal is unreachable.
double relaxed_plan_cost(const RelaxedCosts& costs, const blackboard::Plan& plan,
                         std::span<const blackboard::PlanLiteral* const> goals,
                         RelaxedPlanScratch& scratch);

}  // namespace ipem::plugins::heuristics

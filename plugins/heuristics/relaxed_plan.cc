// Relaxed plan extraction over the best achievers of RelaxedCosts.

#include "plugins/heuristics/relaxed_plan.h"

#include <algorithm>
#include <limits>
#include <optional>

namespace ipem::plugins::heuristics {

namespace bb = ipem::blackboard;

// Befriended by the scratch: one extraction's use of its buffers.
class RelaxedPlanExtraction {
 public:
  RelaxedPlanExtraction(const RelaxedCosts& costs, RelaxedPlanScratch& scratch)
      : costs_(costs), scratch_(scratch) {
    if (scratch_.atom_mark_.size() < costs.reached_count())
      scratch_.atom_mark_.resize(costs.reached_count(), 0);
    if (scratch_.achiever_mark_.size() < costs.best_achiever_count())
      scratch_.achiever_mark_.resize(costs.best_achiever_count(), 0);
    // Marks of earlier generations read as unmarked; on wrap-around, clear.
    if (scratch_.generation_ == std::numeric_limits<std::uint32_t>::max()) {
      std::fill(scratch_.atom_mark_.begin(), scratch_.atom_mark_.end(), 0);
      std::fill(scratch_.achiever_mark_.begin(), scratch_.achiever_mark_.end(), 0);
      scratch_.generation_ = 0;
    }
    generation_ = ++scratch_.generation_;
    scratch_.pending_.clear();
    scratch_.achievers_.clear();
  }

  void add_goal(ReachedAtom atom) { require(atom); }

  double run() {
    std::vector<ReachedAtom>& pending = scratch_.pending_;
    while (!pending.empty()) {
      const ReachedAtom atom = pending.back();
      pending.pop_back();
      const AchieverId achiever = costs_.best_achiever(atom);
      if (achiever == kNoAchiever || scratch_.achiever_mark_[achiever] == generation_) continue;
      scratch_.achiever_mark_[achiever] = generation_;
      scratch_.achievers_.push_back(achiever);
      for (ReachedAtom precondition : costs_.achiever_preconditions(achiever))
        require(precondition);
    }
    return static_cast<double>(scratch_.achievers_.size());
  }

 private:
  void require(ReachedAtom atom) {
    if (scratch_.atom_mark_[atom] == generation_) return;
    scratch_.atom_mark_[atom] = generation_;
    scratch_.pending_.push_back(atom);
  }

  const RelaxedCosts& costs_;
  RelaxedPlanScratch& scratch_;
  std::uint32_t generation_ = 0;
};

double relaxed_plan_cost(const RelaxedCosts& costs, std::span<const ReachedAtom> goals,
                         RelaxedPlanScratch& scratch) {
  RelaxedPlanExtraction extraction(costs, scratch);
  for (ReachedAtom goal : goals) extraction.add_goal(goal);
  return extraction.run();
}

double relaxed_plan_cost(const RelaxedCosts& costs, std::span<const bb::GroundAtom> goals,
                         RelaxedPlanScratch& scratch) {
  RelaxedPlanExtraction extraction(costs, scratch);
  for (const bb::GroundAtom& goal : goals) {
    const std::optional<ReachedAtom> atom = costs.reached_atom(goal);
    if (!atom) return kInfiniteCost;
    extraction.add_goal(*atom);
  }
  return extraction.run();
}

double relaxed_plan_cost(const RelaxedCosts& costs, const bb::Plan& plan,
                         std::span<const bb::PlanLiteral* const> goals,
                         RelaxedPlanScratch& scratch) {
  RelaxedPlanExtraction extraction(costs, scratch);
  double negative = 0;
  for (const bb::PlanLiteral* goal : goals) {
    if (!goal->positive) {
      negative += costs.estimate(plan, *goal);
      continue;
    }
    const std::optional<ReachedAtom> atom = costs.cheapest_atom(plan, *goal);
    if (!atom) return kInfiniteCost;
    extraction.add_goal(*atom);
  }
  if (negative == kInfiniteCost) return kInfiniteCost;
  return extraction.run() + negative;
}

}  // namespace ipem::plugins::heuristics

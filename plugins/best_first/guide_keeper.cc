#include "plugins/best_first/guide_keeper.h"

#include <utility>
#include <vector>

namespace ipem::plugins::best_first {

namespace bb = ipem::blackboard;

namespace {

std::vector<bb::GroundAtom> cwd_atoms(const bb::Plan& plan) {
  std::vector<bb::GroundAtom> atoms;
  for (bb::CwdFactId fact = 0; fact < plan.cwd_slot_count(); ++fact)
    if (plan.cwd_fact_alive(fact)) atoms.push_back(plan.cwd_fact(fact));
  return atoms;
}

}  // namespace

GuideKeeper::Key GuideKeeper::key_of(const bb::Plan& plan) {
  // Within one plan's history the CWD changes only with the world's
  // events, which the epoch counts (undo turns it back).
  return Key{&plan.task(), plan.cwd_slot_count(), plan.world_epoch()};
}

guides::SearchSpace* GuideKeeper::space_for(const bb::Plan& plan) {
  const bb::Problem& problem = plan.problem();
  if (problem.has_htn) return nullptr;
  if (space_task_ != &plan.task()) {
    space_.reset();
    space_task_ = &plan.task();
    space_failed_ = false;
  }
  // Grounded from what the executing steps will add too: a plan the CWD
  // alone cannot reach may be one their effects lead to.
  const std::vector<bb::GroundAtom> cwd = atoms_to_expect(plan);
  if (space_ && space_->covers(cwd)) return space_.get();
  if (space_) {
    space_ = space_->extended_by(cwd);
  } else if (!space_failed_) {
    if (!problem.goal_parameters.empty()) {
      const guides::LiftedGoal goal{problem.goal_parameters, &problem.goal};
      space_ = guides::SearchSpace::build(plan.task(), cwd, {}, &goal);
    } else if (const std::optional<std::vector<guides::GroundGoal>> goals = ground_goals(plan)) {
      space_ = guides::SearchSpace::build(plan.task(), cwd, *goals);
    }
  }
  // A goal unreachable from every state seen, or goals with no ground form.
  space_failed_ = space_ == nullptr;
  return space_.get();
}

std::optional<PlanGuide> GuideKeeper::search(const bb::Plan& plan) {
  ++statistics_.searched;
  guides::SearchSpace* space = space_for(plan);
  if (space == nullptr) return make_plan_guide(plan, limits_);
  guides::ForwardSearchResult found = space->plan(space->state(cwd_atoms(plan)), limits_);
  if (found.outcome != guides::ForwardSearchResult::Outcome::kFound) return std::nullopt;
  if (!plan.problem().goal_parameters.empty())
    return PlanGuide(plan, std::move(found.plan), std::move(found.goal_binding));
  return PlanGuide(plan, std::move(found.plan));
}

std::optional<PlanGuide> GuideKeeper::adapt(const bb::Plan& plan) {
  guides::SearchSpace* space = space_for(plan);
  if (space == nullptr) return std::nullopt;
  // What the guide the plan followed said of its steps: their order and
  // objects, for what the plan's own orders and bindings leave open.
  std::vector<std::vector<bb::ObjectId>> hint;
  std::vector<std::int64_t> order_hint;
  if (guide_) {
    guide_->match(plan);
    hint.resize(plan.step_count());
    order_hint.assign(plan.step_count(), -1);
    for (bb::StepId s = 2; s < plan.step_count(); ++s) {
      const std::int64_t position = guide_->position_of(s);
      if (position < 1 || static_cast<std::size_t>(position) > guide_->size()) continue;
      order_hint[s] = position;
      hint[s] = guide_->objects_of(static_cast<std::size_t>(position));
    }
  }
  std::optional<AdaptedSequence> adapted = adapt_plan(plan, *space, hint, order_hint, adaptation_);
  if (!adapted) return std::nullopt;
  ++statistics_.adapted;
  statistics_.bridged += adapted->repair == AdaptedSequence::Repair::kBridged;
  statistics_.replanned += adapted->repair == AdaptedSequence::Repair::kReplanned;
  return PlanGuide(plan, std::move(*adapted));
}

GuideKeeper::StepsToCome GuideKeeper::steps_to_come(const bb::Plan& plan) {
  StepsToCome steps;
  for (bb::StepId s = 2; s < plan.step_count(); ++s)
    if (plan.alive(s) && plan.kind(s) == bb::StepKind::kPrimitive &&
        plan.state(s) != bb::StepState::kTimedOut)
      steps.emplace_back(s, plan.state(s));
  return steps;
}

const PlanGuide* GuideKeeper::guide(const bb::Plan& plan) {
  const Key key = key_of(plan);
  if (!key_ || !(*key_ == key)) {
    key_ = key;
    guide_ = search(plan);
  }
  return guide_ ? &*guide_ : nullptr;
}

void GuideKeeper::adapt_now(const bb::Plan& plan, bool world_changed) {
  adapted_for_ = steps_to_come(plan);
  std::optional<PlanGuide> adapted = adapt(plan);
  if (!adapted && world_changed) adapted = search(plan);
  guide_ = std::move(adapted);
  key_ = key_of(plan);
}

void GuideKeeper::new_root(const bb::Plan& plan, knowledge_sources::RootChange change) {
  using knowledge_sources::RootChange;
  if (change == RootChange::kStart) {
    // A new plan (a fresh start reuses the strategy): nothing of the old
    // one's guide applies to its steps.
    key_.reset();
    guide_.reset();
    return;
  }
  if (plan.problem().has_htn) {
    // The progression guide is searched again once the CWD has changed.
    if (change == RootChange::kWorldChange) key_.reset();
    return;
  }
  // Nothing was followed yet (no plan rated since the root changed): leave
  // the guide to be made when one is.
  if (!key_) return;
  const bool world_changed = change == RootChange::kWorldChange;
  // A commitment that changed no step (an excision the world caused: ranges
  // and their bindings only) leaves the adapted sequence as it was.
  if (!world_changed && guide_ && guide_->adapted() && steps_to_come(plan) == adapted_for_ &&
      *key_ == key_of(plan))
    return;
  adapt_now(plan, world_changed);
}

}  // namespace ipem::plugins::best_first

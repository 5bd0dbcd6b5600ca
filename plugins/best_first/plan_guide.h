#pragma once
// A sequential ground plan (guides::forward_search) seen as the causal
// structure a partial plan may follow: for every precondition of every
// step of the sequence, and every goal, the step that last achieved it
// before (its achiever; BEGIN for what held from the start and was never
// touched). A partial plan *follows* the guide when each of its steps
// stands for a distinct step of the sequence, each protection range runs
// from the achiever the guide names for that precondition, every step's
// bindings can still denote the guide step's objects, and no ordering puts
// steps against the sequence's order. Such a plan can always be completed
// by adding the guide steps still missing, with the guide's links, ordered
// as the sequence is: the sequence itself witnesses that nothing threatens
// those links. So the best-first strategy can search the plans that follow
// the guide almost without backtracking and keep every other plan as a
// fallback, which leaves the search complete.
//
// On a hierarchical problem the guide is a decomposition
// (guides::htn_search) and its primitive steps in the order applied. A plan
// follows it when, in addition, its initial network's steps stand for the
// decomposition's roots, every expanded step used the method the
// decomposition chose, with children standing for the method's nodes, and
// every unexpanded step can still denote its node's task. Method
// precondition steps (synthetic) are left out of the matching: their
// bindings are those of the children they precede.
//
// Numbering: guide step i in [1, size()] is the sequence's element i - 1;
// 0 stands for BEGIN and size() + 1 for END.
//
// An adapted guide (plan_adaptation.h) comes from the plan itself after the
// world changed: each of its steps either keeps a step of the plan (those
// stand for it by identity: executing and committed steps included) or is
// new (a bridge step, which a new plan step stands for through the ranges,
// as above). The plan may still hold the steps the adaptation dropped and
// ranges made before the world's change that the guide gives another
// producer (Plan::made_before_world_change): both are work still to do (an
// excision, a retraction) rather than a reason not to follow, but a range
// made after the change must agree with the guide.
//
// A goal with variables (PDDL `exists`): the search grounds it lazily (one
// goal instance per assignment, tried in its goal test, see
// guides::LiftedGoal) and the guide keeps the instance the sequence
// reaches; END stands for it as any step stands for its guide step, so a
// plan follows the guide only while END's variables can still denote that
// instance. A hierarchical problem with such a goal gets no guide (the
// progression HTN search takes ground goals only): the strategy then
// searches the plan space by its own estimate.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "blackboard/plan.h"
#include "plugins/best_first/plan_adaptation.h"
#include "plugins/guides/forward_search.h"
#include "plugins/guides/htn_search.h"

namespace ipem::plugins::best_first {

class PlanGuide {
 public:
  // `sequence` must be applicable from the plan's CWD and reach its goals
  // (END's preconditions), as forward_search returns it.
  // `goal_binding`: for a goal with variables, the objects END's arguments
  // stand for (one per goal variable) at the end of the sequence.
  PlanGuide(const blackboard::Plan& plan, std::vector<guides::GroundStep> sequence,
            std::vector<blackboard::ObjectId> goal_binding = {});
  // A decomposition of the plan's initial task network.
  PlanGuide(const blackboard::Plan& plan, guides::HtnSearchResult decomposition);
  // The plan's own steps mended after a change of the world.
  PlanGuide(const blackboard::Plan& plan, AdaptedSequence adapted);

  bool adapted() const { return adapted_; }
  // Adapted guides: whether the adaptation left plan step `step` out (it
  // is to be excised, not completed).
  bool drops(blackboard::StepId step) const {
    return std::binary_search(dropped_.begin(), dropped_.end(), step);
  }
  // Adapted guides: whether plan step `step` is one the guide keeps (it
  // existed when the guide was made and the sequence has a step for it).
  bool keeps(blackboard::StepId step) const {
    return step < kept_position_.size() && kept_position_[step] >= 0;
  }
  // Those steps, ascending (empty for other guides).
  std::span<const blackboard::StepId> dropped() const { return dropped_; }
  // Adapted guides: whether a range made before the world changed links
  // what the guide links (its producer is the guide's achiever of the
  // consumer's precondition). Such a range joins steps that existed before
  // the change, so the kept steps alone decide; a range into a dropped
  // step goes with it and counts as agreeing. True for other guides.
  bool old_range_agrees(const blackboard::Plan& plan, blackboard::RangeId range) const;
  const AdaptedSequence::Repair& repair() const { return repair_; }
  // The ground steps, in order.
  const std::vector<guides::GroundStep>& sequence() const { return sequence_; }

  std::size_t size() const { return sequence_.size(); }
  // The work the guide leads to, counted as the strategy's g counts it:
  // PDDL, the guide steps END needs, directly or through other guide steps'
  // links (the size of the deordered plan); HTN, the decomposition's
  // primitive steps (synthetic ones aside) and compound tasks.
  std::size_t needed() const { return needed_; }

  struct Match {
    bool follows = false;     // the plan follows the guide (see above)
    std::size_t matched = 0;  // of needed(): the plan's steps and expansions standing for it
    // Adapted guides: dropped steps still in the plan and old ranges the
    // guide gives another producer, each one fix away from the guide.
    std::size_t to_undo = 0;
  };
  Match match(const blackboard::Plan& plan) const;
  // What the guide links precondition `index` of plan step `consumer` (END
  // for a goal) to, for a plan that follows it: the plan step standing for
  // the guide step that achieves it (BEGIN for what held from the start),
  // or, when no plan step stands for that one yet, kNoStep and its action.
  // nullopt when the plan does not follow, the consumer stands for no guide
  // step, or the guide is a decomposition. Matches the plan again.
  struct Support {
    blackboard::StepId producer = blackboard::kNoStep;
    blackboard::ActionId action = 0;
  };
  std::optional<Support> support_of(const blackboard::Plan& plan, blackboard::StepId consumer,
                                    std::uint32_t index) const;
  // After match(plan): the guide step (1-based) plan step `step` stands
  // for, or -1.
  std::int64_t position_of(blackboard::StepId step) const {
    return step < index_of_step_.size() ? index_of_step_[step] : -1;
  }
  // The objects guide step `position` (1-based) binds its arguments to.
  const std::vector<blackboard::ObjectId>& objects_of(std::size_t position) const {
    return sequence_[position - 1].binding;
  }

 private:
  // The guide step whose effect supports precondition `index` of guide step
  // `step` (END included); 0 for BEGIN.
  std::uint32_t achiever(std::uint32_t step, std::uint32_t index) const {
    return achievers_[achiever_begin_[step] + index];
  }
  void compute_achievers(const blackboard::Plan& plan);
  void compute_needed();
  bool can_denote(const blackboard::Plan& plan, blackboard::StepId step,
                  std::span<const blackboard::ObjectId> objects) const;
  bool can_stand_for(const blackboard::Plan& plan, blackboard::StepId step,
                     std::uint32_t guide_step) const;
  // HTN: maps the plan's hierarchy onto the decomposition, counting the
  // matched work; false when they disagree.
  bool match_hierarchy(const blackboard::Plan& plan, std::size_t& matched) const;
  // Whether the ranges and orderings of the steps index_of_step_ maps agree
  // with the guide.
  bool links_and_orders_agree(const blackboard::Plan& plan) const;
  Match match_adapted(const blackboard::Plan& plan) const;
  // Whether no ordering of the plan puts two of the steps index_of_step_
  // maps against the sequence's order.
  bool orders_agree(const blackboard::Plan& plan, std::span<const blackboard::StepId> mapped) const;

  std::vector<guides::GroundStep> sequence_;
  std::vector<blackboard::ObjectId> goal_binding_;  // empty for a ground goal
  std::vector<std::uint32_t> achiever_begin_;  // per guide step incl. BEGIN and END, then the end
  std::vector<std::uint32_t> achievers_;
  std::size_t needed_ = 0;
  bool hierarchical_ = false;
  bool adapted_ = false;
  AdaptedSequence::Repair repair_ = AdaptedSequence::Repair::kNone;
  std::vector<bool> needed_step_;            // per guide step incl. BEGIN and END
  std::vector<blackboard::StepId> kept_;     // adapted: per guide step, the plan step it keeps
  std::vector<blackboard::StepId> dropped_;  // adapted: ascending
  std::vector<std::int64_t> kept_position_;  // adapted: per plan step id, its guide step or -1
  std::vector<guides::GroundGoal> adapted_goals_;  // adapted: END's preconditions, ground
  std::vector<guides::DecompositionNode> nodes_;   // HTN only
  std::vector<std::uint32_t> roots_;
  // match's working memory (the strategy calls from one thread).
  mutable std::vector<std::int64_t> index_of_step_;
  mutable std::vector<bool> guide_step_used_;
  mutable std::vector<blackboard::StepId> worklist_;
  mutable std::vector<std::pair<blackboard::StepId, std::uint32_t>> node_stack_;
  mutable std::vector<blackboard::StepId> by_position_;
  mutable std::vector<std::uint64_t> later_;
};

// The ground goals of the plan (END's preconditions under its bindings);
// nullopt when an argument of END is not bound.
std::optional<std::vector<guides::GroundGoal>> ground_goals(const blackboard::Plan& plan);

// The guide for `plan`'s task from its current CWD to its goals (and, for
// an HTN problem, through its initial task network); nullopt when the
// search found no plan within `limits`, or for an HTN problem whose goal
// has variables.
std::optional<PlanGuide> make_plan_guide(const blackboard::Plan& plan,
                                         const guides::ForwardSearchLimits& limits);

}  // namespace ipem::plugins::best_first

#pragma once
// The clobbering test of paper 3.2.2 (an unresolved conflict), shared by the
// knowledge sources that must agree on what a threat is: linearize finds and
// resolves threats, execute refuses to start a step involved in one, and
// extend-range refuses an extension that would create one.
//
// A step A threatens a live range R protecting literal L (producer P,
// consumer C) through its effect E when A can clobber (can_clobber), A is
// neither P nor C (a step's own precondition/effect pairs are no threats),
// A is possibly after P and possibly before C, and E clobbers L
// (literal_clobbers): same predicate and arity, opposite sign, and atoms that
// necessarily codesignate (the paper's narrow definition) or, with
// ThreatCodesignation::kPossible, possibly do (TWEAK's). For a closed-world
// range (L = not p(...), BEGIN supporting it because p(...) is absent from
// the CWD) the clobber is a positive effect p(...).

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "blackboard/codesignation.h"
#include "blackboard/plan.h"
#include "blackboard/plan_changes.h"
#include "plugins/common/literal_match.h"

namespace ipem::plugins::common {

enum class ThreatCodesignation : std::uint8_t { kNecessary, kPossible };

// The agreement (OptionSpec::agreement) of the knowledge-source options
// that choose the reading, which must have one value in a run: execute
// refuses to start a step involved in a conflict as linearize defines it
// (paper 3.3.2, condition (d)). With necessary codesignation in execute and
// possible in linearize, a step could start inside a conflict the plan has
// not resolved yet; the other way round, execute would wait for conflicts
// linearize never fixes. linearize's and execute's `codesignation` options
// declare it, so a host sets them alike (the user's --ks-option for one of
// them sets both; a strategy's settings must agree, and the shipped
// strategies set both).
inline constexpr std::string_view kConflictReadingAgreement = "conflict-reading";

// A step whose effects are still expected and so can clobber: a live
// primitive step that has not timed out. An executing step still predicts
// its effects (paper 3.3); a timed-out one expects nothing more.
inline bool can_clobber(const blackboard::Plan& plan, blackboard::StepId step) {
  return can_produce(plan, step);
}

// Whether `effect` undoes `protected_literal` under `bindings` (see above).
// Takes the bindings apart from the plan so that a knowledge source can ask
// about bindings it is only considering (a copy with other constraints).
bool literal_clobbers(const blackboard::Codesignation& bindings,
                      const blackboard::PlanLiteral& effect,
                      const blackboard::PlanLiteral& protected_literal, ThreatCodesignation mode);

// Whether effect `effect` of `clobberer` threatens live range `range` (the
// unresolved-conflict flaw of linearize). False for bad indices.
bool threatens(const blackboard::Plan& plan, blackboard::StepId clobberer, std::uint32_t effect,
               blackboard::RangeId range, ThreatCodesignation mode);

// Whether some step threatens live range `range`: threatens() for every
// step, but only over the steps that may fall between the producer and the
// consumer (the complement of the producer's predecessors and the consumer's
// successors, a word at a time), with no index to build. Steps in
// `ignoring` (ascending) do not count.
bool range_threatened(const blackboard::Plan& plan, blackboard::RangeId range,
                      ThreatCodesignation mode, std::span<const blackboard::StepId> ignoring = {});

// The lowest-numbered step that threatens live range `range` (as
// range_threatened finds them), if any: the witness a knowledge source can
// keep with its flaw and test alone later (threatens_range), since a threat
// that does not come back with a change only goes.
std::optional<blackboard::StepId> first_threat(const blackboard::Plan& plan,
                                               blackboard::RangeId range, ThreatCodesignation mode,
                                               std::span<const blackboard::StepId> ignoring = {});

// Whether some effect of `step` threatens live range `range`.
bool threatens_range(const blackboard::Plan& plan, blackboard::StepId step,
                     blackboard::RangeId range, ThreatCodesignation mode);

// The arguments a stretch of changes rebound, as a threat test reads them
// (rebound_nodes for possible codesignation, regrouped_nodes for necessary:
// PlanChanges), and which of them may have brought a new threat. Any of them
// may have taken a threat away (a binding added to an open argument). Read
// possibly, only one that is open now may have brought one: two arguments
// bound to constants answer as they did, and PlanChanges names the open
// classes a withdrawal or a separation reaches (a range taken back withdraws
// its bindings, and every node bound to the same objects is rebound); an
// Ivar settled is the exception (it could codesignate with no constant
// before), and then every rebound argument counts. Read necessarily, every
// one counts: a join may make an argument codesignate with one bound to the
// same constant long ago. Shared by the sources whose anchors follow
// threats (linearize, execute, retract-range).
class ReboundArguments {
 public:
  ReboundArguments(const blackboard::Plan& plan, const blackboard::PlanChanges& changes,
                   ThreatCodesignation mode);
  const blackboard::IdSet& nodes() const { return *nodes_; }
  const blackboard::IdSet& steps() const { return *steps_; }
  bool empty() const { return nodes_->empty(); }
  // May take a threat away.
  bool rebound(blackboard::VarId node) const { return nodes_->contains(node); }
  bool rebound(const blackboard::PlanLiteral& literal) const;
  // May bring a new threat.
  bool may_bring(blackboard::VarId node) const {
    return nodes_->contains(node) && (!open_only_ || !plan_->bindings().value(node).has_value());
  }
  bool may_bring(const blackboard::PlanLiteral& literal) const;
  bool step_may_bring(blackboard::StepId step) const;

 private:
  const blackboard::Plan* plan_;
  const blackboard::IdSet* nodes_;
  const blackboard::IdSet* steps_;
  bool open_only_;
};

// Whether `step` takes part in some threat: as the clobberer, or as the
// producer or consumer of the threatened range.
bool involved_in_threat(const blackboard::Plan& plan, blackboard::StepId step,
                        ThreatCodesignation mode);

// The effects that may clobber a literal, by its predicate and sign only:
// for a protected literal p(...) the negative effects of p of every step
// that can clobber, for not p(...) the positive ones. Built in one pass
// over the plan, for knowledge sources that look for the threats on a few
// ranges (their affected_anchors) without scanning every step per range.
class ClobberIndex {
 public:
  explicit ClobberIndex(const blackboard::Plan& plan);
  // (step, effect index) pairs, ascending.
  std::span<const std::pair<blackboard::StepId, std::uint32_t>> candidates(
      const blackboard::PlanLiteral& protected_literal) const;

 private:
  // 2 * predicate + 1 for the effects that clobber a positive literal.
  std::vector<std::vector<std::pair<blackboard::StepId, std::uint32_t>>> by_key_;
};

}  // namespace ipem::plugins::common

#include "plugins/extend_range/extend_range.h"

#include <algorithm>
#include <optional>
#include <sstream>
#include <tuple>

#include "blackboard/plan_names.h"
#include "knowledge_sources/flaw_classes.h"
#include "plugins/common/literal_match.h"
#include "plugins/common/threats.h"

namespace ipem::plugins::extend_range {
namespace {

namespace bb = ipem::blackboard;
using common::ThreatCodesignation;
using knowledge_sources::AnchorSet;
using knowledge_sources::Fix;
using knowledge_sources::Flaw;
using knowledge_sources::KnowledgeSource;
using knowledge_sources::KnowledgeSourceInfo;
using knowledge_sources::OptionValues;
using knowledge_sources::StepRange;

constexpr double kExtendCost = 0;
constexpr double kKeepCost = 0;

// A producer a range could start at instead: BEGIN with a CWD fact (or
// kClosedWorldEffect), or an executing step with one of its effects.
struct Replacement {
  bb::StepId producer = bb::kBeginStep;
  std::uint32_t effect = 0;
  friend auto operator<=>(const Replacement&, const Replacement&) = default;
};

// The executing steps, the only steps other than BEGIN a range from an
// unexecuted step may move to; found once per call.
std::vector<bb::StepId> executing_steps(const bb::Plan& plan) {
  std::vector<bb::StepId> out;
  for (bb::StepId step = 0; step < plan.step_count(); ++step)
    if (plan.alive(step) && plan.kind(step) == bb::StepKind::kPrimitive &&
        plan.state(step) == bb::StepState::kExecuting)
      out.push_back(step);
  return out;
}

// Whether a live step other than `producer` and `consumer` that may come
// after `producer` and before `consumer` possibly clobbers `literal` under
// `bindings`: the conflict a range from `producer` to `consumer` protecting
// `literal` would have.
bool clobbered_between(const bb::Plan& plan, const bb::Codesignation& bindings, bb::StepId producer,
                       bb::StepId consumer, const bb::PlanLiteral& literal) {
  for (bb::StepId step = 0; step < plan.step_count(); ++step) {
    if (step == consumer || step == producer || !common::can_clobber(plan, step) ||
        !plan.possibly_before(step, consumer) ||
        (producer != bb::kBeginStep && !plan.possibly_before(producer, step)))
      continue;
    for (const bb::PlanLiteral& effect : plan.effects(step))
      if (common::literal_clobbers(bindings, effect, literal, ThreatCodesignation::kPossible))
        return true;
  }
  return false;
}

bool any_fact_possibly_matches(const bb::Plan& plan, const bb::Codesignation& bindings,
                               const bb::PlanLiteral& literal) {
  for (bb::CwdFactId f = 0; f < plan.cwd_slot_count(); ++f) {
    if (!plan.cwd_fact_alive(f)) continue;
    const bb::GroundAtom& fact = plan.cwd_fact(f);
    if (fact.predicate == literal.predicate &&
        common::possibly_codesignate_all(bindings, fact.args, literal.args))
      return true;
  }
  return false;
}

// Whether taking `range` away and binding its consumer's literal to
// `target` (a CWD fact's objects, or an executing step's effect) would
// leave the bindings as they are. It would when the target's arguments and
// the consumer's are at the same objects now, the target's held there by
// constraints the range does not own (a fact's objects are constants;
// execute binds a started step's arguments in the step's name), and every
// constraint the range owns is an equality of a consumer argument with the
// producer's that the producer also holds at that object without the range.
// The two sets of constraints then imply each other, and the plan's
// bindings answer for the copy that would have been made and rebuilt.
// `owned`: the range's constraints (Codesignation::posted_by), read once
// for all its candidates.
bool rebinding_changes_nothing(const bb::Plan& plan, bb::RangeId range,
                               std::span<const bb::Codesignation::PostedConstraint> owned,
                               std::span<const bb::VarId> target) {
  const bb::Codesignation& bindings = plan.bindings();
  const bb::PlanLiteral consumed = plan.consumed_literal(range);
  const bb::PlanLiteral produced = plan.produced_literal(range);
  const std::size_t arity = consumed.args.size();
  if (target.size() != arity || produced.args.size() != arity) return false;
  const bb::ConstraintOwner owner = bb::range_owner(range);
  std::vector<bb::ObjectId> objects(arity);
  for (std::size_t i = 0; i < arity; ++i) {
    const std::optional<bb::ObjectId> object = bindings.value(target[i]);
    if (!object || bindings.value(consumed.args[i]) != object ||
        !bindings.held_at(target[i], *object, owner))
      return false;
    objects[i] = *object;
  }
  for (const bb::Codesignation::PostedConstraint& constraint : owned) {
    if (!constraint.equal) return false;
    bool held = false;
    for (std::size_t i = 0; i < arity && !held; ++i) {
      const bb::VarId mine = consumed.args[i], theirs = produced.args[i];
      if ((constraint.a == mine && constraint.b == theirs) ||
          (constraint.a == theirs && constraint.b == mine))
        held = bindings.held_at(theirs, objects[i], owner);
    }
    if (!held) return false;
  }
  return true;
}

class ExtendRange final : public KnowledgeSource {
 public:
  explicit ExtendRange(const OptionValues& options)
      : info_(extend_range_info()),
        serendipitous_(options.get_bool("serendipitous")),
        executing_producers_(options.get_bool("executing-producers")) {}

  const KnowledgeSourceInfo& info() const override { return info_; }

  void detect(const bb::Plan& plan, StepRange steps, std::vector<Flaw>& out) const override {
    const auto last = std::min<bb::StepId>(steps.last, static_cast<bb::StepId>(plan.step_count()));
    std::optional<bb::Codesignation> scratch;  // copied only if some range is a candidate
    std::optional<std::vector<bb::StepId>> executing;
    for (bb::StepId consumer = steps.first; consumer < last; ++consumer) {
      if (!plan.alive(consumer)) continue;
      for (bb::RangeId r : plan.ranges_consumed_by(consumer)) {
        if (!candidate(plan, r)) continue;
        if (!executing) executing = executing_steps(plan);
        if (!replacements(plan, r, *executing, scratch).empty())
          out.push_back(Flaw{0, {consumer, plan.range(r).precondition, r, 0}});
      }
    }
  }

  // A flaw needs a candidate range (its producer executed; or a fact of its
  // predicate the world added since it was made, or an executing step that
  // started since it was made or kept): only their
  // consumers can have one now, only the cached ones can have lost theirs.
  // Candidates are few (ranges from executed steps), so these are detected
  // again after any trigger.
  void affected_anchors(const bb::Plan& plan, const bb::PlanChanges& /*changes*/,
                        std::span<const Flaw> cached, AnchorSet& anchors) const override {
    for (const Flaw& flaw : cached) anchors.add(flaw.key[0]);
    // The newest live CWD slot of each predicate, for the serendipitous case.
    std::vector<std::optional<bb::CwdFactId>> newest(plan.domain().predicates.size());
    if (serendipitous_)
      for (bb::CwdFactId f = 0; f < plan.cwd_slot_count(); ++f)
        if (plan.cwd_fact_alive(f) && plan.cwd_fact(f).predicate < newest.size())
          newest[plan.cwd_fact(f).predicate] = f;
    // The latest start of an executing step, for extensions to one: a range
    // made (or kept) after it has no executing step as news.
    std::size_t latest_start = 0;
    if (executing_producers_)
      for (const bb::StepId step : executing_steps(plan))
        latest_start = std::max(latest_start, plan.step_started_at(step));
    for (bb::RangeId r = 0; r < plan.range_count(); ++r) {
      if (!candidate(plan, r)) continue;
      if (plan.state(plan.range(r).producer) == bb::StepState::kUnexecuted) {
        const bb::PlanLiteral literal = plan.consumed_literal(r);
        const bool fact_news = literal.positive && literal.predicate < newest.size() &&
                               newest[literal.predicate] &&
                               *newest[literal.predicate] >= plan.cwd_horizon(r);
        const bool step_news = latest_start > plan.range_news_after(r);
        if (!fact_news && !step_news) continue;  // replacements() has nothing for it
      }
      anchors.add(plan.range(r).consumer);
    }
  }

  std::vector<Fix> fixes(const bb::Plan& plan, const Flaw& flaw) const override {
    if (!matches(plan, flaw)) return {};
    std::optional<bb::Codesignation> scratch;
    const bb::RangeId range = flaw.key[2];
    std::vector<Fix> out;
    for (const Replacement& r : replacements(plan, range, executing_steps(plan), scratch))
      out.push_back(Fix{kExtend, {r.producer, r.effect}, true, kExtendCost});
    if (!out.empty() && declinable(plan, range))
      out.push_back(Fix{kKeep, {range}, true, kKeepCost});
    return out;
  }

  bool apply(bb::Plan& plan, const Flaw& flaw, const Fix& fix) const override {
    if (!matches(plan, flaw)) return false;
    const bb::RangeId range = flaw.key[2];
    std::optional<bb::Codesignation> scratch;
    const std::vector<Replacement> offered =
        replacements(plan, range, executing_steps(plan), scratch);
    if (offered.empty()) return false;  // the flaw is gone
    if (fix.kind == kKeep)
      return fix.data[0] == range && declinable(plan, range) && plan.keep_range(range);
    const Replacement chosen{fix.data[0], fix.data[1]};
    if (fix.kind != kExtend || !std::binary_search(offered.begin(), offered.end(), chosen))
      return false;
    const bb::StepId consumer = flaw.key[0];
    const std::uint32_t precondition = flaw.key[1];
    const bb::PlanLiteral literal = plan.preconditions(consumer)[precondition];
    if (!plan.remove_range(range)) return false;
    std::optional<bb::RangeId> extended;
    if (chosen.producer == bb::kBeginStep && chosen.effect == bb::kClosedWorldEffect) {
      if (any_fact_possibly_matches(plan, plan.bindings(), literal)) return false;
      extended = plan.add_closed_world_range(consumer, precondition);
    } else {
      extended = plan.add_range(chosen.producer, chosen.effect, consumer, precondition);
    }
    return extended &&
           !clobbered_between(plan, plan.bindings(), chosen.producer, consumer, literal);
  }

  std::string describe(const bb::Plan& plan, const Flaw& flaw) const override {
    const bb::RangeId range = flaw.key[2];
    std::ostringstream out;
    out << "unextended range r" << range;
    if (range < plan.range_count() && flaw.key[0] < plan.step_count()) {
      const bb::PlanNamer names(plan);
      out << " " << names.literal(plan.consumed_literal(range)) << " from "
          << names.labelled_step(plan.range(range).producer) << " to "
          << names.labelled_step(flaw.key[0]) << " could start ";
      std::vector<bb::StepId> producers;
      if (matches(plan, flaw)) {
        std::optional<bb::Codesignation> scratch;
        for (const Replacement& r : replacements(plan, range, executing_steps(plan), scratch))
          if (std::find(producers.begin(), producers.end(), r.producer) == producers.end())
            producers.push_back(r.producer);
      }
      if (producers.empty()) out << "earlier";
      for (std::size_t i = 0; i < producers.size(); ++i)
        out << (i == 0 ? "at " : " or at ")
            << (producers[i] == bb::kBeginStep ? std::string("BEGIN")
                                               : names.labelled_step(producers[i]));
    }
    return out.str();
  }

 private:
  // A live range from a primitive producer whose case is switched on.
  bool candidate(const bb::Plan& plan, bb::RangeId range) const {
    if (!plan.range_alive(range)) return false;
    const bb::StepId producer = plan.range(range).producer;
    if (!plan.alive(producer) || plan.kind(producer) != bb::StepKind::kPrimitive) return false;
    return plan.state(producer) != bb::StepState::kUnexecuted || serendipitous_ ||
           executing_producers_;
  }

  // The flaw's range still qualifies and still is what the key says.
  bool matches(const bb::Plan& plan, const Flaw& flaw) const {
    const bb::RangeId range = flaw.key[2];
    return candidate(plan, range) && plan.range(range).consumer == flaw.key[0] &&
           plan.range(range).precondition == flaw.key[1];
  }

  // Only the extension of a range from an unexecuted step is a choice the
  // search may decline; one from an executed step keeps what it achieved.
  static bool declinable(const bb::Plan& plan, bb::RangeId range) {
    return plan.state(plan.range(range).producer) == bb::StepState::kUnexecuted;
  }

  // The producers `range` could start at instead, ascending. `executing` is
  // executing_steps(plan); `scratch` a copy of the plan's bindings, made on
  // first need and left as it was found.
  std::vector<Replacement> replacements(const bb::Plan& plan, bb::RangeId range,
                                        const std::vector<bb::StepId>& executing,
                                        std::optional<bb::Codesignation>& scratch) const {
    const bb::StepId consumer = plan.range(range).consumer;
    const bb::PlanLiteral literal = plan.consumed_literal(range);
    const bool executed = plan.state(plan.range(range).producer) != bb::StepState::kUnexecuted;
    // From an unexecuted producer, only news counts (Plan::range_news_after):
    // an alternative that was there when the range was made was passed over
    // by the planner (BEGIN's fact may be clobbered before the consumer), and
    // one the search declined (keep) stays declined; offering them again
    // would let the search undo and redo its choice without end.
    const std::size_t news_after = plan.range_news_after(range);
    std::vector<Replacement> candidates;
    // For a producer that has started, the fact must be the effect it
    // predicted (an argument it left open, such as an Ivar it answers,
    // matches anything), not any fact that would fit the consumer once the
    // range is gone: the extension is to what the execution achieved.
    const bb::PlanLiteral predicted = plan.produced_literal(range);
    const auto predicted_by_producer = [&](bb::CwdFactId f) {
      if (!executed) return true;
      const std::vector<bb::ObjectId>& objects = plan.cwd_fact(f).args;
      for (std::size_t i = 0; i < objects.size() && i < predicted.args.size(); ++i) {
        const std::optional<bb::ObjectId> value = plan.bindings().value(predicted.args[i]);
        if (value && *value != objects[i]) return false;
      }
      return true;
    };
    if (literal.positive && (executed || serendipitous_)) {
      // Slots below the range's CWD horizon were added before it was made.
      for (bb::CwdFactId f = executed ? 0 : plan.cwd_horizon(range); f < plan.cwd_slot_count(); ++f)
        if (plan.cwd_fact_alive(f) && plan.cwd_fact(f).predicate == literal.predicate &&
            plan.cwd_fact(f).args.size() == literal.args.size() &&
            (executed ? predicted_by_producer(f) : plan.cwd_fact_added_at(f) > news_after))
          candidates.push_back({bb::kBeginStep, f});
    }
    if (!executed && executing_producers_) {
      for (bb::StepId step : executing) {
        if (step == consumer || plan.step_started_at(step) <= news_after ||
            !plan.necessarily_before(step, consumer))
          continue;
        const std::span<const bb::PlanLiteral> effects = plan.effects(step);
        // The effect must possibly be L as the plan binds it now: one that
        // fits only once R's bindings are withdrawn would re-bind C behind
        // the planner's back, to whatever the executing step happens to
        // produce. (This also spares most ranges the withdrawal below,
        // which rebuilds the copy's classes.)
        for (std::uint32_t e = 0; e < effects.size(); ++e)
          if (effects[e].predicate == literal.predicate &&
              effects[e].positive == literal.positive &&
              effects[e].args.size() == literal.args.size() &&
              common::possibly_codesignate_all(plan.bindings(), effects[e].args, literal.args))
            candidates.push_back({step, e});
      }
    }
    const bool closed_world = executed && !literal.positive;
    if (candidates.empty() && !closed_world) return {};
    // Withdrawing R's bindings only loosens the classes: what is possible
    // now stays possible, so these rule the closed world out cheaply.
    const bool closed_world_open =
        closed_world && !any_fact_possibly_matches(plan, plan.bindings(), literal) &&
        !clobbered_between(plan, plan.bindings(), bb::kBeginStep, consumer, literal);
    if (candidates.empty() && !closed_world_open) return {};

    std::vector<Replacement> out;
    // Where the new producer and the old one hold the objects by their own
    // bindings, the withdrawal and rebinding would change nothing: answered
    // on the plan's bindings, without the copy.
    std::vector<Replacement> rest;
    std::vector<bb::VarId> target;
    const std::vector<bb::Codesignation::PostedConstraint> owned =
        plan.bindings().posted_by(bb::range_owner(range));
    for (const Replacement& candidate : candidates) {
      target.clear();
      if (candidate.producer == bb::kBeginStep) {
        for (const bb::ObjectId object : plan.cwd_fact(candidate.effect).args)
          target.push_back(object);  // an object's own node
      } else {
        const std::span<const bb::VarId> args =
            plan.effects(candidate.producer)[candidate.effect].args;
        target.assign(args.begin(), args.end());
      }
      if (rebinding_changes_nothing(plan, range, owned, target)) {
        if (!clobbered_between(plan, plan.bindings(), candidate.producer, consumer, literal))
          out.push_back(candidate);
      } else {
        rest.push_back(candidate);
      }
    }
    if (rest.empty() && !closed_world_open) {
      std::sort(out.begin(), out.end());
      return out;
    }
    if (!scratch) scratch.emplace(plan.bindings());
    const std::size_t before_withdrawal = scratch->mark();
    scratch->withdraw(bb::range_owner(range));
    for (const Replacement& candidate : rest) {
      const std::size_t before_binding = scratch->mark();
      bool bound = true;
      for (std::size_t i = 0; bound && i < literal.args.size(); ++i)
        bound = scratch->codesignate(
            literal.args[i], candidate.producer == bb::kBeginStep
                                 ? plan.cwd_fact(candidate.effect).args[i]
                                 : plan.effects(candidate.producer)[candidate.effect].args[i]);
      if (bound && !clobbered_between(plan, *scratch, candidate.producer, consumer, literal))
        out.push_back(candidate);
      scratch->undo_to(before_binding);
    }
    if (closed_world_open && !any_fact_possibly_matches(plan, *scratch, literal) &&
        !clobbered_between(plan, *scratch, bb::kBeginStep, consumer, literal))
      out.push_back({bb::kBeginStep, bb::kClosedWorldEffect});
    scratch->undo_to(before_withdrawal);
    std::sort(out.begin(), out.end());
    return out;
  }

  KnowledgeSourceInfo info_;
  bool serendipitous_;
  bool executing_producers_;
};

}  // namespace

KnowledgeSourceInfo extend_range_info() {
  using bb::EventKind;
  return KnowledgeSourceInfo{
      "extend-range",
      "1.0",
      "Finds the protection ranges that could start earlier (paper 3.3.4): at BEGIN, when a CWD "
      "fact matches the consumer's precondition once the range's own bindings are withdrawn "
      "(or, for a negative precondition, the closed world), or at an executing step that "
      "produces it, with no step in between that could clobber it. The fix replaces the range. "
      "On by default for ranges from executed steps, whose effect has appeared in the world, "
      "and for ranges from unexecuted steps to an executing step that started after the range "
      "was made; from unexecuted steps to the world (serendipity) only on request, and only to "
      "facts the world added after the range was made. The extension of a range from an "
      "unexecuted step may be declined (keep), and is not offered again for the same "
      "alternatives.",
      std::string(knowledge_sources::kUnextendedRange),
      EventKind::kStepAdded | EventKind::kStepRemoved | EventKind::kOrderAdded |
          EventKind::kOrderRemoved | EventKind::kBindingAdded | EventKind::kSeparationAdded |
          EventKind::kBindingsWithdrawn | EventKind::kRangeAdded | EventKind::kRangeRemoved |
          EventKind::kCwdFactAdded | EventKind::kCwdFactRemoved | EventKind::kStepStateChanged |
          EventKind::kStepExpanded | EventKind::kRangeKept |
          // An Ivar may be bound to the fact's object once it is settled.
          EventKind::kIvarSettled,
      {knowledge_sources::bool_option(
           "serendipitous", false,
           "Also extend ranges produced by unexecuted steps when the world has since added what "
           "they would produce (the paper's serendipitous case: longer ranges interact more). "
           "Positive preconditions only; facts already in the world when the range was made do "
           "not count."),
       knowledge_sources::bool_option(
           "executing-producers", true,
           "Also extend ranges produced by unexecuted steps to an executing step earlier in the "
           "plan that produces the same proposition and started after the range was made (paper "
           "3.3.4: a producer before the range's own).")},
      {"extend", "keep"},
      /*may_report_dead_ends=*/false,
      /*fixes_may_keep_flaw=*/false,
      knowledge_sources::DetectionScope::kAnchors};
}

knowledge_sources::KnowledgeSourceFactory extend_range_factory() {
  return [](const OptionValues& options) { return std::make_unique<ExtendRange>(options); };
}

}  // namespace ipem::plugins::extend_range

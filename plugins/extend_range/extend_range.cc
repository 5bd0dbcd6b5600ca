#include "plugins/extend_range/extend_range.h"

#include <optional>
#include <sstream>

#include "blackboard/plan_names.h"
#include "plugins/common/flaw_classes.h"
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

// Whether a live step that may come before `consumer` possibly clobbers
// `literal` under `bindings`: the conflict a range from BEGIN to `consumer`
// protecting `literal` would have.
bool clobbered_before(const bb::Plan& plan, const bb::Codesignation& bindings, bb::StepId consumer,
                      const bb::PlanLiteral& literal) {
  for (bb::StepId step = 0; step < plan.step_count(); ++step) {
    if (step == consumer || !common::can_clobber(plan, step) ||
        !plan.possibly_before(step, consumer))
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

class ExtendRange final : public KnowledgeSource {
 public:
  explicit ExtendRange(const OptionValues& options)
      : info_(extend_range_info()), serendipitous_(options.get_bool("serendipitous")) {}

  const KnowledgeSourceInfo& info() const override { return info_; }

  void detect(const bb::Plan& plan, StepRange steps, std::vector<Flaw>& out) const override {
    const auto last = std::min<bb::StepId>(steps.last, static_cast<bb::StepId>(plan.step_count()));
    std::optional<bb::Codesignation> scratch;  // copied only if some range is a candidate
    for (bb::StepId consumer = steps.first; consumer < last; ++consumer) {
      if (!plan.alive(consumer)) continue;
      for (bb::RangeId r : plan.ranges_consumed_by(consumer))
        if (candidate(plan, r) && !replacements(plan, r, scratch).empty())
          out.push_back(Flaw{0, {consumer, plan.range(r).precondition, r, 0}});
    }
  }

  // A flaw needs a candidate range (its producer executed, or, serendipity,
  // a fact of its predicate the world added since it was made): only their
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
    for (bb::RangeId r = 0; r < plan.range_count(); ++r) {
      if (!candidate(plan, r)) continue;
      if (plan.state(plan.range(r).producer) == bb::StepState::kUnexecuted) {
        const bb::PlanLiteral literal = plan.consumed_literal(r);
        if (!literal.positive || literal.predicate >= newest.size() || !newest[literal.predicate] ||
            *newest[literal.predicate] < plan.cwd_horizon(r))
          continue;  // replacements() has nothing for it
      }
      anchors.add(plan.range(r).consumer);
    }
  }

  std::vector<Fix> fixes(const bb::Plan& plan, const Flaw& flaw) const override {
    if (!matches(plan, flaw)) return {};
    std::optional<bb::Codesignation> scratch;
    std::vector<Fix> out;
    for (std::uint32_t fact : replacements(plan, flaw.key[2], scratch))
      out.push_back(Fix{kExtend, {bb::kBeginStep, fact}, true, kExtendCost});
    return out;
  }

  bool apply(bb::Plan& plan, const Flaw& flaw, const Fix& fix) const override {
    if (fix.kind != kExtend || fix.data[0] != bb::kBeginStep || !matches(plan, flaw)) return false;
    const bb::StepId consumer = flaw.key[0];
    const std::uint32_t precondition = flaw.key[1];
    const bb::PlanLiteral literal = plan.preconditions(consumer)[precondition];
    const std::uint32_t fact = fix.data[1];
    std::optional<bb::RangeId> extended;
    if (literal.positive) {
      if (fact == bb::kClosedWorldEffect || !plan.cwd_fact_alive(fact) ||
          plan.cwd_fact(fact).predicate != literal.predicate || !plan.remove_range(flaw.key[2]))
        return false;
      extended = plan.add_range(bb::kBeginStep, fact, consumer, precondition);
    } else {
      if (fact != bb::kClosedWorldEffect || !plan.remove_range(flaw.key[2]) ||
          any_fact_possibly_matches(plan, plan.bindings(), literal))
        return false;
      extended = plan.add_closed_world_range(consumer, precondition);
    }
    return extended && !clobbered_before(plan, plan.bindings(), consumer, literal);
  }

  std::string describe(const bb::Plan& plan, const Flaw& flaw) const override {
    const bb::RangeId range = flaw.key[2];
    std::ostringstream out;
    out << "unextended range r" << range;
    if (range < plan.range_count() && flaw.key[0] < plan.step_count()) {
      const bb::PlanNamer names(plan);
      out << " " << names.literal(plan.consumed_literal(range)) << " from "
          << names.labelled_step(plan.range(range).producer) << " to "
          << names.labelled_step(flaw.key[0]) << " could start at BEGIN";
    }
    return out.str();
  }

 private:
  // A live range from a primitive producer whose case is switched on.
  bool candidate(const bb::Plan& plan, bb::RangeId range) const {
    if (!plan.range_alive(range)) return false;
    const bb::StepId producer = plan.range(range).producer;
    if (!plan.alive(producer) || plan.kind(producer) != bb::StepKind::kPrimitive) return false;
    return plan.state(producer) != bb::StepState::kUnexecuted || serendipitous_;
  }

  // The flaw's range still qualifies and still is what the key says.
  bool matches(const bb::Plan& plan, const Flaw& flaw) const {
    const bb::RangeId range = flaw.key[2];
    return candidate(plan, range) && plan.range(range).consumer == flaw.key[0] &&
           plan.range(range).precondition == flaw.key[1];
  }

  // The CWD facts (or kClosedWorldEffect) a range from BEGIN could replace
  // `range` with, ascending. `scratch` is a copy of the plan's bindings,
  // made on first need and left as it was found.
  std::vector<std::uint32_t> replacements(const bb::Plan& plan, bb::RangeId range,
                                          std::optional<bb::Codesignation>& scratch) const {
    const bb::StepId consumer = plan.range(range).consumer;
    const bb::PlanLiteral literal = plan.consumed_literal(range);
    // The serendipitous case looks only at facts the world added after the
    // range was made: a range made while the fact was already there was
    // the planner's choice (BEGIN's fact may be clobbered before the
    // consumer), and extending it would undo that choice over and over.
    const bool serendipity = plan.state(plan.range(range).producer) == bb::StepState::kUnexecuted;
    if (serendipity && !literal.positive) return {};
    std::vector<bb::CwdFactId> facts;
    for (bb::CwdFactId f = serendipity ? plan.cwd_horizon(range) : 0; f < plan.cwd_slot_count();
         ++f)
      if (plan.cwd_fact_alive(f) && plan.cwd_fact(f).predicate == literal.predicate &&
          plan.cwd_fact(f).args.size() == literal.args.size())
        facts.push_back(f);
    // Withdrawing R's bindings only loosens the classes: what is possible
    // now stays possible, so these rule a negative literal out cheaply.
    if (literal.positive ? facts.empty()
                         : any_fact_possibly_matches(plan, plan.bindings(), literal) ||
                               clobbered_before(plan, plan.bindings(), consumer, literal))
      return {};

    if (!scratch) scratch.emplace(plan.bindings());
    const std::size_t before_withdrawal = scratch->mark();
    scratch->withdraw(bb::range_owner(range));
    std::vector<std::uint32_t> out;
    if (literal.positive) {
      for (bb::CwdFactId f : facts) {
        const std::size_t before_binding = scratch->mark();
        const std::vector<bb::ObjectId>& objects = plan.cwd_fact(f).args;
        bool bound = true;
        for (std::size_t i = 0; bound && i < objects.size(); ++i)
          bound = scratch->codesignate(literal.args[i], objects[i]);
        if (bound && !clobbered_before(plan, *scratch, consumer, literal)) out.push_back(f);
        scratch->undo_to(before_binding);
      }
    } else if (!any_fact_possibly_matches(plan, *scratch, literal) &&
               !clobbered_before(plan, *scratch, consumer, literal)) {
      out.push_back(bb::kClosedWorldEffect);
    }
    scratch->undo_to(before_withdrawal);
    return out;
  }

  KnowledgeSourceInfo info_;
  bool serendipitous_;
};

}  // namespace

KnowledgeSourceInfo extend_range_info() {
  using bb::EventKind;
  return KnowledgeSourceInfo{
      "extend-range",
      "1.0",
      "Finds the protection ranges whose consumer the current world description could support "
      "directly (paper 3.3.4): a CWD fact that matches the consumer's precondition once the "
      "range's own bindings are withdrawn (or, for a negative precondition, the closed world), "
      "with no step before the consumer that could clobber it. The fix replaces the range by "
      "one from BEGIN. On by default for ranges from executed steps, whose effect has appeared "
      "in the world; for ranges from unexecuted steps (serendipity) only on request, and only to "
      "facts the world added after the range was made.",
      std::string(common::kUnextendedRange),
      EventKind::kStepAdded | EventKind::kStepRemoved | EventKind::kOrderAdded |
          EventKind::kOrderRemoved | EventKind::kBindingAdded | EventKind::kSeparationAdded |
          EventKind::kBindingsWithdrawn | EventKind::kRangeAdded | EventKind::kRangeRemoved |
          EventKind::kCwdFactAdded | EventKind::kCwdFactRemoved | EventKind::kStepStateChanged |
          EventKind::kStepExpanded |
          // An Ivar may be bound to the fact's object once it is settled.
          EventKind::kIvarSettled,
      {knowledge_sources::bool_option(
          "serendipitous", false,
          "Also extend ranges produced by unexecuted steps when the world has since added what "
          "they would produce (the paper's serendipitous case: longer ranges interact more). "
          "Positive preconditions only; facts already in the world when the range was made do "
          "not count.")},
      {"extend"},
      /*may_report_dead_ends=*/false,
      /*fixes_may_keep_flaw=*/false,
      knowledge_sources::DetectionScope::kAnchors};
}

knowledge_sources::KnowledgeSourceFactory extend_range_factory() {
  return [](const OptionValues& options) { return std::make_unique<ExtendRange>(options); };
}

}  // namespace ipem::plugins::extend_range

#include "plugins/retract_range/retract_range.h"

#include <algorithm>
#include <sstream>
#include <utility>

#include "blackboard/plan_names.h"
#include "knowledge_sources/flaw_classes.h"
#include "plugins/common/literal_match.h"
#include "plugins/common/threats.h"

namespace ipem::plugins::retract_range {
namespace {

namespace bb = ipem::blackboard;
using knowledge_sources::AnchorSet;
using knowledge_sources::Fix;
using knowledge_sources::Flaw;
using knowledge_sources::KnowledgeSource;
using knowledge_sources::KnowledgeSourceInfo;
using knowledge_sources::OptionValues;
using knowledge_sources::StepRange;

constexpr double kKeepCost = 0;
constexpr double kRetractCost = 1;
constexpr double kRelinkCost = 1;

// Whether unexecuted primitive `step` has a precondition no live range
// supports.
bool lost_support(const bb::Plan& plan, bb::StepId step) {
  if (step == bb::kBeginStep || !plan.alive(step) || plan.kind(step) != bb::StepKind::kPrimitive ||
      plan.state(step) != bb::StepState::kUnexecuted)
    return false;
  const std::size_t preconditions = plan.preconditions(step).size();
  std::size_t supported = 0;
  // A precondition has at most one live range (reduce supports it once).
  for (const bb::RangeId r : plan.ranges_consumed_by(step)) supported += plan.range_alive(r);
  return supported < preconditions;
}

class RetractRange final : public KnowledgeSource {
 public:
  explicit RetractRange(const OptionValues& options)
      : info_(retract_range_info()),
        mode_(options.get_string("codesignation") == "possible"
                  ? common::ThreatCodesignation::kPossible
                  : common::ThreatCodesignation::kNecessary) {}

  const KnowledgeSourceInfo& info() const override { return info_; }

  void detect(const bb::Plan& plan, StepRange steps, std::vector<Flaw>& out) const override {
    // Nothing is contested in a plan the world has not changed since its
    // ranges were made: the usual case, answered without looking further.
    if (plan.world_epoch() == 0) return;
    const auto last = std::min<bb::StepId>(steps.last, static_cast<bb::StepId>(plan.step_count()));
    for (bb::StepId consumer = steps.first; consumer < last; ++consumer) {
      if (!plan.alive(consumer) || plan.state(consumer) != bb::StepState::kUnexecuted) continue;
      for (const bb::RangeId r : plan.ranges_consumed_by(consumer)) {
        if (!candidate(plan, r)) continue;
        if (const std::optional<Dispute> dispute = contested(plan, r))
          out.push_back(Flaw{0, {consumer, dispute->evidence, r, dispute->reason}});
      }
    }
  }

  // Where a flaw can have come or gone. The world's own change (a CWD fact,
  // an Ivar, a time-out) makes every range of the plan one made before it:
  // the whole plan is looked at again, once per observation. Otherwise a
  // range already made before the change becomes contested only by a new
  // threat or by its producer losing support:
  // - a threat from a step that may clobber it now and did not: a step
  //   added or expanded, one that lost an order (it may fall inside more
  //   ranges; and the ranges it produces or consumes may hold more steps),
  //   one whose arguments may codesignate with more (bindings withdrawn, or
  //   joined when threats are read necessarily), and the ranges whose own
  //   literal was so rebound;
  // - a producer losing support: a range it consumed was removed.
  // Each such range is tested alone, and its consumer is named only when
  // the answer is not the kept flaw. An order added, or (read possibly) a
  // binding or separation added, only takes threats away, and a state
  // change only takes a consumer or a producer out of the question: a kept
  // flaw goes then only if its own evidence went (stands), and only then is
  // its consumer named.
  void affected_anchors(const bb::Plan& plan, const bb::PlanChanges& changes,
                        std::span<const Flaw> cached, AnchorSet& anchors) const override {
    if (plan.world_epoch() == 0) {
      for (const Flaw& flaw : cached) anchors.add(flaw.key[0]);
      return;
    }
    // A kept flaw whose evidence still holds is the flaw a detection would
    // report again: without a change below that brings a threat (and then
    // its consumer is looked at whole), threats only go, so a witness that
    // still threatens is still the lowest. Repair keeps a dozen contested
    // ranges over as many cycles (a truck's loads after a detour, relinked
    // one by one), and each of their consumers was looked at whole every
    // cycle.
    for (const Flaw& flaw : cached)
      if (!stands(plan, flaw)) anchors.add(flaw.key[0]);
    const std::span<const bb::Event> events = changes.events();
    if (std::any_of(events.begin(), events.end(), bb::is_world_event)) {
      anchors.add_whole_plan();
      return;
    }
    // The ranges whose dispute may have come or changed, each tested alone:
    // its consumer is looked at whole (END's twenty goals, a load's two
    // ranges) only when the answer differs from the kept flaw.
    std::vector<bb::RangeId> maybe;
    const auto add_ranges = [&](std::span<const bb::RangeId> ranges) {
      for (const bb::RangeId r : ranges)
        if (plan.range_alive(r)) maybe.push_back(r);
    };
    for (const bb::RangeId removed : changes.removed_ranges())
      add_ranges(plan.ranges_produced_by(plan.range(removed).consumer));
    for (const bb::StepId step : changes.unordered_steps().ids()) {
      add_ranges(plan.ranges_produced_by(step));
      add_ranges(plan.ranges_consumed_by(step));
    }
    add_threatened_ranges(plan, changes, maybe);

    std::sort(maybe.begin(), maybe.end());
    maybe.erase(std::unique(maybe.begin(), maybe.end()), maybe.end());
    std::vector<std::pair<bb::RangeId, std::size_t>> kept;  // (range, index in cached)
    for (std::size_t i = 0; i < cached.size(); ++i) kept.emplace_back(cached[i].key[2], i);
    std::sort(kept.begin(), kept.end());
    for (const bb::RangeId r : maybe) {
      // Not contested now; a kept flaw on it failed stands() above.
      if (!candidate(plan, r)) continue;
      const bb::StepId consumer = plan.range(r).consumer;
      if (plan.state(consumer) != bb::StepState::kUnexecuted) continue;
      const auto it = std::lower_bound(kept.begin(), kept.end(), std::pair{r, std::size_t{0}});
      const Flaw* before = it != kept.end() && it->first == r ? &cached[it->second] : nullptr;
      const std::optional<Dispute> now = contested(plan, r);
      const bool same = now ? before != nullptr && before->key[0] == consumer &&
                                  before->key[1] == now->evidence && before->key[3] == now->reason
                            : before == nullptr;
      if (!same) anchors.add(consumer);
    }
  }

  // The ranges a step may now threaten that it may not have before: a step
  // added or expanded, one that lost an order, one whose arguments may
  // codesignate with more; and the ranges whose own literal was so rebound.
  void add_threatened_ranges(const bb::Plan& plan, const bb::PlanChanges& changes,
                             std::vector<bb::RangeId>& out) const {
    using bb::EventKind;
    bb::EventMask rebinding = bb::event_mask(EventKind::kBindingsWithdrawn);
    if (mode_ == common::ThreatCodesignation::kNecessary)
      rebinding |= bb::event_mask(EventKind::kBindingAdded);
    const bool rebound = (changes.kinds() & rebinding) != 0;
    // Only the arguments that may bring a threat (common::ReboundArguments;
    // an Ivar settled is the world's change, and the whole plan was looked
    // at).
    const common::ReboundArguments bound(plan, changes, mode_);
    std::vector<bb::StepId> clobberers;
    const auto add_clobberers = [&](const bb::IdSet& steps, bool rebound_only) {
      for (const bb::StepId step : steps.ids())
        if (step < plan.step_count() && common::can_clobber(plan, step) &&
            (!rebound_only || bound.step_may_bring(step)))
          clobberers.push_back(step);
    };
    add_clobberers(changes.changed_steps(), false);
    add_clobberers(changes.unordered_steps(), false);
    if (rebound) add_clobberers(bound.steps(), true);
    std::sort(clobberers.begin(), clobberers.end());
    clobberers.erase(std::unique(clobberers.begin(), clobberers.end()), clobberers.end());
    if (clobberers.empty() && !(rebound && !bound.empty())) return;

    for (bb::RangeId r = 0; r < plan.range_count(); ++r) {
      if (!candidate(plan, r)) continue;
      const bb::StepId consumer = plan.range(r).consumer;
      if (plan.state(consumer) != bb::StepState::kUnexecuted) continue;
      if ((rebound && bound.may_bring(plan.consumed_literal(r))) ||
          std::any_of(clobberers.begin(), clobberers.end(), [&](bb::StepId step) {
            return common::threatens_range(plan, step, r, mode_);
          }))
        out.push_back(r);
    }
  }

  std::vector<Fix> fixes(const bb::Plan& plan, const Flaw& flaw) const override {
    const bb::RangeId range = flaw.key[2];
    if (!still_contested(plan, flaw)) return {};
    std::vector<Fix> out = {Fix{kKeep, {range}, true, kKeepCost},
                            Fix{kRetract, {range}, true, kRetractCost}};
    const bb::Range& protection = plan.range(range);
    const bb::PlanLiteral needed = plan.consumed_literal(range);
    for (const bb::StepId producer : plan.live_steps())
      if (relinkable(plan, protection, producer)) {
        const std::span<const bb::PlanLiteral> effects = plan.effects(producer);
        for (std::uint32_t e = 0; e < effects.size(); ++e)
          if (may_support(plan, effects[e], needed))
            out.push_back(Fix{kRelink, {range, producer, e}, true, kRelinkCost});
      }
    return out;
  }

  bool apply(bb::Plan& plan, const Flaw& flaw, const Fix& fix) const override {
    if (!still_contested(plan, flaw) || fix.data[0] != flaw.key[2]) return false;
    const bb::RangeId range = flaw.key[2];
    const bb::Range protection = plan.range(range);
    const bool closed_world = plan.closed_world(range);
    if (fix.kind == kRelink) {
      const bb::StepId producer = fix.data[1];
      const std::uint32_t effect = fix.data[2];
      if (!relinkable(plan, protection, producer) || effect >= plan.effects(producer).size() ||
          !may_support(plan, plan.effects(producer)[effect], plan.consumed_literal(range)))
        return false;
      return plan.remove_range(range) &&
             (plan.necessarily_before(producer, protection.consumer) ||
              plan.add_order(producer, protection.consumer)) &&
             plan.add_range(producer, effect, protection.consumer, protection.precondition)
                 .has_value();
    }
    if (!plan.remove_range(range)) return false;
    if (fix.kind == kRetract) return true;
    if (fix.kind != kKeep) return false;
    // The same range again, made now: same ends, same literal, same
    // bindings, but of the new world.
    if (closed_world)
      return plan.add_closed_world_range(protection.consumer, protection.precondition).has_value();
    return plan
        .add_range(protection.producer, protection.effect, protection.consumer,
                   protection.precondition)
        .has_value();
  }

  std::string describe(const bb::Plan& plan, const Flaw& flaw) const override {
    const bb::RangeId range = flaw.key[2];
    std::ostringstream out;
    out << "contested range r" << range;
    if (range < plan.range_count()) {
      const bb::PlanNamer names(plan);
      const bb::Range& protection = plan.range(range);
      out << " " << names.literal(plan.consumed_literal(range)) << " from s" << protection.producer
          << " to s" << protection.consumer;
    }
    if (flaw.key[3] == kThreatened)
      out << ", made before the world changed, now threatened by s" << flaw.key[1];
    else
      out << ", made before the world changed, its producer has lost its own support";
    return out.str();
  }

 private:
  // A step the relink fix may take as the range's new producer.
  static bool relinkable(const bb::Plan& plan, const bb::Range& protection, bb::StepId producer) {
    return producer != bb::kBeginStep && producer != protection.producer &&
           producer != protection.consumer && producer < plan.step_count() &&
           common::can_produce(plan, producer) &&
           plan.possibly_before(producer, protection.consumer);
  }
  static bool may_support(const bb::Plan& plan, const bb::PlanLiteral& effect,
                          const bb::PlanLiteral& needed) {
    return common::same_kind(effect, needed) &&
           common::possibly_codesignate_all(plan.bindings(), effect.args, needed.args);
  }

  static bool candidate(const bb::Plan& plan, bb::RangeId r) {
    return plan.range_alive(r) && plan.made_before_world_change(r) && !plan.range_unsupported(r);
  }

  // Why a range is contested, and the step that shows it: the lowest step
  // that threatens it, or its producer.
  struct Dispute {
    std::uint32_t reason;
    bb::StepId evidence;
  };
  std::optional<Dispute> contested(const bb::Plan& plan, bb::RangeId r) const {
    if (const std::optional<bb::StepId> witness = common::first_threat(plan, r, mode_))
      return Dispute{kThreatened, *witness};
    const bb::StepId producer = plan.range(r).producer;
    if (lost_support(plan, producer)) return Dispute{kProducerUnsupported, producer};
    return std::nullopt;
  }

  // Whether a flaw detected earlier is still the one detection would report
  // now, as far as the changes that can bring a threat leave it alone.
  bool stands(const bb::Plan& plan, const Flaw& flaw) const {
    const bb::RangeId range = flaw.key[2];
    if (range >= plan.range_count() || !candidate(plan, range) ||
        plan.range(range).consumer != flaw.key[0] ||
        plan.state(flaw.key[0]) != bb::StepState::kUnexecuted)
      return false;
    if (flaw.key[3] == kThreatened) return common::threatens_range(plan, flaw.key[1], range, mode_);
    return flaw.key[1] == plan.range(range).producer && lost_support(plan, flaw.key[1]);
  }

  bool still_contested(const bb::Plan& plan, const Flaw& flaw) const {
    const bb::RangeId range = flaw.key[2];
    if (!candidate(plan, range) || plan.range(range).consumer != flaw.key[0] ||
        plan.state(flaw.key[0]) != bb::StepState::kUnexecuted)
      return false;
    if (flaw.key[3] == kProducerUnsupported) return lost_support(plan, plan.range(range).producer);
    return common::range_threatened(plan, range, mode_);
  }

  KnowledgeSourceInfo info_;
  common::ThreatCodesignation mode_;
};

}  // namespace

KnowledgeSourceInfo retract_range_info() {
  return KnowledgeSourceInfo{
      "retract-range",
      "1.0",
      "Finds the protection ranges made before the world's latest change that the plan now "
      "disputes: threatened by a step, or produced by a step that has lost its own support. "
      "Fixes keep the range as a range of the new world (keep), take it back so that its "
      "precondition is supported anew (retract), or take it back and support the precondition "
      "from another step's effect at once (relink): refinement retraction, after Hanks & Weld's "
      "SPA, which plan repair needs where the old plan's ranges leave no room for the steps "
      "the new world asks for.",
      std::string(knowledge_sources::kContestedRange),
      blackboard::kAllEvents,
      {knowledge_sources::enum_option(
          "codesignation", {"necessary", "possible"}, "necessary",
          "When a clobber counts as a threat: when the atoms necessarily codesignate, or when "
          "they possibly do; set it as linearize's.")},
      {"keep", "retract", "relink"},
      /*may_report_dead_ends=*/false,
      /*fixes_may_keep_flaw=*/false,
      knowledge_sources::DetectionScope::kAnchors};
}

knowledge_sources::KnowledgeSourceFactory retract_range_factory() {
  return [](const OptionValues& options) { return std::make_unique<RetractRange>(options); };
}

}  // namespace ipem::plugins::retract_range

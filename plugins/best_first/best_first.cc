#include "plugins/best_first/best_first.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "blackboard/method_preconditions.h"
#include "plugins/best_first/guide_keeper.h"
#include "plugins/best_first/plan_guide.h"
#include "plugins/common/builtin_flaws.h"
#include "plugins/common/literal_match.h"
#include "plugins/common/threats.h"
#include "plugins/heuristics/heuristics.h"
#include "plugins/heuristics/relaxed_plan.h"

namespace ipem::plugins::best_first {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;

namespace {

enum class FlawSelection { kLcfr, kZlifo };
// How open conditions are priced: each on its own (h_add), or all together
// by one relaxed plan that counts a shared subgoal once.
enum class OpenConditionHeuristic { kAdd, kRelaxedPlan };

// Tie-break order of the built-in classes after the fix count.
int class_order(std::string_view flaw_class) {
  if (flaw_class == knowledge_sources::kUnresolvedConflict) return 0;
  if (flaw_class == knowledge_sources::kUnsupportedPrecondition) return 1;
  if (flaw_class == knowledge_sources::kUnexpandedAction) return 2;
  return 3;
}

// Which tier a class belongs to, before anything else is compared. What
// the world did is repaired first (paper 3.4: unsupported ranges, range
// extensions and timed-out actions lead); then planning, the only tier
// whose order depends on fixes; a redundant step is excised before anything
// is executed, and an action is executed only when nothing else is left
// but held tasks, so that the plan it belongs to is complete.
// A range the world's change put in question (contested-range) is
// revisited once the planning it may still need is done, so that a range
// whose consumer is about to be supported afresh is not questioned first;
// among those, one whose producer lost its support before one that is
// threatened (BestFirst::contested_tier).
int class_tier(std::string_view flaw_class) {
  if (flaw_class == knowledge_sources::kUnsupportedRange ||
      flaw_class == knowledge_sources::kUnextendedRange ||
      flaw_class == knowledge_sources::kTimedOutAction)
    return 0;
  if (flaw_class == knowledge_sources::kContestedRange) return 2;
  if (flaw_class == knowledge_sources::kRedundantAction) return 4;
  if (flaw_class == knowledge_sources::kUnexecutedAction) return 6;
  return 1;
}
// Contested ranges that are threatened (BestFirst::contested_tier).
constexpr int kThreatenedTier = 3;
// Planning work deferred behind the excisions (see BestFirst::tier_of).
constexpr int kDeferredTier = 5;

class BestFirst final : public ks::Strategy {
 public:
  explicit BestFirst(const ks::OptionValues& options)
      : selection_(options.get_string("flaw-selection") == "zlifo" ? FlawSelection::kZlifo
                                                                   : FlawSelection::kLcfr),
        heuristic_(options.get_string("heuristic") == "relaxed-plan"
                       ? OpenConditionHeuristic::kRelaxedPlan
                       : OpenConditionHeuristic::kAdd),
        weight_(options.get_double("weight")),
        htn_weight_(options.get_double("htn-weight")),
        reuse_(options.get_bool("reuse")),
        postpone_possible_conflicts_(options.get_bool("postpone-possible-conflicts")),
        serendipity_(options.get_bool("serendipity")),
        deferred_(options.get_string("evaluation") == "deferred"),
        hold_below_any_compound_(options.get_string("hold-open-conditions") == "below-compound"),
        earliest_expansion_(options.get_string("expansion-order") == "earliest"),
        use_guide_(options.get_string("guide") == "state-space"),
        guides_(guide_limits(options), adaptation_limits(options)) {}

  void begin_run(std::optional<std::chrono::steady_clock::time_point> deadline) const override {
    guides_.set_deadline(deadline);
  }

  void new_root(const bb::Plan& plan, ks::RootChange change) const override {
    if (use_guide_) guides_.new_root(plan, change);
  }

  ks::SearchSettings search_settings() const override {
    // retract-range reads conflicts as linearize does, and so does execute.
    std::vector<std::string> sources{"linearize.codesignation=possible",
                                     "execute.codesignation=possible",
                                     "retract-range.codesignation=possible"};
    if (serendipity_) sources.push_back("extend-range.serendipitous=true");
    return {ks::SearchRegime::kBestFirst, 0, 0, std::move(sources), deferred_};
  }

  bool ready(const bb::Plan& plan, const ks::AgendaEntry& task) const override {
    const std::string_view flaw_class = task.flaw_class();
    if (common::awaits_sensing(plan, task)) return false;
    if (flaw_class == knowledge_sources::kUnsupportedPrecondition)
      return !common::awaits_expansion(plan, task.flaw(), hold_below_any_compound_);
    if (flaw_class == knowledge_sources::kUnresolvedConflict && postpone_possible_conflicts_)
      return !common::conflict_is_possible_only(plan, task.flaw());
    return true;
  }

  bool prefer(const bb::Plan& plan, const ks::AgendaEntry& a,
              const ks::AgendaEntry& b) const override {
    const int a_tier = tier_of(plan, a), b_tier = tier_of(plan, b);
    if (a_tier != b_tier) return a_tier < b_tier;
    // The world's repairs in the paper's order: a range is extended to what
    // an execution achieved before the execution's step is excised.
    if (a_tier == 0 && a.flaw_class() != b.flaw_class())
      return knowledge_sources::paper_class_rank(a.flaw_class()) <
             knowledge_sources::paper_class_rank(b.flaw_class());
    const std::size_t a_fixes = a.fix_count(), b_fixes = b.fix_count();
    // Dead ends and forced flaws first under both selections.
    const int a_forced = a_fixes == 0 ? 0 : a_fixes == 1 ? 1 : 2;
    const int b_forced = b_fixes == 0 ? 0 : b_fixes == 1 ? 1 : 2;
    if (a_forced != b_forced) return a_forced < b_forced;
    const int a_class = class_order(a.flaw_class()), b_class = class_order(b.flaw_class());
    // Expansions in the order of the network: a compound step with fewer
    // compounds necessarily before it first. Preconditions of earlier
    // methods become checkable before later methods are chosen blindly,
    // which for totally ordered networks is what progression search gains.
    if (earliest_expansion_ && a_class == b_class &&
        a.flaw_class() == knowledge_sources::kUnexpandedAction) {
      const std::size_t a_before = compounds_before(plan, a.flaw().key[0]);
      const std::size_t b_before = compounds_before(plan, b.flaw().key[0]);
      if (a_before != b_before) return a_before < b_before;
    }
    if (selection_ == FlawSelection::kLcfr) {
      if (a_fixes != b_fixes) return a_fixes < b_fixes;
    }
    if (a_class != b_class) return a_class < b_class;
    if (a.flaw_class() != b.flaw_class()) return a.flaw_class() < b.flaw_class();
    // The newest first: flaws anchored at later steps, then later keys.
    return b.flaw() < a.flaw();
  }

  // By cost, and with deferred evaluation the fix that makes the guide's
  // link first: the search rates children in this order and refines the
  // first that is no worse than the best open plan, so naming the one the
  // guide would take saves rating its siblings.
  void order_fixes(const bb::Plan& plan, const ks::AgendaEntry& task,
                   std::vector<ks::Fix>& fixes) const override {
    ks::Strategy::order_fixes(plan, task, fixes);
    if (!deferred_ || !use_guide_) return;
    if (task.flaw_class() == knowledge_sources::kContestedRange) {
      // A range the guide gives another producer is taken back first, and
      // moved at once to that producer when the plan has it already.
      const PlanGuide* guide = guides_.guide(plan);
      const bb::RangeId range = common::contested_range(task.flaw());
      if (guide == nullptr || !plan.range_alive(range) || guide->old_range_agrees(plan, range))
        return;
      const bb::Range& contested = plan.range(range);
      const std::optional<PlanGuide::Support> support =
          guide->support_of(plan, contested.consumer, contested.precondition);
      const bb::StepId producer = support ? support->producer : bb::kNoStep;
      std::stable_partition(fixes.begin(), fixes.end(), [&](const ks::Fix& fix) {
        return fix.kind == common::kContestedRetract;
      });
      if (producer != bb::kNoStep && producer != bb::kBeginStep)
        std::stable_partition(fixes.begin(), fixes.end(), [&](const ks::Fix& fix) {
          return fix.kind == common::kContestedRelink && fix.data[1] == producer;
        });
      return;
    }
    if (task.flaw_class() != knowledge_sources::kUnsupportedPrecondition) return;
    const PlanGuide* guide = guides_.guide(plan);
    if (guide == nullptr) return;
    const std::optional<PlanGuide::Support> support =
        guide->support_of(plan, common::precondition_consumer(task.flaw()), task.flaw().key[1]);
    if (!support) return;
    std::stable_partition(fixes.begin(), fixes.end(), [&](const ks::Fix& fix) {
      if (support->producer != bb::kNoStep)
        return common::precondition_fix_producer(fix) == support->producer;
      return common::precondition_fix_action(fix) == support->action;
    });
  }

  double evaluate(const bb::Plan& plan,
                  std::span<const ks::AgendaEntry* const> agenda) const override {
    const heuristics::TaskHeuristics& heuristics = tables(plan.task());
    const bb::Domain& domain = plan.domain();
    const bool hierarchical = plan.problem().has_htn;
    double g = 0;
    for (bb::StepId s = 2; s < plan.step_count(); ++s) {
      if (plan.expanded(s))
        g += 1;
      else if (plan.alive(s) && plan.kind(s) == bb::StepKind::kPrimitive &&
               !blackboard::is_synthetic_action(domain, plan.schema(s)))
        g += 1;
    }
    // A plan that follows the guide is worth the guide steps still missing;
    // every other plan is searched, by its own estimate, only after those.
    double penalty = 0;
    if (const PlanGuide* guide = use_guide_ ? guides_.guide(plan) : nullptr) {
      const PlanGuide::Match match = guide->match(plan);
      if (match.follows) {
        double value = g + static_cast<double>(guide->needed() - match.matched + match.to_undo);
        // After the world changed, of two plans equally far from the guide
        // the one with fewer open conditions on the steps the guide keeps
        // (and END) is nearer: keeping a range the guide agrees with beats
        // taking it back to make it again. A new step's own conditions are
        // left out: counted, they would make every step the guide's bridge
        // adds look worse than its parent, and with deferred evaluation
        // each of its siblings would be rated before it (about one cycle
        // in four of a logistics repair, bench/run_repair_bench.sh).
        if (guide->adapted())
          for (const ks::AgendaEntry* task : agenda)
            if (task->flaw_class() == knowledge_sources::kUnsupportedPrecondition) {
              const bb::StepId consumer = common::precondition_consumer(task->flaw());
              if (consumer == bb::kEndStep || guide->keeps(consumer)) value += kOpenConditionTie;
            }
        return value;
      }
      penalty = kOffGuidePenalty;
    }
    const bool relaxed_plan = heuristic_ == OpenConditionHeuristic::kRelaxedPlan && !hierarchical;
    relaxed_plan_goals_.clear();
    double h = 0;
    for (const ks::AgendaEntry* task : agenda) {
      const std::string_view flaw_class = task->flaw_class();
      if (flaw_class == knowledge_sources::kUnsupportedPrecondition) {
        const bb::StepId consumer = common::precondition_consumer(task->flaw());
        const std::uint32_t index = task->flaw().key[1];
        if (consumer >= plan.step_count() || index >= plan.preconditions(consumer).size()) {
          h += 1;
          continue;
        }
        const bb::PlanLiteral& literal = plan.preconditions(consumer)[index];
        if (relaxed_plan && literal.positive) {
          // The atom the relaxed plan will start from; its own h_add tells
          // dead ends and conditions already true in init, as below.
          const std::optional<heuristics::ReachedAtom> atom =
              heuristics.relaxed.cheapest_atom(plan, literal);
          if (!atom) return ks::kDeadEnd;
          if (heuristics.relaxed.cost(*atom) > 0 && !(reuse_ && reusable(plan, consumer, literal)))
            relaxed_plan_goals_.push_back(*atom);
          continue;
        }
        // Negative literals lie outside the relaxation: each adds its own
        // delete cost under either heuristic.
        const double cost = heuristics.relaxed.estimate(plan, literal);
        if (std::isinf(cost)) return ks::kDeadEnd;
        if (hierarchical)
          h += 1;
        else if (cost > 0 && !(reuse_ && reusable(plan, consumer, literal)))
          h += cost;
      } else if (flaw_class == knowledge_sources::kUnexpandedAction) {
        const bb::StepId step = task->flaw().key[0];
        if (step >= plan.step_count()) continue;
        const double cost = heuristics.decomposition.min_primitive_steps(plan.schema(step));
        if (std::isinf(cost)) return ks::kDeadEnd;
        h += cost;
      } else if (flaw_class != knowledge_sources::kUnresolvedConflict &&
                 flaw_class != knowledge_sources::kContestedRange) {
        h += 1;
      }
    }
    if (!relaxed_plan_goals_.empty())
      h += heuristics::relaxed_plan_cost(heuristics.relaxed, relaxed_plan_goals_,
                                         relaxed_plan_scratch_);
    return penalty + g + (hierarchical ? htn_weight_ : weight_) * h;
  }

 private:
  // Above any value a plan that follows the guide can have.
  static constexpr double kOffGuidePenalty = 1e6;
  // Below one step of work, so only a tie-break.
  static constexpr double kOpenConditionTie = 1.0 / 64;

  // The task's tier: its class's, except planning work that repair defers
  // behind the contested ranges and excisions, so that what the world made
  // obsolete goes before anyone works on it (and is worked on, in the end,
  // if it does not go):
  //   - the preconditions of a step an adapted guide drops, and conflicts
  //     with such a step: it goes once nothing needs it, and they with it;
  //   - a conflict on a range made before the world changed that no order
  //     can resolve or that an adapted guide does not keep: retract-range
  //     decides first whether the range stays.
  // Deferred, not held: held tasks would make an executive wait for the
  // world, and this work needs no news from it.
  int tier_of(const bb::Plan& plan, const ks::AgendaEntry& task) const {
    const int tier = class_tier(task.flaw_class());
    if (tier == 2) return contested_tier(plan, task);
    if (tier != 1) return tier;
    const PlanGuide* guide = use_guide_ ? guides_.guide(plan) : nullptr;
    const bool adapted = guide != nullptr && guide->adapted();
    if (task.flaw_class() == knowledge_sources::kUnsupportedPrecondition)
      return adapted && guide->drops(common::precondition_consumer(task.flaw())) ? kDeferredTier
                                                                                 : tier;
    if (task.flaw_class() != knowledge_sources::kUnresolvedConflict) return tier;
    const bb::RangeId range = task.flaw().key[2];
    if (!plan.range_alive(range)) return tier;
    if (adapted &&
        (guide->drops(common::conflict_clobberer(task.flaw())) ||
         guide->drops(plan.range(range).producer) || guide->drops(plan.range(range).consumer)))
      return kDeferredTier;
    if (plan.made_before_world_change(range) &&
        (task.fix_count() == 0 || (guide != nullptr && !guide->old_range_agrees(plan, range))))
      return kDeferredTier;
    return tier;
  }

  // A range whose producer lost its support comes first: taking it back
  // and supporting its consumer afresh binds again what the world's change
  // left open (an excised range held the objects of its consumer and of
  // the steps that share them), and steps with open arguments are what
  // may clobber the threatened ones, each kept one cycle at a time
  // otherwise (bench/run_repair_bench.sh, places at 20 blocks: a third
  // party doing a step's move for it left about twenty such ranges, most
  // of the repair's cycles). A range contested only because a step the
  // adapted guide drops may clobber it waits behind that step's
  // excision, which ends the dispute.
  int contested_tier(const bb::Plan& plan, const ks::AgendaEntry& task) const {
    constexpr int kProducerLostTier = 2;
    if (!common::contested_by_a_threat(task.flaw())) return kProducerLostTier;
    const PlanGuide* guide = use_guide_ ? guides_.guide(plan) : nullptr;
    if (guide == nullptr || !guide->adapted() || guide->dropped().empty()) return kThreatenedTier;
    const bb::RangeId range = common::contested_range(task.flaw());
    if (!plan.range_alive(range) ||
        common::range_threatened(plan, range, common::ThreatCodesignation::kPossible,
                                 guide->dropped()))
      return kThreatenedTier;
    return kDeferredTier;
  }

  static guides::ForwardSearchLimits guide_limits(const ks::OptionValues& options) {
    guides::ForwardSearchLimits limits;
    limits.max_expansions = static_cast<std::size_t>(options.get_int("guide-expansions"));
    limits.improvement_expansions =
        static_cast<std::size_t>(options.get_int("guide-improvement-expansions"));
    limits.improvement_work = static_cast<std::uint64_t>(options.get_int("guide-improvement-work"));
    return limits;
  }
  static AdaptationLimits adaptation_limits(const ks::OptionValues& options) {
    AdaptationLimits limits;
    limits.bridge_expansions = static_cast<std::size_t>(options.get_int("bridge-expansions"));
    limits.replan = guide_limits(options);
    return limits;
  }

  static std::size_t compounds_before(const bb::Plan& plan, bb::StepId step) {
    std::size_t count = 0;
    for (bb::StepId s = 2; s < plan.step_count(); ++s)
      if (s != step && plan.alive(s) && plan.kind(s) == bb::StepKind::kCompound &&
          plan.necessarily_before(s, step))
        ++count;
    return count;
  }

  // Whether a live step possibly before `consumer` has an effect that could
  // be made to supply `literal` (reduce prior or parallel would find it).
  static bool reusable(const bb::Plan& plan, bb::StepId consumer, const bb::PlanLiteral& literal) {
    for (bb::StepId s = 2; s < plan.step_count(); ++s) {
      if (s == consumer || !plan.alive(s) || plan.kind(s) != bb::StepKind::kPrimitive ||
          !plan.possibly_before(s, consumer))
        continue;
      for (const bb::PlanLiteral& effect : plan.effects(s))
        if (effect.predicate == literal.predicate && effect.positive == literal.positive &&
            common::possibly_codesignate_all(plan.bindings(), effect.args, literal.args))
          return true;
    }
    return false;
  }

  // The tables of the task being planned, looked up once per task since the
  // shared cache takes a lock. The scheduler calls a strategy from its
  // control loop's thread only.
  const heuristics::TaskHeuristics& tables(const bb::PlanningTask& task) const {
    if (!heuristics_ || current_task_ != &task) {
      heuristics_ = heuristics::shared_heuristics(task);
      current_task_ = &task;
    }
    return *heuristics_;
  }

  FlawSelection selection_;
  OpenConditionHeuristic heuristic_;
  double weight_;
  double htn_weight_;
  bool reuse_;
  bool postpone_possible_conflicts_;
  bool serendipity_;
  bool deferred_;
  bool hold_below_any_compound_;
  bool earliest_expansion_;
  bool use_guide_;
  // The guide over the run: searched, adapted after root changes.
  mutable GuideKeeper guides_;
  mutable std::shared_ptr<const heuristics::TaskHeuristics> heuristics_;
  mutable const bb::PlanningTask* current_task_ = nullptr;
  // evaluate's working memory, kept across calls (same thread, see tables).
  mutable std::vector<heuristics::ReachedAtom> relaxed_plan_goals_;
  mutable heuristics::RelaxedPlanScratch relaxed_plan_scratch_;
};

}  // namespace

ks::StrategyInfo best_first_info() {
  return ks::StrategyInfo{
      "best-first",
      "1.0",
      "The default strategy: best-first search over partial plans on f = g + weight * h, g the "
      "plan's primitive steps and expansions, h the size of one relaxed plan for its open "
      "conditions (or their h_add: option heuristic) with reuse of existing steps and the least "
      "decomposition cost of its unexpanded steps; plans with an unreachable open condition are "
      "dropped. Flaws by least cost flaw repair (or ZLIFO); conflicts that may never become real "
      "and open conditions "
      "that an unexpanded step may still supply are held back. Complete.",
      {ks::enum_option("flaw-selection", {"lcfr", "zlifo"}, "lcfr",
                       "lcfr: the flaw with the fewest fixes first; zlifo: dead ends and forced "
                       "flaws, then conflicts, then the newest open condition."),
       ks::enum_option("heuristic", {"add", "relaxed-plan"}, "relaxed-plan",
                       "Pricing of open conditions: add sums their h_add one by one (VHPOP's "
                       "ADDR); relaxed-plan counts the distinct actions of one relaxed plan for "
                       "all of them (RePOP, FF), so shared subgoals count once. HTN problems "
                       "count each open condition 1 under both."),
       ks::double_option("weight", 1.0,
                         "Weight of the estimate h against the plan's size g; 1 is A*, larger "
                         "values find plans faster and longer.",
                         0.0, 100.0),
       ks::double_option("htn-weight", 5.0,
                         "The weight for problems with an initial task network, whose estimate "
                         "(decomposition costs) is far below the true remaining work.",
                         0.0, 100.0),
       ks::bool_option("reuse", true,
                       "Count an open condition as free when an existing step could supply it "
                       "(VHPOP's ADDR)."),
       ks::bool_option("postpone-possible-conflicts", true,
                       "Hold conflicts whose clobbering only possibly codesignates until "
                       "nothing else is left."),
       ks::bool_option("serendipity", false,
                       "Extend a range from an unexecuted step to the CWD when the world has "
                       "since made its proposition true (sets extend-range.serendipitous); the "
                       "search may decline each extension (extend-range's keep fix). Off by "
                       "default: measured before keep existed, repairs with it on wandered more "
                       "often than they gained (docs/performance.md, Repair latency)."),
       ks::enum_option("evaluation", {"eager", "deferred"}, "deferred",
                       "eager: rate every child plan as it is made; deferred: when it is taken "
                       "from the open list, children waiting at their parent's value with the "
                       "first fix first (SearchSettings::deferred_evaluation)."),
       ks::enum_option("hold-open-conditions", {"below-compound", "below-producer"},
                       "below-compound",
                       "HTN: hold an open condition while any unexpanded compound step may come "
                       "before its consumer, or only while one whose decompositions can produce "
                       "the literal may (reduce does not report those yet, so this holds "
                       "nothing more)."),
       ks::enum_option("expansion-order", {"earliest", "fewest-fixes"}, "earliest",
                       "HTN: among compound steps that are not forced, expand first the one with "
                       "the fewest compound steps necessarily before it, or follow the flaw "
                       "selection alone."),
       ks::enum_option("guide", {"state-space", "none"}, "state-space",
                       "PDDL: first search the state space (greedy best-first on h_FF with "
                       "helpful actions) for a sequential plan, then prefer the partial plans "
                       "that follow its causal links (a deordering of it); every other plan "
                       "stays in the search behind them. none: the estimate alone."),
       ks::int_option("guide-expansions", 1000000,
                      "States the guide's search may expand before the strategy goes on "
                      "without a guide.",
                      0, 100000000),
       ks::int_option("bridge-expansions", 2000,
                      "After the world changed under a plan, the states one search for a bridge "
                      "(from the state reached into the rest of the old plan) may expand before "
                      "a larger window, and then a new plan for the rest, is tried.",
                      0, 100000000),
       ks::int_option("guide-improvement-expansions", 20000,
                      "States the guide's search may expand, after its first plan, looking for "
                      "shorter ones (0: the first plan, shortened by action elimination).",
                      0, 100000000),
       ks::int_option("guide-improvement-work", 20000000,
                      "At most this many states times ground actions for those passes: a task "
                      "with more ground actions than this over guide-improvement-expansions "
                      "gets fewer states, since each costs more to evaluate.",
                      0, 4000000000)}};
}

ks::StrategyFactory best_first_factory() {
  return [](const ks::OptionValues& options) { return std::make_unique<BestFirst>(options); };
}

}  // namespace ipem::plugins::best_first

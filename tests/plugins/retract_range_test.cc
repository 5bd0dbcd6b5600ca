// retract-range (plugins/retract_range) on the one-arm blocks world: a
// block dropped on the block the plan picks up first needs a bridge before
// the first step, and the first step's `arm-empty` range from BEGIN leaves
// it no room; only taking that range back does.

#include "plugins/retract_range/retract_range.h"

#include <gtest/gtest.h>

#include "knowledge_sources/flaw_classes.h"
#include "knowledge_sources/options.h"
#include "knowledge_sources/strategy.h"
#include "plugins/best_first/best_first.h"
#include "tests/plugins/execution_test_support.h"

namespace ipem::plugins::testing {
namespace {

using retract_range::kKeep;
using retract_range::kProducerUnsupported;
using retract_range::kRelink;
using retract_range::kRetract;
using retract_range::kThreatened;

std::unique_ptr<ks::KnowledgeSource> make_retract_range(
    const std::vector<std::string>& settings = {}) {
  return make_source(retract_range::retract_range_info(), retract_range::retract_range_factory(),
                     settings);
}

// retract-range's flaw: evidence is the lowest step threatening the range,
// or the range's producer when that lost its support.
ks::Flaw contested(bb::StepId consumer, bb::StepId evidence, bb::RangeId range,
                   std::uint32_t reason) {
  return ks::Flaw{0, {consumer, evidence, range, reason}};
}

// pick-up a (s2), stack a b (s3), every precondition linked: s2's clear a
// (r0), on-table a (r1), arm-empty (r2) from BEGIN; s3's holding a (r3)
// from s2 and clear b (r4) from BEGIN; END's on a b (r5) from s3.
class RetractRangeArm : public ::testing::Test {
 protected:
  void SetUp() override {
    const bb::VarId a = object(task_, "a"), b = object(task_, "b");
    pick_ = *plan_.add_primitive_step(action(task_, "pick-up"), std::vector<bb::VarId>{a});
    stack_ = *plan_.add_primitive_step(action(task_, "stack"), std::vector<bb::VarId>{a, b});
    ASSERT_EQ(link_to_world(plan_, pick_), (std::vector<bb::RangeId>{0, 1, 2}));
    ASSERT_TRUE(plan_.add_range(pick_, 0, stack_, 0));  // holding a: r3
    ASSERT_TRUE(plan_.add_range(bb::kBeginStep, fact(plan_, "clear", {"b"}), stack_, 1));  // r4
    ASSERT_TRUE(plan_.add_range(stack_, 0, bb::kEndStep, 0));                              // r5
    ASSERT_TRUE(well_formed(plan_));
  }

  // The baby drops c on a; the range the world broke is excised, as
  // excise-range does.
  void drop_c_on_a() {
    world_removes(plan_, "on-table", {"c"});
    world_removes(plan_, "clear", {"a"});
    world_adds(plan_, "on", {"c", "a"});
    ASSERT_TRUE(plan_.range_unsupported(0));
    ASSERT_TRUE(plan_.remove_range(0));
  }

  // The bridge's first step: unstack c a, supplying s2's clear a, its own
  // preconditions from BEGIN.
  bb::StepId add_unstack() {
    const bb::VarId c = object(task_, "c"), a = object(task_, "a");
    const bb::StepId unstack =
        *plan_.add_primitive_step(action(task_, "unstack"), std::vector<bb::VarId>{c, a});
    EXPECT_TRUE(plan_.add_range(unstack, 1, pick_, 0));  // its effect clear a
    link_to_world(plan_, unstack);
    return unstack;
  }

  bb::PlanningTask task_ = read_example("blocks-arm/domain.pddl", "blocks-arm/stack-two.pddl");
  bb::Plan plan_{task_};
  std::unique_ptr<ks::KnowledgeSource> retract_ = make_retract_range();
  bb::StepId pick_ = 0;
  bb::StepId stack_ = 0;
};

TEST_F(RetractRangeArm, InfoDeclaresTheFlawClassFixesAndOption) {
  const ks::KnowledgeSourceInfo& info = retract_->info();
  EXPECT_EQ(info.name, "retract-range");
  EXPECT_EQ(info.flaw_class, knowledge_sources::kContestedRange);
  EXPECT_EQ(info.fix_kinds, (std::vector<std::string>{"keep", "retract", "relink"}));
  ASSERT_EQ(info.options.size(), 1u);
  EXPECT_EQ(info.options[0].name, "codesignation");
  EXPECT_TRUE(knowledge_sources::is_execution_class(info.flaw_class));
  EXPECT_FALSE(info.may_report_dead_ends);
}

TEST_F(RetractRangeArm, APlanTheWorldNeverChangedHasNothingContested) {
  // A threat the planner made alone (pick-up c takes arm-empty too) is
  // linearize's business.
  const bb::StepId pick_c = *plan_.add_primitive_step(action(task_, "pick-up"),
                                                      std::vector<bb::VarId>{object(task_, "c")});
  link_to_world(plan_, pick_c);
  EXPECT_FALSE(detect_all(*make_linearize(), plan_).empty());
  EXPECT_TRUE(detect_all(*retract_, plan_).empty());
}

TEST_F(RetractRangeArm, TheFirstStepsArmEmptyLeavesTheBridgeNoRoom) {
  drop_c_on_a();
  // Before the bridge: pick-up a lost its support (clear a), so what it
  // produces is in question too.
  EXPECT_EQ(detect_all(*retract_, plan_),
            std::vector<ks::Flaw>{contested(stack_, pick_, 3, kProducerUnsupported)});

  const bb::StepId unstack = add_unstack();
  ASSERT_TRUE(well_formed(plan_));
  // unstack c a deletes arm-empty between BEGIN and pick-up a: linearize
  // has no fix for it (it must come after BEGIN and before pick-up a) ...
  const auto linearize = make_linearize();
  std::vector<ks::Flaw> conflicts = detect_all(*linearize, plan_);
  ASSERT_EQ(conflicts.size(), 1u);
  EXPECT_EQ(conflicts[0].key[2], 2u);  // r2, arm-empty to pick-up a
  EXPECT_TRUE(linearize->fixes(plan_, conflicts[0]).empty());
  // ... and retract-range offers to keep the range or take it back.
  const ks::Flaw arm_empty = contested(pick_, 4, 2, kThreatened);
  ASSERT_EQ(detect_all(*retract_, plan_), std::vector<ks::Flaw>{arm_empty});
  expect_split_detection_agrees(*retract_, plan_);
  EXPECT_EQ(retract_->describe(plan_, arm_empty),
            "contested range r2 arm-empty() from s0 to s2, made before the world changed, now "
            "threatened by s4");
  const std::vector<ks::Fix> fixes = retract_->fixes(plan_, arm_empty);
  ASSERT_EQ(summarize(fixes, 1), (FixSummary{{kKeep, 2}, {kRetract, 2}}));
  EXPECT_TRUE(fixes[0].backtrackable);
  EXPECT_TRUE(fixes[1].backtrackable);
  EXPECT_LT(fixes[0].cost, fixes[1].cost);

  // Retract: pick-up a's arm-empty is open again, for a put-down c to
  // supply once the bridge has it.
  apply_and_undo(*retract_, plan_, arm_empty, fixes[1], [&] {
    EXPECT_FALSE(plan_.range_alive(2));
    // pick-up a has lost its arm-empty: what it produces is in question
    // until it gets it back.
    EXPECT_EQ(detect_all(*retract_, plan_),
              std::vector<ks::Flaw>{contested(stack_, pick_, 3, kProducerUnsupported)});
    EXPECT_TRUE(detect_all(*linearize, plan_).empty());
    EXPECT_TRUE(contains(detect_all(*make_reduce(), plan_), flaw(pick_, 2)));
    EXPECT_FALSE(retract_->apply(plan_, arm_empty, fixes[1]));  // spent
  });
  // Keep: the same range, made again as a range of the new world; the
  // conflict stays for linearize, nothing is contested any more.
  apply_and_undo(*retract_, plan_, arm_empty, fixes[0], [&] {
    EXPECT_FALSE(plan_.range_alive(2));
    std::vector<ks::Flaw> now = detect_all(*linearize, plan_);
    ASSERT_EQ(now.size(), 1u);
    const bb::Range& renewed = plan_.range(now[0].key[2]);
    EXPECT_EQ(renewed.producer, bb::kBeginStep);
    EXPECT_EQ(renewed.consumer, pick_);
    EXPECT_EQ(renewed.precondition, 2u);
    EXPECT_FALSE(plan_.made_before_world_change(now[0].key[2]));
    EXPECT_TRUE(detect_all(*retract_, plan_).empty());
  });
  EXPECT_EQ(unstack, 4u);
}

// A contested range names its witness: the lowest step that threatens it.
// Between cycles the flaw is kept as long as its witness still threatens
// (other threats going changes nothing), and its consumer is looked at again
// once the witness stops, when the next threat becomes the witness.
TEST_F(RetractRangeArm, AKeptFlawIsLookedAtAgainOnlyWhenItsWitnessStopsThreatening) {
  drop_c_on_a();
  const bb::StepId unstack = add_unstack();
  // pick-up b deletes arm-empty too (and clear b, stack a b's).
  const bb::StepId pick_b = *plan_.add_primitive_step(action(task_, "pick-up"),
                                                      std::vector<bb::VarId>{object(task_, "b")});
  const std::vector<ks::Flaw> cached = detect_all(*retract_, plan_);
  ASSERT_TRUE(contains(cached, contested(pick_, unstack, 2, kThreatened)));
  ASSERT_TRUE(contains(cached, contested(stack_, pick_b, 4, kThreatened)));
  const auto anchors_after = [&](std::size_t mark) {
    ks::AnchorSet anchors;
    retract_->affected_anchors(plan_, plan_.changes_since(mark), cached, anchors);
    EXPECT_FALSE(anchors.whole_plan());
    return std::vector<bb::StepId>(anchors.steps().begin(), anchors.steps().end());
  };

  // pick-up b after stack a b: its threats go; unstack c a still threatens
  // arm-empty, so pick-up a is not looked at again, and its flaw is what a
  // detection reports.
  std::size_t mark = plan_.mark();
  ASSERT_TRUE(plan_.add_order(stack_, pick_b));
  std::vector<bb::StepId> anchors = anchors_after(mark);
  EXPECT_EQ(std::count(anchors.begin(), anchors.end(), pick_), 0);
  EXPECT_GT(std::count(anchors.begin(), anchors.end(), stack_), 0);  // its witness went
  EXPECT_TRUE(contains(detect_all(*retract_, plan_), contested(pick_, unstack, 2, kThreatened)));
  EXPECT_FALSE(contains(detect_all(*retract_, plan_), contested(stack_, pick_b, 4, kThreatened)));
  plan_.undo_to(mark);

  // unstack c a goes: pick-up a is looked at again, and pick-up b is the
  // witness now.
  mark = plan_.mark();
  ASSERT_TRUE(plan_.remove_step(unstack));
  anchors = anchors_after(mark);
  EXPECT_GT(std::count(anchors.begin(), anchors.end(), pick_), 0);
  EXPECT_TRUE(contains(detect_all(*retract_, plan_), contested(pick_, pick_b, 2, kThreatened)));
  plan_.undo_to(mark);
  EXPECT_EQ(detect_all(*retract_, plan_), cached);
}

// With the whole bridge in the plan (unstack c a, then put-down c), the
// contested arm-empty of pick-up a can move to put-down c in one decision:
// the range from BEGIN goes, one from put-down c comes, and put-down c is
// ordered before pick-up a. unstack c a, which deletes arm-empty, is no
// candidate, nor is BEGIN (a range from BEGIN is what keep makes again).
TEST_F(RetractRangeArm, ARangeIsRelinkedToAStepTheBridgeAdded) {
  drop_c_on_a();
  const bb::StepId unstack = add_unstack();
  const bb::VarId c = object(task_, "c");
  const bb::StepId put_down =
      *plan_.add_primitive_step(action(task_, "put-down"), std::vector<bb::VarId>{c});
  ASSERT_TRUE(plan_.add_range(unstack, 0, put_down, 0));  // holding c
  ASSERT_TRUE(well_formed(plan_));
  const ks::Flaw arm_empty = contested(pick_, 4, 2, kThreatened);
  ASSERT_TRUE(contains(detect_all(*retract_, plan_), arm_empty));
  const std::vector<ks::Fix> fixes = retract_->fixes(plan_, arm_empty);
  std::uint32_t arm_empty_effect = 0;
  while (task_.domain.symbols.name(
             task_.domain.predicates[plan_.effects(put_down)[arm_empty_effect].predicate].name) !=
         "arm-empty")
    ++arm_empty_effect;
  ASSERT_EQ(summarize(fixes, 3),
            (FixSummary{
                {kKeep, 2, 0, 0}, {kRetract, 2, 0, 0}, {kRelink, 2, put_down, arm_empty_effect}}));
  EXPECT_TRUE(fixes[2].backtrackable);
  EXPECT_FALSE(plan_.necessarily_before(put_down, pick_));
  apply_and_undo(*retract_, plan_, arm_empty, fixes[2], [&] {
    EXPECT_FALSE(plan_.range_alive(2));
    bool relinked = false;
    for (const bb::RangeId r : plan_.ranges_consumed_by(pick_))
      relinked = relinked || (plan_.range_alive(r) && plan_.range(r).producer == put_down &&
                              plan_.range(r).precondition == 2);
    EXPECT_TRUE(relinked);
    EXPECT_TRUE(plan_.necessarily_before(put_down, pick_));
    EXPECT_FALSE(contains(detect_all(*retract_, plan_), arm_empty));
    EXPECT_FALSE(contains(detect_all(*make_reduce(), plan_), flaw(pick_, 2)));
  });
  // A relink whose data names no step, no effect, or an effect of another
  // predicate (a fix from elsewhere, or a stale one) is refused, and the
  // plan is left as it was.
  const std::string before = plan_.dump();
  for (const ks::Fix& bad :
       {ks::Fix{kRelink, {2, 999, 0}, true, 1}, ks::Fix{kRelink, {2, put_down, 99}, true, 1},
        ks::Fix{kRelink, {2, put_down, 0}, true, 1},  // on-table c
        ks::Fix{kRelink, {2, bb::kBeginStep, 0}, true, 1}})
    EXPECT_FALSE(retract_->apply(plan_, arm_empty, bad)) << bad.data[1] << " " << bad.data[2];
  EXPECT_EQ(plan_.dump(), before);
  // A producer that can no longer come before the consumer is refused.
  ASSERT_TRUE(plan_.add_order(pick_, put_down));
  EXPECT_FALSE(retract_->apply(plan_, arm_empty, fixes[2]));
}

TEST_F(RetractRangeArm, TheWorldsClockTurnsBackWithUndo) {
  EXPECT_EQ(plan_.world_epoch(), 0u);
  const std::size_t mark = plan_.mark();
  drop_c_on_a();
  EXPECT_EQ(plan_.world_epoch(), 3u);  // three CWD events
  EXPECT_TRUE(plan_.made_before_world_change(3));
  plan_.undo_to(mark);
  EXPECT_EQ(plan_.world_epoch(), 0u);
  EXPECT_FALSE(plan_.made_before_world_change(3));
  // A step timing out is the world's doing too; starting one is not.
  ASSERT_TRUE(plan_.set_step_state(pick_, bb::StepState::kExecuting));
  EXPECT_EQ(plan_.world_epoch(), 0u);
  ASSERT_TRUE(plan_.set_step_state(pick_, bb::StepState::kTimedOut));
  EXPECT_EQ(plan_.world_epoch(), 1u);
}

TEST_F(RetractRangeArm, ARangeNoLongerContestedHasNoFixes) {
  drop_c_on_a();
  const ks::Flaw holding = contested(stack_, pick_, 3, kProducerUnsupported);
  ASSERT_EQ(detect_all(*retract_, plan_), std::vector<ks::Flaw>{holding});
  // pick-up a gets its clear a back (from the bridge): nothing to dispute.
  add_unstack();
  EXPECT_TRUE(retract_->fixes(plan_, holding).empty());
  EXPECT_FALSE(retract_->apply(plan_, holding, ks::Fix{kRetract, {3}, true, 1}));
}

TEST_F(RetractRangeArm, NecessaryCodesignationIgnoresPossibleClobbers) {
  drop_c_on_a();
  // unstack ?x a with ?x open: its arm-empty delete necessarily clobbers
  // (arm-empty has no arguments), so both settings see the threat.
  const bb::StepId unstack = *plan_.add_primitive_step(
      action(task_, "unstack"), std::vector<bb::VarId>{bb::kFreshVariable, object(task_, "a")});
  ASSERT_TRUE(plan_.add_range(unstack, 1, pick_, 0));
  EXPECT_TRUE(contains(detect_all(*retract_, plan_), contested(pick_, 4, 2, kThreatened)));
  const auto possible = make_retract_range({"codesignation=possible"});
  EXPECT_TRUE(contains(detect_all(*possible, plan_), contested(pick_, 4, 2, kThreatened)));
}

// The default strategy's order among contested ranges: one whose producer
// lost its support before one that is threatened. Retracting the first and
// supporting its consumer afresh binds again what the world's change left
// open, and steps with open arguments are what threaten the others.
TEST_F(RetractRangeArm, BestFirstTakesALostProducerBeforeAThreat) {
  const ks::StrategyInfo info = best_first::best_first_info();
  const std::vector<std::string> settings = {"guide=none"};
  const std::unique_ptr<ks::Strategy> strategy =
      best_first::best_first_factory()(ks::OptionValues::parse(info.name, info.options, settings));
  const std::vector<ks::Fix> two = {ks::Fix{kKeep, {3}, true, 0}, ks::Fix{kRetract, {3}, true, 1}};
  // Anchored so that the newest-first tie-break alone would say otherwise.
  const ks::FixedAgendaEntry lost{contested(pick_, bb::kBeginStep, 2, kProducerUnsupported),
                                  std::string(knowledge_sources::kContestedRange), two};
  const ks::FixedAgendaEntry threatened{contested(stack_, 0, 3, kThreatened),
                                        std::string(knowledge_sources::kContestedRange), two};
  EXPECT_TRUE(strategy->prefer(plan_, lost, threatened));
  EXPECT_FALSE(strategy->prefer(plan_, threatened, lost));
  // Both after planning work, both before excising a redundant step.
  const ks::FixedAgendaEntry open{ks::Flaw{0, {stack_, 1}},
                                  std::string(knowledge_sources::kUnsupportedPrecondition), two};
  const ks::FixedAgendaEntry redundant{
      ks::Flaw{0, {stack_}}, std::string(knowledge_sources::kRedundantAction), {two[0]}};
  EXPECT_TRUE(strategy->prefer(plan_, open, lost));
  EXPECT_TRUE(strategy->prefer(plan_, threatened, redundant));
}

// A shuttle goes from home to x to serve two stops there; then the world
// takes its load away: it must go on to the depot and come back before
// serving (no road leads from home to the depot). The adapted guide gives
// both stops' at x to the trip back. Once the first stop has it (the bridge
// in the plan), the default strategy moves the second's range there in one
// decision: the relink to the step standing for the guide's trip back
// comes first, then the retraction.
TEST(RetractRangeShuttle, BestFirstRelinksToTheProducerItsGuideNames) {
  const bb::PlanningTask task = read_text(
      R"((define (domain shuttle)
           (:requirements :strips :typing)
           (:types place stop)
           (:predicates (at ?p - place) (loaded) (served ?s - stop) (stop-at ?s - stop ?p - place)
                        (road ?from ?to - place))
           (:action go :parameters (?from ?to - place)
             :precondition (and (at ?from) (road ?from ?to))
             :effect (and (at ?to) (not (at ?from))))
           (:action load :parameters () :precondition (at depot) :effect (loaded))
           (:action serve :parameters (?s - stop ?p - place)
             :precondition (and (at ?p) (loaded) (stop-at ?s ?p)) :effect (served ?s))
           (:constants depot - place)))",
      R"((define (problem two-stops) (:domain shuttle)
           (:objects home x - place a b - stop)
           (:init (at home) (loaded) (stop-at a x) (stop-at b x)
                  (road home x) (road x depot) (road depot x))
           (:goal (and (served a) (served b)))))");
  bb::Plan plan(task);
  const auto go = [&](const std::string& from, const std::string& to) {
    return *plan.add_primitive_step(action(task, "go"),
                                    std::vector<bb::VarId>{object(task, from), object(task, to)});
  };
  const auto serve = [&](const std::string& stop) {
    return *plan.add_primitive_step(action(task, "serve"),
                                    std::vector<bb::VarId>{object(task, stop), object(task, "x")});
  };
  const bb::StepId there = go("home", "x");
  const bb::StepId serve_a = serve("a"), serve_b = serve("b");
  link_to_world(plan, there);  // at home, road home x
  for (const bb::StepId s : {serve_a, serve_b}) {
    ASSERT_TRUE(plan.add_range(there, 0, s, 0));  // at x
    ASSERT_TRUE(plan.add_range(bb::kBeginStep, fact(plan, "loaded", {}), s, 1));
    ASSERT_TRUE(plan.add_range(bb::kBeginStep,
                               fact(plan, "stop-at", {s == serve_a ? "a" : "b", "x"}), s, 2));
  }
  ASSERT_TRUE(plan.add_range(serve_a, 0, bb::kEndStep, 0));
  ASSERT_TRUE(plan.add_range(serve_b, 0, bb::kEndStep, 1));
  ASSERT_TRUE(well_formed(plan));

  const ks::StrategyInfo info = best_first::best_first_info();
  const std::unique_ptr<ks::Strategy> strategy =
      best_first::best_first_factory()(ks::OptionValues::parse(info.name, info.options, {}));
  strategy->new_root(plan, ks::RootChange::kStart);
  ASSERT_LT(strategy->evaluate(plan, {}), 1e6);  // the plan follows its first guide
  world_removes(plan, "loaded", {});
  for (bb::RangeId r = 0; r < plan.range_count(); ++r) {
    if (plan.range_unsupported(r)) {
      ASSERT_TRUE(plan.remove_range(r));
    }
  }
  strategy->new_root(plan, ks::RootChange::kWorldChange);

  // The bridge, as the guide has it: to the depot, load, back to x; the
  // first stop takes its at x and its load from it.
  const bb::StepId away = go("x", "depot");
  const bb::StepId load = *plan.add_primitive_step(action(task, "load"), std::vector<bb::VarId>{});
  const bb::StepId back = go("depot", "x");
  ASSERT_TRUE(plan.add_range(there, 0, away, 0));
  ASSERT_TRUE(plan.add_range(bb::kBeginStep, fact(plan, "road", {"x", "depot"}), away, 1));
  ASSERT_TRUE(plan.add_range(bb::kBeginStep, fact(plan, "road", {"depot", "x"}), back, 1));
  ASSERT_TRUE(plan.add_range(away, 0, load, 0));
  ASSERT_TRUE(plan.add_range(away, 0, back, 0));
  for (const bb::RangeId r : plan.ranges_consumed_by(serve_a)) {
    if (plan.range_alive(r) && plan.range(r).precondition == 0) {
      ASSERT_TRUE(plan.remove_range(r));
    }
  }
  ASSERT_TRUE(plan.add_range(back, 0, serve_a, 0));
  ASSERT_TRUE(plan.add_range(load, 0, serve_a, 1));
  ASSERT_TRUE(plan.add_range(load, 0, serve_b, 1));
  ASSERT_LT(strategy->evaluate(plan, {}), 1e6);  // it follows the adapted guide
  const std::unique_ptr<ks::KnowledgeSource> retract = make_retract_range();
  const std::vector<ks::Flaw> flaws = detect_all(*retract, plan);
  // The second stop's at x from the first trip, threatened by the trip away.
  ASSERT_EQ(flaws.size(), 1u);
  EXPECT_EQ(flaws[0].key[0], serve_b);
  std::vector<ks::Fix> fixes = retract->fixes(plan, flaws[0]);
  const ks::FixedAgendaEntry contested_task{flaws[0],
                                            std::string(knowledge_sources::kContestedRange), fixes};
  strategy->order_fixes(plan, contested_task, fixes);
  ASSERT_EQ(fixes.size(), 3u);  // keep, retract, relink to the trip back
  EXPECT_EQ(fixes[0].kind, kRelink);
  EXPECT_EQ(fixes[0].data[1], back);
  EXPECT_EQ(fixes[1].kind, kRetract);
}

}  // namespace
}  // namespace ipem::plugins::testing

// Plan adaptation (plugins/best_first/plan_adaptation.h) and the guide it
// makes (plan_guide.h, adapted guides) on the one-arm blocks world: the
// plan's own steps replayed from the changed world, mended by a bridge, the
// steps the world made unnecessary dropped, executing steps kept in front.

#include "plugins/best_first/plan_adaptation.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <string>

#include "plugins/best_first/plan_guide.h"
#include "plugins/guides/ground_search.h"
#include "tests/plugins/execution_test_support.h"

namespace ipem::plugins::testing {
namespace {

using best_first::AdaptationLimits;
using best_first::AdaptedSequence;
using best_first::PlanGuide;
namespace gs = guides::ground;

// adapt_plan over a search space grounded for `plan` as the strategy's
// (what the executing steps will add included).
std::optional<AdaptedSequence> adapt_in_own_space(const bb::PlanningTask& task,
                                                  const bb::Plan& plan) {
  const std::unique_ptr<guides::SearchSpace> space = guides::SearchSpace::build(
      task, best_first::atoms_to_expect(plan), *best_first::ground_goals(plan));
  if (!space) return std::nullopt;
  return best_first::adapt_plan(plan, *space, {}, {}, AdaptationLimits{});
}

// pick-up a (s2), stack a b (s3), linked as retract_range_test.cc links
// them: r0-r2 from BEGIN to s2, r3 holding a, r4 clear b, r5 on a b to END.
class AdaptArm : public ::testing::Test {
 protected:
  void SetUp() override {
    const bb::VarId a = object(task_, "a"), b = object(task_, "b");
    pick_ = *plan_.add_primitive_step(action(task_, "pick-up"), std::vector<bb::VarId>{a});
    stack_ = *plan_.add_primitive_step(action(task_, "stack"), std::vector<bb::VarId>{a, b});
    link_to_world(plan_, pick_);
    ASSERT_TRUE(plan_.add_range(pick_, 0, stack_, 0));
    ASSERT_TRUE(plan_.add_range(bb::kBeginStep, fact(plan_, "clear", {"b"}), stack_, 1));
    ASSERT_TRUE(plan_.add_range(stack_, 0, bb::kEndStep, 0));
    ASSERT_TRUE(well_formed(plan_));
  }

  std::optional<AdaptedSequence> adapt() {
    const std::vector<bb::GroundAtom> cwd = best_first::atoms_to_expect(plan_);
    if (!space_ || !space_->covers(cwd)) {
      const std::optional<std::vector<guides::GroundGoal>> goals = best_first::ground_goals(plan_);
      EXPECT_TRUE(goals);
      space_ = guides::SearchSpace::build(task_, cwd, *goals);
      EXPECT_TRUE(space_);
      if (!space_) return std::nullopt;
    }
    return best_first::adapt_plan(plan_, *space_, {}, {}, AdaptationLimits{});
  }

  guides::GroundStep ground(const std::string& action_name, const std::vector<std::string>& args) {
    guides::GroundStep step{action(task_, action_name), {}};
    for (const std::string& arg : args) step.binding.push_back(object(task_, arg));
    return step;
  }

  void drop_c_on_a() {
    world_removes(plan_, "on-table", {"c"});
    world_removes(plan_, "clear", {"a"});
    world_adds(plan_, "on", {"c", "a"});
  }

  bb::PlanningTask task_ = read_example("blocks-arm/domain.pddl", "blocks-arm/stack-two.pddl");
  bb::Plan plan_{task_};
  std::unique_ptr<guides::SearchSpace> space_;
  bb::StepId pick_ = 0;
  bb::StepId stack_ = 0;
};

TEST_F(AdaptArm, AnUnchangedWorldKeepsThePlanAsItIs) {
  const std::optional<AdaptedSequence> adapted = adapt();
  ASSERT_TRUE(adapted);
  EXPECT_EQ(adapted->repair, AdaptedSequence::Repair::kNone);
  EXPECT_EQ(adapted->steps, (std::vector<guides::GroundStep>{ground("pick-up", {"a"}),
                                                             ground("stack", {"a", "b"})}));
  EXPECT_EQ(adapted->plan_steps, (std::vector<bb::StepId>{pick_, stack_}));
  EXPECT_TRUE(adapted->dropped.empty());
  // The plan follows it with both steps, nothing to undo.
  const PlanGuide guide(plan_, *adapted);
  const PlanGuide::Match match = guide.match(plan_);
  EXPECT_TRUE(match.follows);
  EXPECT_EQ(match.matched, 2u);
  EXPECT_EQ(match.to_undo, 0u);
}

TEST_F(AdaptArm, ABlockDroppedOnTheFirstBlockIsBridgedBeforeIt) {
  drop_c_on_a();
  const std::optional<AdaptedSequence> adapted = adapt();
  ASSERT_TRUE(adapted);
  EXPECT_EQ(adapted->repair, AdaptedSequence::Repair::kBridged);
  EXPECT_EQ(adapted->bridge_length, 2u);
  EXPECT_EQ(adapted->steps, (std::vector<guides::GroundStep>{
                                ground("unstack", {"c", "a"}), ground("put-down", {"c"}),
                                ground("pick-up", {"a"}), ground("stack", {"a", "b"})}));
  EXPECT_EQ(adapted->plan_steps,
            (std::vector<bb::StepId>{bb::kNoStep, bb::kNoStep, pick_, stack_}));
  EXPECT_TRUE(adapted->dropped.empty());

  // The plan follows it as soon as the broken range is gone; pick-up a's
  // arm-empty from BEGIN is an old range the guide gives put-down c: one
  // retraction to do. A new unstack supplying clear a stands for the
  // bridge's first step.
  const PlanGuide guide(plan_, *adapted);
  ASSERT_TRUE(plan_.remove_range(0));
  PlanGuide::Match match = guide.match(plan_);
  EXPECT_TRUE(match.follows);
  EXPECT_EQ(match.to_undo, 1u);
  EXPECT_FALSE(guide.old_range_agrees(plan_, 2));  // arm-empty to pick-up a
  EXPECT_TRUE(guide.old_range_agrees(plan_, 3));   // holding a to stack a b
  const bb::StepId unstack = *plan_.add_primitive_step(action(task_, "unstack"));
  ASSERT_TRUE(plan_.add_range(unstack, 1, pick_, 0));
  match = guide.match(plan_);
  EXPECT_TRUE(match.follows);
  EXPECT_EQ(match.matched, 3u);
  EXPECT_EQ(guide.position_of(unstack), 1);
  // unstack's own arm-empty from BEGIN is what the guide says.
  ASSERT_TRUE(plan_.add_range(bb::kBeginStep, fact(plan_, "arm-empty", {}), unstack, 2));
  EXPECT_TRUE(guide.match(plan_).follows);
  // The old range to pick-up a taken back and made again from BEGIN is a
  // range of the new world the guide does not have: the plan leaves it.
  ASSERT_TRUE(plan_.remove_range(2));
  EXPECT_EQ(guide.match(plan_).to_undo, 0u);
  ASSERT_TRUE(plan_.add_range(bb::kBeginStep, fact(plan_, "arm-empty", {}), pick_, 2));
  EXPECT_FALSE(guide.match(plan_).follows);
}

TEST_F(AdaptArm, WhatTheWorldDidIsDroppedFromThePlan) {
  // Someone put a on b: nothing is left to do.
  world_removes(plan_, "on-table", {"a"});
  world_removes(plan_, "clear", {"b"});
  world_adds(plan_, "on", {"a", "b"});
  const std::optional<AdaptedSequence> adapted = adapt();
  ASSERT_TRUE(adapted);
  EXPECT_EQ(adapted->repair, AdaptedSequence::Repair::kDropped);
  EXPECT_TRUE(adapted->steps.empty());
  EXPECT_EQ(adapted->dropped, (std::vector<bb::StepId>{pick_, stack_}));
  // Both steps still in the plan are work to undo (two excisions), and
  // END's range from stack a b is an old range the guide gives BEGIN.
  const PlanGuide guide(plan_, *adapted);
  EXPECT_TRUE(guide.drops(pick_));
  const PlanGuide::Match match = guide.match(plan_);
  EXPECT_TRUE(match.follows);
  EXPECT_EQ(match.to_undo, 3u);
}

TEST_F(AdaptArm, ExecutingStepsComeFirstWhateverHoldsOfTheirPreconditions) {
  ASSERT_TRUE(plan_.remove_range(0));
  ASSERT_TRUE(plan_.remove_range(1));
  ASSERT_TRUE(plan_.remove_range(2));
  ASSERT_TRUE(plan_.set_step_state(pick_, bb::StepState::kExecuting));
  // The arm is lifting a: the world already shows part of it.
  world_removes(plan_, "on-table", {"a"});
  world_removes(plan_, "arm-empty", {});
  const std::optional<AdaptedSequence> adapted = adapt();
  ASSERT_TRUE(adapted);
  EXPECT_EQ(adapted->repair, AdaptedSequence::Repair::kNone);
  EXPECT_EQ(adapted->plan_steps, (std::vector<bb::StepId>{pick_, stack_}));
}

TEST_F(AdaptArm, AStepThatCanNeverApplyAgainIsReplacedAndDropped) {
  // b was put on a: pick-up a needs a cleared first, and stack a b then
  // needs b off a and back: the old steps stay in another order.
  world_removes(plan_, "on-table", {"b"});
  world_removes(plan_, "clear", {"a"});
  world_adds(plan_, "on", {"b", "a"});
  const std::optional<AdaptedSequence> adapted = adapt();
  ASSERT_TRUE(adapted);
  EXPECT_NE(adapted->repair, AdaptedSequence::Repair::kNone);
  // Whatever it chose, the sequence reaches the goal from the new state.
  std::vector<bb::GroundAtom> cwd;
  for (bb::CwdFactId f = 0; f < plan_.cwd_slot_count(); ++f)
    if (plan_.cwd_fact_alive(f)) cwd.push_back(plan_.cwd_fact(f));
  guides::ground::State state = space_->state(cwd);
  for (const guides::GroundStep& step : adapted->steps) {
    const std::optional<std::uint32_t> a = space_->action(step.action, step.binding);
    ASSERT_TRUE(a);
    ASSERT_TRUE(guides::ground::applicable(space_->ground(), *a, state.data()));
    guides::ground::apply(space_->ground(), *a, state.data());
  }
  EXPECT_TRUE(guides::ground::is_goal(space_->goals(), state.data()));
  // Whichever window it bridged, the old steps are the plan's own: a bridge
  // that does pick-up a and stack a b again keeps those plan steps rather
  // than dropping them for twins.
  EXPECT_TRUE(adapted->dropped.empty());
  for (std::size_t i = 0; i < adapted->steps.size(); ++i) {
    if (adapted->steps[i] == ground("pick-up", {"a"})) {
      EXPECT_EQ(adapted->plan_steps[i], pick_);
    }
    if (adapted->steps[i] == ground("stack", {"a", "b"})) {
      EXPECT_EQ(adapted->plan_steps[i], stack_);
    }
  }
}

// No bridge within budget: the rest is planned again from the failing
// step, and that plan does both old steps again after clearing a, so they
// are kept, moved after its own steps, not dropped for twins.
// SearchSpace::estimate's relaxed plan applied as it is, which adaptation
// tries on every window before it searches.
class RelaxedBridge : public AdaptArm {
 protected:
  gs::Goals goals(const std::vector<bb::GroundAtom>& positive) {
    std::vector<std::uint32_t> atoms;
    for (const bb::GroundAtom& a : positive) atoms.push_back(*space_->atom(a));
    return gs::make_goals(space_->ground(), atoms, {});
  }
  gs::State state_now() { return space_->state(best_first::atoms_to_expect(plan_)); }
  std::vector<guides::GroundStep> steps(const std::vector<std::uint32_t>& actions) {
    std::vector<guides::GroundStep> out;
    for (const std::uint32_t a : actions) out.push_back(space_->step(a));
    return out;
  }
};

TEST_F(RelaxedBridge, AOneStepDetourIsTheRelaxedPlan) {
  drop_c_on_a();
  ASSERT_TRUE(adapt());  // builds the space over the changed world
  const guides::SearchSpace::Estimate clear_a =
      space_->estimate(state_now(), goals({atom(task_, "clear", {"a"})}));
  EXPECT_EQ(clear_a.h, 1u);  // unstack c a
  ASSERT_TRUE(clear_a.bridge);
  EXPECT_EQ(steps(*clear_a.bridge),
            (std::vector<guides::GroundStep>{ground("unstack", {"c", "a"})}));
}

TEST_F(RelaxedBridge, ARelaxedPlanThatDoesNotApplyGivesNoBridge) {
  drop_c_on_a();
  ASSERT_TRUE(adapt());
  // unstack c a, then pick-up a: the relaxed plan forgets that unstack
  // takes the arm, which pick-up needs empty; put-down c is missing.
  const guides::SearchSpace::Estimate holding_a =
      space_->estimate(state_now(), goals({atom(task_, "holding", {"a"})}));
  EXPECT_NE(holding_a.h, gs::FfHeuristic::kInfinite);
  EXPECT_FALSE(holding_a.bridge);
  // Goals that hold already: no step at all.
  const guides::SearchSpace::Estimate on_c_a =
      space_->estimate(state_now(), goals({atom(task_, "on", {"c", "a"})}));
  EXPECT_EQ(on_c_a.h, 0u);
  ASSERT_TRUE(on_c_a.bridge);
  EXPECT_TRUE(on_c_a.bridge->empty());
}

TEST_F(RelaxedBridge, SeveralGoalSetsInOneExplorationAreEstimatedAsEachAlone) {
  drop_c_on_a();
  ASSERT_TRUE(adapt());
  const std::vector<gs::Goals> sets = {
      goals({atom(task_, "holding", {"a"})}),
      goals({atom(task_, "clear", {"a"})}),
      goals({atom(task_, "on", {"a", "b"})}),
      goals({atom(task_, "on", {"c", "a"})}),
      goals({atom(task_, "on", {"a", "c"}), atom(task_, "on", {"b", "a"})}),
      goals({atom(task_, "clear", {"a"}), atom(task_, "holding", {"b"})}),
  };
  const gs::State state = state_now();
  const std::vector<guides::SearchSpace::Estimate> together = space_->estimates(state, sets);
  ASSERT_EQ(together.size(), sets.size());
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const guides::SearchSpace::Estimate alone = space_->estimate(state, sets[i]);
    EXPECT_EQ(together[i].h, alone.h) << "goal set " << i;
    EXPECT_EQ(together[i].bridge, alone.bridge) << "goal set " << i;
    if (together[i].bridge) {
      // A bridge applies from the state, step by step, and reaches its goals.
      gs::State reached = state;
      for (const std::uint32_t a : *together[i].bridge) {
        ASSERT_TRUE(gs::applicable(space_->ground(), a, reached.data())) << "goal set " << i;
        gs::apply(space_->ground(), a, reached.data());
      }
      EXPECT_TRUE(gs::is_goal(sets[i], reached.data())) << "goal set " << i;
    }
  }
}

TEST_F(AdaptArm, ARestPlannedAgainKeepsTheOldStepsItRedoes) {
  world_removes(plan_, "on-table", {"b"});
  world_removes(plan_, "clear", {"a"});
  world_adds(plan_, "on", {"b", "a"});
  AdaptationLimits limits;
  limits.bridge_expansions = 0;  // no bridge: the tail planned again
  const std::vector<bb::GroundAtom> cwd = best_first::atoms_to_expect(plan_);
  space_ = guides::SearchSpace::build(task_, cwd, *best_first::ground_goals(plan_));
  ASSERT_TRUE(space_);
  const std::optional<AdaptedSequence> adapted =
      best_first::adapt_plan(plan_, *space_, {}, {}, limits);
  ASSERT_TRUE(adapted);
  ASSERT_EQ(adapted->steps.size(), adapted->plan_steps.size());
  std::size_t kept = 0;
  for (std::size_t i = 0; i < adapted->steps.size(); ++i) {
    if (adapted->plan_steps[i] == bb::kNoStep) continue;
    ++kept;
    EXPECT_EQ(adapted->steps[i], adapted->plan_steps[i] == pick_ ? ground("pick-up", {"a"})
                                                                 : ground("stack", {"a", "b"}));
  }
  EXPECT_EQ(kept, 2u);
  EXPECT_TRUE(adapted->dropped.empty());
  EXPECT_EQ(adapted->repair, AdaptedSequence::Repair::kReplanned);
  EXPECT_EQ(adapted->steps.size(), 4u);
}

// Indexed places: a tower a-b-c-d-e-f built after g goes onto h, then i
// onto the free place q. A third party moves h onto q: the last step fails,
// six steps in. Near it, q is freed only by taking g off h, moving h and
// putting g back (three steps); at the front, before g goes onto h, moving
// h off q again is one.
TEST(AdaptPlaces, AnObjectMovedUnderAStepFarDownThePlanIsMovedBackFirst) {
  const bb::PlanningTask task = read_text(
      R"((define (domain blocks)
           (:requirements :strips :typing :negative-preconditions :equality)
           (:types block location - place)
           (:predicates (on ?b - block ?p - place) (clear ?p - place))
           (:action move
             :parameters (?b - block ?from - place ?to - place)
             :precondition (and (on ?b ?from) (clear ?b) (clear ?to)
                                (not (= ?b ?to)) (not (= ?from ?to)))
             :effect (and (on ?b ?to) (clear ?from) (not (on ?b ?from)) (not (clear ?to))))))",
      R"((define (problem far-down) (:domain blocks)
           (:objects a b c d e f g h i - block p1 p2 p3 p4 p5 p6 p7 p8 p9 q z - location)
           (:init (on a p1) (on b p2) (on c p3) (on d p4) (on e p5) (on f p6) (on g p7)
                  (on h p8) (on i p9) (clear a) (clear b) (clear c) (clear d) (clear e)
                  (clear f) (clear g) (clear h) (clear i) (clear q) (clear z))
           (:goal (and (on g h) (on b a) (on c b) (on d c) (on e d) (on f e) (on i q)))))");
  bb::Plan plan(task);
  const std::vector<bb::StepId> steps = {
      add_move(plan, "g", "p7", "h"), add_move(plan, "b", "p2", "a"),
      add_move(plan, "c", "p3", "b"), add_move(plan, "d", "p4", "c"),
      add_move(plan, "e", "p5", "d"), add_move(plan, "f", "p6", "e"),
      add_move(plan, "i", "p9", "q")};
  for (std::size_t i = 1; i < steps.size(); ++i)
    ASSERT_TRUE(plan.add_order(steps[i - 1], steps[i]));
  world_removes(plan, "on", {"h", "p8"});
  world_removes(plan, "clear", {"q"});
  world_adds(plan, "on", {"h", "q"});
  world_adds(plan, "clear", {"p8"});

  const std::optional<AdaptedSequence> adapted = adapt_in_own_space(task, plan);
  ASSERT_TRUE(adapted);
  EXPECT_EQ(adapted->repair, AdaptedSequence::Repair::kBridged);
  EXPECT_EQ(adapted->bridge_length, 1u);
  ASSERT_EQ(adapted->steps.size(), steps.size() + 1);
  EXPECT_EQ(adapted->steps[0].action, action(task, "move"));
  EXPECT_EQ(adapted->steps[0].binding[0], object(task, "h"));
  EXPECT_EQ(adapted->steps[0].binding[1], object(task, "q"));
  std::vector<bb::StepId> expected_steps = {bb::kNoStep};
  expected_steps.insert(expected_steps.end(), steps.begin(), steps.end());
  EXPECT_EQ(adapted->plan_steps, expected_steps);
  EXPECT_TRUE(adapted->dropped.empty());
}

// One arm: b onto c, then a onto d, in that order. A third party puts a on
// b. The cheapest sequence does a first: unstack a b, stack a d, pick-up b,
// stack b c, four steps where the old ones were, three of them the plan's
// own actions. The plan orders pick-up b before stack a d, though, so a
// sequence that keeps both plan steps in the new order is one no partial
// plan can follow: a step the bridge does again keeps its plan step only
// where the plan's orders let it stand.
TEST(AdaptArmOrders, ABridgeKeepsAPlanStepOnlyWhereItsOrdersAllow) {
  std::ifstream domain_file(example("blocks-arm/domain.pddl"));
  const std::string domain((std::istreambuf_iterator<char>(domain_file)),
                           std::istreambuf_iterator<char>());
  const bb::PlanningTask task = read_text(domain, R"((define (problem a-first) (:domain blocks-arm)
    (:objects a b c d - block)
    (:init (on-table a) (on-table b) (on-table c) (on-table d)
           (clear a) (clear b) (clear c) (clear d) (arm-empty))
    (:goal (and (on b c) (on a d)))))");
  bb::Plan plan(task);
  const auto add = [&](const std::string& name, const std::vector<std::string>& args) {
    std::vector<bb::VarId> vars;
    for (const std::string& arg : args) vars.push_back(object(task, arg));
    const std::optional<bb::StepId> step = plan.add_primitive_step(action(task, name), vars);
    EXPECT_TRUE(step) << name;
    return step.value_or(bb::kNoStep);
  };
  const std::vector<bb::StepId> steps = {add("pick-up", {"b"}), add("stack", {"b", "c"}),
                                         add("pick-up", {"a"}), add("stack", {"a", "d"})};
  for (std::size_t i = 1; i < steps.size(); ++i)
    ASSERT_TRUE(plan.add_order(steps[i - 1], steps[i]));
  world_removes(plan, "on-table", {"a"});
  world_removes(plan, "clear", {"b"});
  world_adds(plan, "on", {"a", "b"});

  const std::optional<AdaptedSequence> adapted = adapt_in_own_space(task, plan);
  ASSERT_TRUE(adapted);
  // Whatever it keeps, the kept steps stand in an order the plan allows.
  for (std::size_t i = 0; i < adapted->plan_steps.size(); ++i) {
    for (std::size_t j = i + 1; j < adapted->plan_steps.size(); ++j) {
      const bb::StepId earlier = adapted->plan_steps[i], later = adapted->plan_steps[j];
      if (earlier == bb::kNoStep || later == bb::kNoStep) continue;
      EXPECT_FALSE(plan.necessarily_before(later, earlier))
          << "s" << later << " is ordered before s" << earlier;
    }
  }
  EXPECT_TRUE(PlanGuide(plan, *adapted).match(plan).follows);
}

TEST(AdaptHierarchical, AnHtnPlanIsNotAdapted) {
  const bb::PlanningTask task =
      read_example("transport/domain.hddl", "transport/two-packages.hddl");
  bb::Plan plan(task);
  std::vector<bb::GroundAtom> cwd(task.problem.init.begin(), task.problem.init.end());
  std::unique_ptr<guides::SearchSpace> space = guides::SearchSpace::build(task, cwd, {});
  ASSERT_TRUE(space);
  EXPECT_FALSE(best_first::adapt_plan(plan, *space, {}, {}, AdaptationLimits{}));
}

}  // namespace
}  // namespace ipem::plugins::testing

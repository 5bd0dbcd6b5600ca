// The state-space guide on a goal with variables (the paper's Figure 1,
// goal (and (on a c) (exists (?x - ublock ?y - rplace) (on ?x ?y)))): the
// forward search tries the goal's instances in its goal test and says which
// one it reached; the plan guide makes END stand for that instance.

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "plugins/best_first/plan_guide.h"
#include "plugins/common/grounding.h"
#include "plugins/guides/forward_search.h"
#include "tests/plugins/plugin_test_support.h"

namespace ipem::plugins::testing {
namespace {

using best_first::PlanGuide;
using Outcome = guides::ForwardSearchResult::Outcome;

class GoalVariablesGuide : public ::testing::Test {
 protected:
  bb::PlanningTask task_ = read_example("figure1/domain.pddl", "figure1/problem.pddl");
  guides::LiftedGoal goal_{task_.problem.goal_parameters, &task_.problem.goal};

  // The state after `plan` from init (deletes first, then adds).
  std::set<bb::GroundAtom> run(const std::vector<guides::GroundStep>& plan) const {
    std::set<bb::GroundAtom> state(task_.problem.init.begin(), task_.problem.init.end());
    for (const guides::GroundStep& step : plan) {
      const bb::ActionSchema& action = task_.domain.actions[step.action];
      for (const bool positive : {false, true})
        for (const bb::Literal& effect : action.effects) {
          if (effect.positive != positive) continue;
          bb::GroundAtom atom;
          common::ground_atom(effect.atom, step.binding, atom);
          if (positive)
            state.insert(atom);
          else
            state.erase(atom);
        }
    }
    return state;
  }
  bb::GroundAtom on(const std::string& b, const std::string& p) const {
    return {predicate(task_, "on"), {object(task_, b), object(task_, p)}};
  }
};

TEST_F(GoalVariablesGuide, TheSearchFindsThePapersPlanAndTheInstanceItReaches) {
  const guides::ForwardSearchResult found =
      guides::forward_search(task_, task_.problem.init, goal_);
  ASSERT_EQ(found.outcome, Outcome::kFound);
  EXPECT_EQ(found.plan.size(), 2u);
  ASSERT_EQ(found.goal_binding.size(), 2u);
  EXPECT_EQ(found.goal_binding[0], object(task_, "u2"));  // u1 cannot move
  const std::set<bb::GroundAtom> end = run(found.plan);
  EXPECT_TRUE(end.contains(on("a", "c")));
  const std::string place =
      task_.domain.symbols.name(task_.problem.objects[found.goal_binding[1]].name);
  EXPECT_TRUE(place == "r1" || place == "r2" || place == "r3") << place;
  EXPECT_TRUE(end.contains(on("u2", place)));
}

TEST_F(GoalVariablesGuide, AGoalThatHoldsAtTheStartNeedsNoStep) {
  std::vector<bb::GroundAtom> start = task_.problem.init;
  start.push_back(on("u1", "r3"));
  start.push_back(on("a", "c"));
  const guides::ForwardSearchResult found = guides::forward_search(task_, start, goal_);
  ASSERT_EQ(found.outcome, Outcome::kFound);
  EXPECT_TRUE(found.plan.empty());
  EXPECT_EQ(found.goal_binding,
            (std::vector<bb::ObjectId>{object(task_, "u1"), object(task_, "r3")}));
}

TEST_F(GoalVariablesGuide, NoReachableInstanceExhaustsAtOnce) {
  // Nothing can ever stand on u1: it is never clear.
  bb::Condition on_u1;
  on_u1.literals = {
      {{predicate(task_, "on"), {bb::Term::parameter(0), bb::Term::constant(object(task_, "u1"))}},
       true}};
  const std::vector<bb::Parameter> x{task_.problem.goal_parameters[0]};
  const guides::ForwardSearchResult found =
      guides::forward_search(task_, task_.problem.init, guides::LiftedGoal{x, &on_u1});
  EXPECT_EQ(found.outcome, Outcome::kExhausted);
  EXPECT_EQ(found.expansions, 0u);
}

TEST_F(GoalVariablesGuide, EndStandsForTheGuidesInstance) {
  bb::Plan plan(task_);
  const std::optional<PlanGuide> guide = best_first::make_plan_guide(plan, {});
  ASSERT_TRUE(guide.has_value());
  EXPECT_EQ(guide->size(), 2u);
  EXPECT_EQ(guide->needed(), 2u);
  EXPECT_TRUE(guide->match(plan).follows);

  // END's u-block bound to u1, which the guide does not move: off the guide.
  const std::size_t mark = plan.mark();
  ASSERT_TRUE(plan.codesignate(plan.args(bb::kEndStep)[0], object(task_, "u1")));
  EXPECT_FALSE(guide->match(plan).follows);
  plan.undo_to(mark);

  // A mover supporting (on ?x ?y) stands for the guide's move of u2.
  const bb::StepId mover = *plan.add_primitive_step(action(task_, "move"));
  ASSERT_TRUE(plan.add_range(mover, 0, bb::kEndStep, 1));
  const PlanGuide::Match m = guide->match(plan);
  EXPECT_TRUE(m.follows);
  EXPECT_EQ(m.matched, 1u);
}

TEST(GoalVariablesGuideHtn, AHierarchicalProblemWithGoalVariablesGetsNoGuide) {
  const bb::PlanningTask task = read_text(
      "(define (domain d) (:requirements :hierarchy :typing) (:types thing) (:predicates (done ?x "
      "- thing)) (:task finish :parameters ()) (:method m :parameters (?x - thing) :task (finish) "
      ":subtasks (mark ?x)) (:action mark :parameters (?x - thing) :effect (done ?x)))",
      "(define (problem p) (:domain d) (:objects o - thing) (:htn :subtasks (finish)) (:init) "
      "(:goal (exists (?x - thing) (done ?x))))");
  const bb::Plan plan(task);
  EXPECT_EQ(plan.args(bb::kEndStep).size(), 1u);
  EXPECT_FALSE(best_first::make_plan_guide(plan, {}).has_value());
}

}  // namespace
}  // namespace ipem::plugins::testing

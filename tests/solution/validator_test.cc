// The sequential validator: closed-world semantics, every kind of violation
// with its exact verdict, the trace of --verbose and hand-built plans that
// no reader would produce.
#include <gtest/gtest.h>

#include <sstream>

#include "tests/solution/solution_test_support.h"

namespace ipem::solution {
namespace {

using namespace testing;
namespace bb = ipem::blackboard;

TEST(Validator, AcceptsTheExamplePlans) {
  EXPECT_EQ(verdict_of_file(sussman(), "blocks/sussman.plan"), "valid");
  EXPECT_EQ(
      verdict_of_file(load("blocks/domain.pddl", "blocks/figure1.pddl"), "blocks/figure1.plan"),
      "valid");
  EXPECT_EQ(verdict_of_file(load("blocks/domain.pddl", "blocks/figure1-baby.pddl"),
                            "blocks/figure1-baby.plan"),
            "valid");
}

TEST(Validator, ReportsTheFirstBrokenStep) {
  const bb::PlanningTask task = sussman();
  EXPECT_EQ(verdict_of_file(task, "blocks/sussman-clobbered.plan"),
            "plan is not valid: step 2 (move c a t3): precondition (clear c) does not hold");
  EXPECT_EQ(verdict_of_file(task, "blocks/sussman-goal-missed.plan"),
            "plan is not valid: goal (on a b) does not hold at the end of the plan");
  EXPECT_EQ(verdict_of_file(task, "blocks/sussman-self.plan"),
            "plan is not valid: step 1 (move c a c): precondition (not (= c c)) does not hold");
  EXPECT_EQ(verdict_of_file(task, "blocks/sussman-wrong-type.plan"),
            "plan is not valid: step 1 (move t1 a t3): argument t1 does not fit ?b - block");
  EXPECT_EQ(verdict(task, "(move c a t3)\n(move a t2 c)\n"),
            "plan is not valid: step 2 (move a t2 c): precondition (on a t2) does not hold");
  EXPECT_EQ(verdict(task, ""),
            "plan is not valid: goal (on a b) does not hold at the end of the plan");
}

// Negative preconditions and goals, equality goals, and an action that
// deletes and adds the same atom.
constexpr const char* kLightsDomain = R"(
(define (domain lights)
  (:requirements :strips :negative-preconditions :equality)
  (:predicates (on ?x) (broken ?x))
  (:action switch-on :parameters (?x)
    :precondition (and (not (on ?x)) (not (broken ?x))) :effect (on ?x))
  (:action switch-off :parameters (?x) :precondition (on ?x) :effect (not (on ?x)))
  (:action flip :parameters (?x ?y) :precondition (not (= ?x ?y))
    :effect (and (not (on ?x)) (on ?x) (not (on ?y)))))
)";

bb::PlanningTask lights(const std::string& goal) {
  return pddl::read_strings(kLightsDomain,
                            "(define (problem p) (:domain lights) (:objects l1 l2 l3)"
                            " (:init (on l2) (broken l3)) (:goal " +
                                goal + "))");
}

TEST(Validator, ClosedWorldSemantics) {
  const bb::PlanningTask task = lights("(and (on l1) (not (on l2)) (not (= l1 l2)))");
  EXPECT_EQ(verdict(task, "(switch-on l1)\n(switch-off l2)\n"), "valid");
  EXPECT_EQ(
      verdict(task, "(switch-on l3)\n"),
      "plan is not valid: step 1 (switch-on l3): precondition (not (broken l3)) does not hold");
  EXPECT_EQ(verdict(task, "(switch-on l2)\n"),
            "plan is not valid: step 1 (switch-on l2): precondition (not (on l2)) does not hold");
  EXPECT_EQ(verdict(task, "(switch-off l1)\n"),
            "plan is not valid: step 1 (switch-off l1): precondition (on l1) does not hold");
  EXPECT_EQ(verdict(task, "(switch-on l1)\n"),
            "plan is not valid: goal (not (on l2)) does not hold at the end of the plan");
  // Deletes first, then adds: (on l1) ends true although flip also deletes it.
  EXPECT_EQ(verdict(task, "(flip l1 l2)\n"), "valid");
  EXPECT_EQ(verdict(task, "(flip l1 l1)\n"),
            "plan is not valid: step 1 (flip l1 l1): precondition (not (= l1 l1)) does not hold");
  EXPECT_EQ(verdict(lights("(= l1 l2)"), ""), "plan is not valid: goal (= l1 l2) does not hold");
  EXPECT_EQ(verdict(lights("(not (= l1 l2))"), ""), "valid");
}

TEST(Validator, VerboseTracesEveryStateChange) {
  const bb::PlanningTask task = lights("(on l1)");
  std::ostringstream trace;
  const Verdict result =
      validate(task, read_plan(task, "(switch-on l1)\n(flip l1 l2)\n(switch-off l1)\n"), {&trace});
  EXPECT_EQ(result.str(), "plan is not valid: goal (on l1) does not hold at the end of the plan");
  EXPECT_EQ(trace.str(),
            "initial state: 2 facts\n"
            "step 1 (switch-on l1)\n"
            "  + (on l1)\n"
            "step 2 (flip l1 l2)\n"
            "  - (on l2)\n"
            "step 3 (switch-off l1)\n"
            "  - (on l1)\n");
}

TEST(Validator, RefusesPlansOfTheWrongKind) {
  SolutionPlan hierarchical;
  hierarchical.hierarchical = true;
  EXPECT_EQ(validate(sussman(), hierarchical).str(),
            "plan is not valid: the plan has a decomposition, but the problem has no initial task "
            "network");
  EXPECT_EQ(validate(two_packages(), SolutionPlan{}).str(),
            "plan is not valid: the problem has an initial task network, but the plan has no "
            "decomposition");
}

TEST(Validator, RefusesHandBuiltStepsThatNameNothing) {
  const bb::PlanningTask task = sussman();
  SolutionPlan plan;
  plan.steps = {{0, 7, {}}};
  EXPECT_EQ(validate(task, plan).str(),
            "plan is not valid: step 1: names no action of the domain (action id 7)");
  plan.steps = {{0, 0, {1, 2}}};
  EXPECT_EQ(validate(task, plan).str(),
            "plan is not valid: step 1: action move takes 3 arguments, found 2");
  plan.steps = {{0, 0, {1, 2, 40}}};
  EXPECT_EQ(validate(task, plan).str(),
            "plan is not valid: step 1: argument 3 is not an object of the problem");
}

}  // namespace
}  // namespace ipem::solution

// The validator on goals with variables (PDDL `exists` in the goal): a plan
// achieves the goal when some assignment of objects fitting the variables'
// types, and satisfying the goal's (in)equalities, makes every goal literal
// true at the end; otherwise the verdict names the nearest miss.
#include <gtest/gtest.h>

#include <string>

#include "tests/solution/solution_test_support.h"

namespace ipem::solution {
namespace {

using namespace testing;
namespace bb = ipem::blackboard;

bb::PlanningTask figure1() { return load("figure1/domain.pddl", "figure1/problem.pddl"); }

TEST(GoalVariablesValidator, AcceptsThePapersPlanAndItsVariants) {
  const bb::PlanningTask task = figure1();
  EXPECT_EQ(verdict(task, "(move a b c)\n(move u2 t5 r1)\n"), "valid");
  EXPECT_EQ(verdict(task, "(move u2 t5 r3)\n(move a b c)\n"), "valid");
  // u2 reaches r2 by way of r1: only the final state counts.
  EXPECT_EQ(verdict(task, "(move u2 t5 r1)\n(move u2 r1 r2)\n(move a b c)\n"), "valid");
}

TEST(GoalVariablesValidator, RefusesWhenNoAssignmentWorks) {
  const bb::PlanningTask task = figure1();
  // A ground conjunct is told as a ground goal's is.
  EXPECT_EQ(verdict(task, "(move u2 t5 r1)\n"),
            "plan is not valid: goal (on a c) does not hold at the end of the plan");
  // No u-block on r: the nearest miss binds the first variable, then fails.
  EXPECT_EQ(verdict(task, "(move a b c)\n"),
            "plan is not valid: no objects for the goal variables ?x - ublock, ?y - rplace "
            "make the goal hold at the end of the plan (nearest: ?x = u1, ?y = r1, where goal "
            "(on u1 r1) does not hold)");
  // A plain block on r is not a u-block.
  EXPECT_EQ(verdict(task, "(move a b c)\n(move d t3 r2)\n"),
            "plan is not valid: no objects for the goal variables ?x - ublock, ?y - rplace "
            "make the goal hold at the end of the plan (nearest: ?x = u1, ?y = r1, where goal "
            "(on u1 r1) does not hold)");
}

// Equalities and negative literals over goal variables, and a block whose
// variable no object fits.
constexpr const char* kDomain = R"(
(define (domain lights)
  (:requirements :strips :typing :negative-preconditions :equality :existential-preconditions)
  (:types lamp switch)
  (:predicates (on ?x - lamp) (wired ?s - switch ?x - lamp))
  (:action switch-on :parameters (?x - lamp) :precondition (not (on ?x)) :effect (on ?x)))
)";

bb::PlanningTask lights(const std::string& goal) {
  return pddl::read_strings(kDomain,
                            "(define (problem p) (:domain lights) (:objects l1 l2 l3 - lamp s1 - "
                            "switch) (:init (on l1) (wired s1 l2) (wired s1 l3)) (:goal " +
                                goal + "))");
}

TEST(GoalVariablesValidator, RespectsTheGoalsEqualities) {
  const bb::PlanningTask two_lamps =
      lights("(exists (?x ?y - lamp) (and (on ?x) (on ?y) (not (= ?x ?y))))");
  EXPECT_EQ(verdict(two_lamps, "(switch-on l3)\n"), "valid");
  EXPECT_EQ(verdict(two_lamps, ""),
            "plan is not valid: no objects for the goal variables ?x - lamp, ?y - lamp make the "
            "goal hold at the end of the plan (nearest: ?x = l1, ?y = l1, where goal "
            "(not (= l1 l1)) does not hold)");
  const bb::PlanningTask pinned = lights("(exists (?x - lamp) (and (on ?x) (= ?x l2)))");
  EXPECT_EQ(verdict(pinned, "(switch-on l3)\n"),
            "plan is not valid: no objects for the goal variables ?x - lamp make the goal hold "
            "at the end of the plan (nearest: ?x = l1, where goal (= l1 l2) does not hold)");
  EXPECT_EQ(verdict(pinned, "(switch-on l2)\n"), "valid");
}

TEST(GoalVariablesValidator, NegativeLiteralsAndTwoBlocks) {
  // Some lamp wired to s1 is off, and some lamp is on: two blocks.
  const bb::PlanningTask task = lights(
      "(and (exists (?x - lamp) (and (wired s1 ?x) (not (on ?x)))) (exists (?x - lamp) (on ?x)))");
  EXPECT_EQ(verdict(task, "(switch-on l2)\n"), "valid");
  EXPECT_EQ(verdict(task, "(switch-on l2)\n(switch-on l3)\n"),
            "plan is not valid: no objects for the goal variables ?x - lamp, ?x - lamp make the "
            "goal hold at the end of the plan (nearest: ?x = l1, where goal (wired s1 l1) does "
            "not hold)");
}

TEST(GoalVariablesValidator, AVariableNoObjectFits) {
  const bb::PlanningTask task =
      pddl::read_strings(kDomain,
                         "(define (problem p) (:domain lights) (:objects l1 - lamp) (:init)"
                         " (:goal (exists (?s - switch) (wired ?s l1))))");
  EXPECT_EQ(verdict(task, ""), "plan is not valid: no object fits the goal variable ?s - switch");
}

}  // namespace
}  // namespace ipem::solution

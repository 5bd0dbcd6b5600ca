// The goal's existential blocks: `(:goal (exists (VARS) GD))` and `exists`
// among the top-level conjuncts, read into Problem::goal_parameters; every
// other place of `exists` stays refused.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pddl/reader.h"
#include "test_support.h"

namespace ipem::pddl {
namespace {

namespace bb = ipem::blackboard;
using testing::example;
using testing::name_of;
using testing::problem_error;
using T = bb::Term;

const std::string kDomain =
    "(define (domain d) (:requirements :typing :existential-preconditions)"
    " (:types block location - place ublock - block rplace - location)"
    " (:predicates (on ?b - block ?p - place) (clear ?p - place)))";

std::string problem_with_goal(const std::string& goal) {
  return "(define (problem p) (:domain d) (:objects a - block u1 u2 - ublock t1 - location"
         " r1 r2 - rplace) (:init (clear a)) (:goal " +
         goal + "))";
}

bb::PlanningTask read_goal(const std::string& goal) {
  return read_strings(kDomain, problem_with_goal(goal), "d.pddl", "p.pddl");
}

// "p.pddl:1:COL: " for the first `needle` of the problem text, `skip`
// characters into it.
std::string at(const std::string& goal, const std::string& needle, std::size_t skip = 0) {
  const std::string text = problem_with_goal(goal);
  const auto pos = text.find(needle);
  EXPECT_NE(pos, std::string::npos) << needle;
  return "p.pddl:1:" + std::to_string(pos + 1 + skip) + ": ";
}

std::string goal_error(const std::string& goal) {
  return problem_error(kDomain, problem_with_goal(goal));
}

std::vector<std::string> variable_names(const bb::PlanningTask& task) {
  std::vector<std::string> names;
  for (const bb::Parameter& p : task.problem.goal_parameters)
    names.push_back(name_of(task.domain, p.name));
  return names;
}

TEST(GoalExists, ReadsTheFigure1Problem) {
  const bb::PlanningTask task =
      read_files(example("figure1/domain.pddl"), example("figure1/problem.pddl"));
  const bb::Domain& d = task.domain;
  const bb::Problem& p = task.problem;
  EXPECT_TRUE(d.requirements.existential_preconditions);
  ASSERT_EQ(variable_names(task), (std::vector<std::string>{"x", "y"}));
  auto type_of = [&](std::size_t i) {
    return name_of(d, d.types[p.goal_parameters[i].type.alternatives.at(0)].name);
  };
  EXPECT_EQ(type_of(0), "ublock");
  EXPECT_EQ(type_of(1), "rplace");
  const bb::PredicateId on = 0;
  const bb::ObjectId a = 0, c = 2;
  EXPECT_EQ(p.goal.literals,
            (std::vector<bb::Literal>{{{on, {T::constant(a), T::constant(c)}}, true},
                                      {{on, {T::parameter(0), T::parameter(1)}}, true}}));
  EXPECT_TRUE(p.goal.equalities.empty());
}

TEST(GoalExists, TheWholeGoalMayBeOneBlockWithEqualities) {
  const bb::PlanningTask task =
      read_goal("(exists (?x - ublock ?y - rplace) (and (on ?x ?y) (not (= ?y r1)) (= ?x ?x)))");
  const bb::Problem& p = task.problem;
  EXPECT_EQ(variable_names(task), (std::vector<std::string>{"x", "y"}));
  ASSERT_EQ(p.goal.literals.size(), 1u);
  EXPECT_EQ(p.goal.literals[0].atom.args, (std::vector<T>{T::parameter(0), T::parameter(1)}));
  const bb::ObjectId r1 = 4;
  EXPECT_EQ(p.goal.equalities,
            (std::vector<bb::Equality>{{T::parameter(1), T::constant(r1), false},
                                       {T::parameter(0), T::parameter(0), true}}));
}

TEST(GoalExists, ANameReusedByTwoBlocksIsTwoVariables) {
  const bb::PlanningTask task =
      read_goal("(and (exists (?x - block) (clear ?x)) (and (exists (?x - ublock) (on ?x t1))))");
  const bb::Problem& p = task.problem;
  EXPECT_EQ(variable_names(task), (std::vector<std::string>{"x", "x"}));
  ASSERT_EQ(p.goal.literals.size(), 2u);
  EXPECT_EQ(p.goal.literals[0].atom.args, (std::vector<T>{T::parameter(0)}));
  EXPECT_EQ(p.goal.literals[1].atom.args, (std::vector<T>{T::parameter(1), T::constant(3)}));
}

TEST(GoalExists, AnInnerBlockHidesAnOuterVariableOfTheSameName) {
  const bb::PlanningTask task = read_goal(
      "(exists (?x - block ?z - place) (and (clear ?z) (exists (?x - rplace) (on a ?x))"
      " (on ?x ?z)))");
  const bb::Problem& p = task.problem;
  EXPECT_EQ(variable_names(task), (std::vector<std::string>{"x", "z", "x"}));
  ASSERT_EQ(p.goal.literals.size(), 3u);
  EXPECT_EQ(p.goal.literals[0].atom.args, (std::vector<T>{T::parameter(1)}));
  EXPECT_EQ(p.goal.literals[1].atom.args, (std::vector<T>{T::constant(0), T::parameter(2)}));
  EXPECT_EQ(p.goal.literals[2].atom.args, (std::vector<T>{T::parameter(0), T::parameter(1)}));
}

TEST(GoalExists, RequirementsAreAcceptedButNotDemanded) {
  for (const std::string requirement :
       {":existential-preconditions", ":quantified-preconditions", ""}) {
    const std::string domain =
        "(define (domain d) (:requirements :strips " + requirement + ") (:predicates (clear ?p)))";
    const std::string problem = "(define (problem p) (:domain d) (:requirements " + requirement +
                                ") (:objects a) (:init) (:goal (exists (?x) (clear ?x))))";
    const bb::PlanningTask task = read_strings(domain, problem, "d.pddl", "p.pddl");
    EXPECT_EQ(task.problem.goal_parameters.size(), 1u) << requirement;
    EXPECT_EQ(task.domain.requirements.existential_preconditions, !requirement.empty());
  }
}

TEST(GoalExists, AGroundGoalHasNoVariables) {
  const bb::PlanningTask task = read_goal("(and (on a t1) (exists () (clear a)))");
  EXPECT_TRUE(task.problem.goal_parameters.empty());
  EXPECT_EQ(task.problem.goal.literals.size(), 2u);
}

TEST(GoalExists, RefusesExistsBelowTheTopLevel) {
  for (const std::string goal : {"(not (exists (?x - block) (clear ?x)))",
                                 "(and (clear a) (not (exists (?x - block) (clear ?x))))"}) {
    EXPECT_EQ(goal_error(goal), at(goal, "(exists", 1) +
                                    "unsupported construct 'exists' (existential quantification)");
  }
  const std::string either = "(or (exists (?x - block) (clear ?x)) (clear a))";
  EXPECT_EQ(goal_error(either), at(either, "(or", 1) + "unsupported construct 'or' (disjunction)");
}

TEST(GoalExists, RefusesExistsInActionPreconditions) {
  const std::string domain =
      "(define (domain d) (:requirements :existential-preconditions) (:predicates (p ?x))"
      " (:action a :parameters () :precondition (exists (?x) (p ?x)) :effect ()))";
  const std::string problem = "(define (problem p) (:domain d) (:init) (:goal ()))";
  EXPECT_EQ(problem_error(domain, problem),
            "d.pddl:1:" + std::to_string(domain.find("(exists") + 2) +
                ": unsupported construct 'exists' (existential quantification)");
  // The example file says so too (tests/pddl/error_cases_test.cc).
  EXPECT_EQ(
      testing::read_error_of([] { read_domain_file(example("errors/unsupported_exists.pddl")); }),
      example("errors/unsupported_exists.pddl") +
          ":8:36: unsupported construct 'exists' (existential quantification)");
}

TEST(GoalExists, RefusesAnUnknownType) {
  const std::string goal = "(exists (?x - pyramid) (clear ?x))";
  EXPECT_EQ(goal_error(goal), at(goal, "pyramid") + "undefined type 'pyramid'");
}

TEST(GoalExists, RefusesUndeclaredVariables) {
  const std::string inside = "(exists (?x - block) (on ?x ?z))";
  EXPECT_EQ(goal_error(inside), at(inside, "?z") + "undefined variable '?z'");
  const std::string outside = "(and (exists (?x - block) (clear ?x)) (clear ?x))";
  EXPECT_EQ(goal_error(outside), at(outside, "?x)) (clear ?x", 12) +
                                     "variables are not allowed in a goal outside 'exists', "
                                     "found '?x'");
}

TEST(GoalExists, TypeChecksAsActionPreconditionsDo) {
  const std::string goal = "(exists (?x - location) (on ?x t1))";
  EXPECT_EQ(goal_error(goal), at(goal, "?x t1") +
                                  "variable '?x' of type 'location' does not fit parameter 1 of "
                                  "'on' (expected 'block')");
}

TEST(GoalExists, RefusesMalformedBlocks) {
  const std::string no_body = "(exists (?x - block))";
  EXPECT_EQ(goal_error(no_body),
            at(no_body, "exists") + "'exists' takes a variable list and a formula, found 1");
  const std::string no_list = "(exists ?x (clear ?x))";
  EXPECT_EQ(goal_error(no_list),
            at(no_list, "?x") + "expected a parameter list such as '(?x - block)', found '?x'");
  const std::string twice = "(exists (?x ?x - block) (clear ?x))";
  EXPECT_EQ(goal_error(twice), at(twice, "?x - block") + "duplicate parameter '?x'");
}

}  // namespace
}  // namespace ipem::pddl

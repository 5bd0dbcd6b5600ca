// END of a goal with variables (Problem::goal_parameters, PDDL `exists`):
// one fresh typed variable per goal variable, the goal's literals over them,
// the goal's (in)equalities posted on them; and everything that names or
// checks END still works.
#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "blackboard/plan.h"
#include "blackboard/plan_graph.h"
#include "blackboard/well_formed.h"
#include "plan_fixture.h"

namespace ipem::blackboard {
namespace {

using namespace blocks;

// The blocks task with the goal (exists (?x - block ?y - location)
// (and (on ?x ?y) (clear ?x) (not (= ?x a)))).
PlanningTask lifted_goal_task(bool htn = false) {
  PlanningTask task = make_blocks_task(htn);
  Domain& d = task.domain;
  Problem& p = task.problem;
  p.goal_parameters = {{d.symbols.intern("x"), type(kBlock)},
                       {d.symbols.intern("y"), type(kLocation)}};
  p.goal.literals = {literal(kOn, {param(0), param(1)}), literal(kClear, {param(0)})};
  p.goal.equalities = {{param(0), constant(kA), false}};
  return task;
}

class PlanGoalVariablesTest : public ::testing::Test {
 protected:
  PlanningTask task_ = lifted_goal_task();
  Plan plan_{task_};
};

TEST_F(PlanGoalVariablesTest, EndHasOneTypedVariablePerGoalVariable) {
  const std::span<const VarId> args = plan_.args(kEndStep);
  ASSERT_EQ(args.size(), 2u);
  const VarId x = args[0];
  const VarId y = args[1];
  EXPECT_GE(x, plan_.bindings().object_count());
  EXPECT_NE(x, y);
  EXPECT_EQ(plan_.variable_origin(x), (std::pair<StepId, std::uint32_t>{kEndStep, 0}));
  EXPECT_EQ(plan_.variable_origin(y), (std::pair<StepId, std::uint32_t>{kEndStep, 1}));
  ASSERT_NE(plan_.variable_type(x), nullptr);
  EXPECT_EQ(plan_.variable_type(x)->alternatives, (std::vector<TypeId>{kBlock}));
  EXPECT_EQ(plan_.variable_type(y)->alternatives, (std::vector<TypeId>{kLocation}));

  const std::span<const PlanLiteral> goals = plan_.preconditions(kEndStep);
  ASSERT_EQ(goals.size(), 2u);
  EXPECT_EQ(std::vector<VarId>(goals[0].args.begin(), goals[0].args.end()),
            (std::vector<VarId>{x, y}));
  EXPECT_EQ(std::vector<VarId>(goals[1].args.begin(), goals[1].args.end()),
            (std::vector<VarId>{x}));
  EXPECT_TRUE(plan_.effects(kEndStep).empty());

  // (not (= ?x a)) is a separation nobody owns; ?x may still be b or c.
  EXPECT_FALSE(plan_.bindings().can_denote(x, kA));
  EXPECT_TRUE(plan_.bindings().can_denote(x, kB));
  EXPECT_FALSE(plan_.bindings().can_denote(x, kT));  // a table is no block
  EXPECT_TRUE(plan_.bindings().can_denote(y, kT));
  ASSERT_EQ(plan_.constraints().size(), 1u);
  EXPECT_FALSE(plan_.constraints()[0].equal);
  EXPECT_EQ(plan_.constraints()[0].owner, kNoOwner);
  EXPECT_TRUE(plan_.events().empty());
  EXPECT_TRUE(check_well_formed(plan_).empty());
}

TEST_F(PlanGoalVariablesTest, NamesAndDumpShowEndsVariables) {
  const std::string x = "?x" + std::to_string(plan_.args(kEndStep)[0]);
  const std::string y = "?x" + std::to_string(plan_.args(kEndStep)[1]);
  EXPECT_EQ(plan_.step_name(kEndStep), "END(" + x + ", " + y + ")");
  EXPECT_EQ(plan_.step_name(kBeginStep), "BEGIN");
  const std::string dump = plan_.dump();
  EXPECT_NE(dump.find("s1 END(" + x + ", " + y + ") end"), std::string::npos) << dump;
  EXPECT_NE(dump.find(x + ": " + x + " | domain b c"), std::string::npos) << dump;
  std::ostringstream dot;
  write_dot(plan_, dot);
  EXPECT_NE(dot.str().find("s1 END(" + x + ", " + y + ")"), std::string::npos) << dot.str();
  EXPECT_EQ(topological_order(plan_), (std::vector<StepId>{kBeginStep, kEndStep}));
}

TEST_F(PlanGoalVariablesTest, ARangeFromTheCwdBindsTheGoalVariables) {
  const std::size_t mark = plan_.mark();
  const std::string before = plan_.dump();
  const std::optional<CwdFactId> on_c_a = plan_.find_cwd_fact({kOn, {kC, kA}});
  const std::optional<CwdFactId> clear_c = plan_.find_cwd_fact({kClear, {kC}});
  ASSERT_TRUE(on_c_a && clear_c);
  ASSERT_TRUE(plan_.add_range(kBeginStep, *on_c_a, kEndStep, 0));
  ASSERT_TRUE(plan_.add_range(kBeginStep, *clear_c, kEndStep, 1));
  EXPECT_EQ(plan_.step_name(kEndStep), "END(c, a)");
  EXPECT_TRUE(check_well_formed(plan_).empty());
  // (on a t) would make ?x = a, which the goal's inequality forbids.
  const std::optional<CwdFactId> on_a_t = plan_.find_cwd_fact({kOn, {kA, kT}});
  plan_.undo_to(mark);
  EXPECT_EQ(plan_.dump(), before);
  EXPECT_FALSE(plan_.add_range(kBeginStep, *on_a_t, kEndStep, 0));
  EXPECT_EQ(plan_.dump(), before);
}

TEST_F(PlanGoalVariablesTest, WellFormednessChecksEndsArgumentTypes) {
  // A constant node of the wrong type (a table) put in ?x's place by force.
  Plan broken{task_};
  PlanTestAccess::set_argument(broken, kEndStep, 0, kT);
  const std::string y = "?x" + std::to_string(broken.args(kEndStep)[1]);
  EXPECT_EQ(check_well_formed(broken),
            (std::vector<std::string>{"binding: argument 1 (?x) of s1 END(t, " + y +
                                      ") is bound to t, which does not fit its type"}));
}

TEST(PlanGoalVariables, AGroundGoalKeepsABareEnd) {
  const PlanningTask task = make_blocks_task();
  const Plan plan(task);
  EXPECT_TRUE(plan.args(kEndStep).empty());
  EXPECT_EQ(plan.step_name(kEndStep), "END");
  EXPECT_TRUE(plan.constraints().empty());
}

TEST(PlanGoalVariables, HtnProblemsWithAGoalKeepWorking) {
  const PlanningTask task = lifted_goal_task(true);
  const Plan plan(task);
  ASSERT_EQ(plan.args(kEndStep).size(), 2u);
  ASSERT_EQ(plan.network_variables().size(), 1u);
  EXPECT_EQ(plan.variable_origin(plan.network_variables()[0]),
            (std::pair<StepId, std::uint32_t>{kNoStep, 0}));
  EXPECT_EQ(plan.network_steps().size(), 2u);
  EXPECT_TRUE(plan.events().empty());
  EXPECT_TRUE(check_well_formed(plan).empty());
}

TEST(PlanGoalVariables, RefusesGoalsItCannotRepresent) {
  PlanningTask no_object = lifted_goal_task();
  no_object.problem.goal_parameters[1].type = type(kGripper);
  EXPECT_THROW(Plan{no_object}, std::invalid_argument);

  PlanningTask unsatisfiable = lifted_goal_task();
  unsatisfiable.problem.goal.equalities.push_back({param(0), constant(kT), true});
  EXPECT_THROW(Plan{unsatisfiable}, std::invalid_argument);

  PlanningTask dangling = lifted_goal_task();
  dangling.problem.goal.literals[1].atom.args[0] = param(2);
  EXPECT_THROW(Plan{dangling}, std::invalid_argument);
}

}  // namespace
}  // namespace ipem::blackboard

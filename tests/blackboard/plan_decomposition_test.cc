// Decomposition links (expand) and the initial HTN network.
#include <gtest/gtest.h>

#include <stdexcept>

#include "blackboard/plan.h"
#include "blackboard/well_formed.h"
#include "tests/blackboard/plan_fixture.h"

namespace ipem::blackboard {
namespace {

using namespace blocks;

class PlanDecompositionTest : public ::testing::Test {
 protected:
  PlanningTask task_ = make_blocks_task();
  Plan plan_{task_};
};

TEST_F(PlanDecompositionTest, ExpandHandsTheCompoundsOrdersToItsChildren) {
  const std::vector<VarId> a_to_b = {kA, kB};
  const StepId move = *plan_.add_compound_step(kMove, a_to_b);
  const StepId before = *plan_.add_primitive_step(kSense);
  const StepId after = *plan_.add_primitive_step(kSense);
  ASSERT_TRUE(plan_.add_order(before, move));
  ASSERT_TRUE(plan_.add_order(move, after));
  EXPECT_TRUE(plan_.preconditions(move).empty());
  EXPECT_TRUE(plan_.effects(move).empty());

  const std::vector<VarId> pick_args = {plan_.args(move)[0], kFreshVariable};
  const StepId pick = *plan_.add_primitive_step(kPick, pick_args);
  const std::vector<VarId> put_args = {plan_.args(move)[0], plan_.args(move)[1]};
  const StepId put = *plan_.add_primitive_step(kPut, put_args);
  ASSERT_TRUE(plan_.add_order(pick, put));

  const std::size_t mark = plan_.mark();
  EXPECT_FALSE(plan_.expand(move, kMoveMethod, {put, pick}));  // subtask kinds differ
  EXPECT_FALSE(plan_.expand(move, kMoveMethod, {pick}));
  EXPECT_FALSE(plan_.expand(move, kStayMethod, {pick, put}));
  EXPECT_FALSE(plan_.expand(pick, kMoveMethod, {pick, put}));
  EXPECT_FALSE(plan_.expand(move, 9, {}));
  EXPECT_EQ(plan_.mark(), mark);

  ASSERT_TRUE(plan_.expand(move, kMoveMethod, {pick, put}));
  EXPECT_EQ(kinds_since(plan_, mark),
            (std::vector<EventKind>{EventKind::kOrderAdded, EventKind::kOrderAdded,
                                    EventKind::kOrderAdded, EventKind::kOrderAdded,
                                    EventKind::kStepExpanded}));
  EXPECT_EQ(plan_.events().back().method, kMoveMethod);
  EXPECT_FALSE(plan_.alive(move));
  EXPECT_TRUE(plan_.expanded(move));
  EXPECT_EQ(plan_.expansion_method(move), kMoveMethod);
  EXPECT_EQ(std::vector<StepId>(plan_.children(move).begin(), plan_.children(move).end()),
            (std::vector<StepId>{pick, put}));
  EXPECT_EQ(plan_.parent(pick), move);
  EXPECT_EQ(plan_.parent(before), kNoStep);
  EXPECT_FALSE(plan_.expansion_method(pick).has_value());
  for (StepId child : {pick, put}) {
    EXPECT_TRUE(plan_.necessarily_before(before, child));
    EXPECT_TRUE(plan_.necessarily_before(child, after));
  }
  EXPECT_FALSE(plan_.remove_step(move));
  EXPECT_FALSE(plan_.expand(move, kMoveMethod, {pick, put}));
  EXPECT_TRUE(check_well_formed(plan_).empty());
  EXPECT_NE(plan_.dump().find("s2 move(a, b) compound unexecuted expanded by m-move into s5 s6"),
            std::string::npos)
      << plan_.dump();
}

TEST_F(PlanDecompositionTest, ExpandRefusesChildrenThatWouldCloseACycle) {
  const StepId move = *plan_.add_compound_step(kMove);
  const StepId later = *plan_.add_primitive_step(kSense);
  ASSERT_TRUE(plan_.add_order(move, later));
  const StepId pick = *plan_.add_primitive_step(kPick);
  const StepId put = *plan_.add_primitive_step(kPut);
  ASSERT_TRUE(plan_.add_order(later, put));  // put cannot also precede `later`
  const std::string before = plan_.dump();
  const std::size_t mark = plan_.mark();
  EXPECT_FALSE(plan_.expand(move, kMoveMethod, {pick, put}));
  EXPECT_EQ(plan_.mark(), mark);
  EXPECT_EQ(plan_.dump(), before);
  // A method without subtasks just takes the compound out.
  EXPECT_TRUE(plan_.expand(move, kStayMethod, {}));
  EXPECT_FALSE(plan_.alive(move));
  EXPECT_TRUE(check_well_formed(plan_).empty());
}

TEST(PlanConstruction, HtnNetworkBecomesStepsBetweenBeginAndEnd) {
  const PlanningTask task = make_blocks_task(true);
  const Plan plan(task);
  ASSERT_EQ(plan.network_steps().size(), 2u);
  const StepId first = plan.network_steps()[0];
  const StepId second = plan.network_steps()[1];
  EXPECT_EQ(plan.kind(first), StepKind::kCompound);
  EXPECT_EQ(plan.schema(second), blocks::kMove);
  EXPECT_TRUE(plan.necessarily_before(first, second));
  EXPECT_TRUE(plan.necessarily_before(kBeginStep, first));
  EXPECT_TRUE(plan.necessarily_before(second, kEndStep));
  ASSERT_EQ(plan.network_variables().size(), 1u);
  const VarId p = plan.network_variables()[0];
  EXPECT_EQ(plan.variable_origin(p), (std::pair<StepId, std::uint32_t>{kNoStep, 0}));
  EXPECT_TRUE(plan.bindings().necessarily_codesignate(plan.args(second)[0], p));
  EXPECT_FALSE(plan.bindings().possibly_codesignate(p, blocks::kC));
  EXPECT_EQ(plan.step_name(first), "move(a, b)");
  EXPECT_TRUE(plan.events().empty());
  EXPECT_TRUE(check_well_formed(plan).empty());
}

TEST(PlanConstruction, RefusesProblemsItCannotRepresent) {
  PlanningTask lifted_goal = make_blocks_task();
  lifted_goal.problem.goal.literals[0].atom.args[0] = param(0);
  EXPECT_THROW(Plan{lifted_goal}, std::invalid_argument);

  PlanningTask false_goal = make_blocks_task();
  false_goal.problem.goal.equalities = {{constant(blocks::kA), constant(blocks::kB), true}};
  EXPECT_THROW(Plan{false_goal}, std::invalid_argument);

  PlanningTask cyclic = make_blocks_task(true);
  cyclic.problem.htn.orderings.push_back({1, 0});
  EXPECT_THROW(Plan{cyclic}, std::invalid_argument);

  PlanningTask inconsistent = make_blocks_task(true);
  inconsistent.problem.htn.constraints.push_back({param(0), constant(blocks::kC), true});
  EXPECT_THROW(Plan{inconsistent}, std::invalid_argument);

  PlanningTask bad_fact = make_blocks_task();
  bad_fact.problem.init.push_back({blocks::kOn, {blocks::kA}});
  EXPECT_THROW(Plan{bad_fact}, std::invalid_argument);
}

}  // namespace
}  // namespace ipem::blackboard

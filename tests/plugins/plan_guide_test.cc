// The best-first strategy's guide (plugins/best_first/plan_guide.h) on the
// Sussman anomaly: which partial plans follow a sequential plan's causal
// structure and which leave it.

#include "plugins/best_first/plan_guide.h"

#include <gtest/gtest.h>

#include "tests/plugins/plugin_test_support.h"

namespace ipem::plugins::testing {
namespace {

using best_first::PlanGuide;

class GuideSussman : public ::testing::Test {
 protected:
  bb::PlanningTask task_ = read_example("blocks/domain.pddl", "blocks/sussman.pddl");
  bb::Plan plan_{task_};
  bb::ActionId move_ = action(task_, "move");

  guides::GroundStep move(const std::string& b, const std::string& from, const std::string& to) {
    return {move_, {object(task_, b), object(task_, from), object(task_, to)}};
  }
  // The optimal plan: c off a, b onto c, a onto b.
  PlanGuide guide() {
    return PlanGuide(plan_, {move("c", "a", "t3"), move("b", "t2", "c"), move("a", "t1", "b")});
  }
  // move(?b, ?from, ?to) supporting goal `goal` (on(?b, ?to)) of END.
  bb::StepId add_mover(std::uint32_t goal) {
    const bb::StepId step = *plan_.add_primitive_step(move_);
    EXPECT_TRUE(plan_.add_range(step, 0, bb::kEndStep, goal));
    return step;
  }
};

TEST_F(GuideSussman, TheEmptyPlanFollowsAndAllThreeStepsAreNeeded) {
  const PlanGuide g = guide();
  EXPECT_EQ(g.size(), 3u);
  EXPECT_EQ(g.needed(), 3u);
  const PlanGuide::Match m = g.match(plan_);
  EXPECT_TRUE(m.follows);
  EXPECT_EQ(m.matched, 0u);
}

TEST_F(GuideSussman, StepsSupportingTheGoalsStandForTheirAchievers) {
  const PlanGuide g = guide();
  add_mover(0);  // on(a, b): the guide's third step
  EXPECT_TRUE(g.match(plan_).follows);
  EXPECT_EQ(g.match(plan_).matched, 1u);
  add_mover(1);  // on(b, c): the second
  const PlanGuide::Match m = g.match(plan_);
  EXPECT_TRUE(m.follows);
  EXPECT_EQ(m.matched, 2u);
}

TEST_F(GuideSussman, AnOrderingAgainstTheSequenceLeavesTheGuide) {
  const PlanGuide g = guide();
  const bb::StepId a_onto_b = add_mover(0);          // guide step 3
  const bb::StepId b_onto_c = add_mover(1);          // guide step 2
  ASSERT_TRUE(plan_.add_order(b_onto_c, a_onto_b));  // as in the sequence
  EXPECT_TRUE(g.match(plan_).follows);
  bb::Plan reversed{task_};
  const bb::StepId first = *reversed.add_primitive_step(move_);
  ASSERT_TRUE(reversed.add_range(first, 0, bb::kEndStep, 0));
  const bb::StepId second = *reversed.add_primitive_step(move_);
  ASSERT_TRUE(reversed.add_range(second, 0, bb::kEndStep, 1));
  ASSERT_TRUE(reversed.add_order(first, second));  // a onto b before b onto c
  EXPECT_FALSE(g.match(reversed).follows);
}

TEST_F(GuideSussman, BindingsThatCannotDenoteTheGuideStepLeaveIt) {
  const PlanGuide g = guide();
  const bb::StepId a_onto_b = add_mover(0);
  // The guide moves a from t1; binding ?from to c contradicts it.
  ASSERT_TRUE(plan_.codesignate(plan_.args(a_onto_b)[1], object(task_, "c")));
  EXPECT_FALSE(g.match(plan_).follows);
}

TEST_F(GuideSussman, AStepStandingForNoGuideStepLeavesIt) {
  const PlanGuide g = guide();
  add_mover(0);
  // A step that supports nothing stands for no guide step.
  ASSERT_TRUE(plan_.add_primitive_step(move_).has_value());
  EXPECT_FALSE(g.match(plan_).follows);
}

TEST_F(GuideSussman, TheGuideIsSearchedFromTheCwd) {
  const std::optional<PlanGuide> g = best_first::make_plan_guide(plan_, {});
  ASSERT_TRUE(g.has_value());
  EXPECT_GE(g->size(), g->needed());
  EXPECT_GE(g->needed(), 3u);
  EXPECT_TRUE(g->match(plan_).follows);
}

TEST(Guide, NoGuideWithoutRoomToSearch) {
  const bb::PlanningTask blocks = read_example("blocks/domain.pddl", "blocks/sussman.pddl");
  const bb::Plan plan{blocks};
  EXPECT_FALSE(
      best_first::make_plan_guide(plan, guides::ForwardSearchLimits::at_most(0, 0)).has_value());
}

// On an HTN problem the guide is a decomposition: the initial network
// follows it, and so does its expansion by the method the decomposition
// chose, while another method leaves it.
TEST(Guide, AHierarchicalPlanFollowsTheDecompositionsMethods) {
  const bb::PlanningTask task =
      read_example("transport/domain.hddl", "transport/two-packages.hddl");
  bb::Plan plan{task};
  const std::optional<PlanGuide> g = best_first::make_plan_guide(plan, {});
  ASSERT_TRUE(g.has_value());
  EXPECT_GT(g->needed(), plan.network_steps().size());
  const PlanGuide::Match root = g->match(plan);
  EXPECT_TRUE(root.follows);
  EXPECT_EQ(root.matched, 0u);

  const std::unique_ptr<ks::KnowledgeSource> expand = make_expand();
  const std::vector<ks::Flaw> flaws = detect_all(*expand, plan);
  ASSERT_FALSE(flaws.empty());
  const std::vector<ks::Fix> fixes = expand->fixes(plan, flaws[0]);
  std::size_t following = 0;
  for (const ks::Fix& fix : fixes) {
    const std::size_t mark = plan.mark();
    if (!expand->apply(plan, flaws[0], fix)) continue;
    const PlanGuide::Match m = g->match(plan);
    if (m.follows) {
      ++following;
      EXPECT_GE(m.matched, 1u);  // the expansion and the primitive steps it adds
    }
    plan.undo_to(mark);
  }
  // The decomposition took exactly one of the methods.
  EXPECT_EQ(following, 1u);
}

}  // namespace
}  // namespace ipem::plugins::testing

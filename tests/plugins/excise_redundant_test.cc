// excise-redundant (paper 3.3.5): steps that produce for no range are
// excised, unexecuted and outside task networks only.

#include <gtest/gtest.h>

#include "blackboard/method_preconditions.h"
#include "tests/plugins/execution_test_support.h"

namespace ipem::plugins::testing {
namespace {

using excise_redundant::kExcise;

// On Figure 1: s2 move(a, b, c) produces on(a, c) for END (r0) and consumes
// on(a, b) from s3 move(a, r2, b) (r1); s4 move(u2, t5, r1) produces for
// nothing.
class ExciseRedundantFigure1 : public ::testing::Test {
 protected:
  void SetUp() override {
    a_onto_c_ = add_move(plan_, "a", "b", "c");
    feeder_ = add_move(plan_, "a", "r2", "b");
    idle_ = add_move(plan_, "u2", "t5", "r1");
    ASSERT_TRUE(plan_.add_range(a_onto_c_, 0, bb::kEndStep, 0));
    ASSERT_TRUE(plan_.add_range(feeder_, 0, a_onto_c_, 0));
    ASSERT_TRUE(well_formed(plan_));
  }

  bb::PlanningTask task_ = read_example("blocks/domain.pddl", "blocks/figure1.pddl");
  bb::Plan plan_{task_};
  std::unique_ptr<ks::KnowledgeSource> excise_ = make_excise_redundant();
  bb::StepId a_onto_c_ = 0;
  bb::StepId feeder_ = 0;
  bb::StepId idle_ = 0;
};

TEST_F(ExciseRedundantFigure1, InfoDeclaresTheFlawClassAndFix) {
  const ks::KnowledgeSourceInfo& info = excise_->info();
  EXPECT_EQ(info.name, "excise-redundant");
  EXPECT_EQ(info.version, "1.0");
  EXPECT_EQ(info.flaw_class, "redundant-action");
  EXPECT_EQ(info.fix_kinds, std::vector<std::string>{"excise"});
  EXPECT_TRUE(info.options.empty());
  EXPECT_TRUE(bb::mask_contains(info.triggers, bb::EventKind::kRangeRemoved));
}

TEST_F(ExciseRedundantFigure1, OnlyAStepProducingForNoRangeIsAFlaw) {
  EXPECT_EQ(detect_all(*excise_, plan_), std::vector<ks::Flaw>{flaw(idle_)});
  EXPECT_EQ(excise_->describe(plan_, flaw(idle_)), "redundant action s4 move(u2, t5, r1)");
  EXPECT_TRUE(excise_->fixes(plan_, flaw(a_onto_c_)).empty());
  EXPECT_FALSE(excise_->apply(plan_, flaw(feeder_), ks::Fix{kExcise, {feeder_}}));
}

TEST_F(ExciseRedundantFigure1, ExecutingAndTimedOutStepsAreLeftAlone) {
  ASSERT_TRUE(plan_.set_step_state(idle_, bb::StepState::kExecuting));
  EXPECT_TRUE(detect_all(*excise_, plan_).empty());  // still predicting its effects
  ASSERT_TRUE(plan_.set_step_state(idle_, bb::StepState::kTimedOut));
  EXPECT_TRUE(detect_all(*excise_, plan_).empty());  // excise-timed-out's flaw
}

TEST_F(ExciseRedundantFigure1, ExcisionCanMakeTheProducersRedundantInTurn) {
  const ks::Flaw redundant = flaw(a_onto_c_);
  ASSERT_TRUE(plan_.remove_range(0));  // on(a, c) no longer needed by END
  EXPECT_EQ(detect_all(*excise_, plan_), (std::vector<ks::Flaw>{redundant, flaw(idle_)}));
  const std::vector<ks::Fix> fixes = excise_->fixes(plan_, redundant);
  ASSERT_EQ(summarize(fixes, 1), (FixSummary{{kExcise, a_onto_c_}}));
  EXPECT_TRUE(fixes[0].backtrackable);  // a planning decision
  apply_and_undo(*excise_, plan_, redundant, fixes[0], [&] {
    EXPECT_FALSE(plan_.alive(a_onto_c_));
    EXPECT_FALSE(plan_.range_alive(1));
    EXPECT_EQ(detect_all(*excise_, plan_), (std::vector<ks::Flaw>{flaw(feeder_), flaw(idle_)}));
    EXPECT_FALSE(excise_->apply(plan_, redundant, fixes[0]));  // spent
  });
  expect_split_detection_agrees(*excise_, plan_);
}

TEST(ExciseRedundantDinner, TaskNetworkAndSyntheticStepsAreMandatory) {
  const bb::PlanningTask task = read_example("dinner/domain.hddl", "dinner/sandy.hddl");
  bb::Plan plan(task);
  const auto excise = make_excise_redundant();
  const auto expand = make_expand();
  // s2 dinner-with(sandy) is the network's step; its expansion's ask, get
  // and dine produce for no range, yet the decomposition needs them.
  const ks::Flaw dinner = flaw(2);
  ASSERT_TRUE(expand->apply(plan, dinner, expand->fixes(plan, dinner).at(0)));
  ASSERT_EQ(plan.children(2).size(), 3u);
  EXPECT_TRUE(plan.ranges_produced_by(plan.children(2)[0]).empty());
  EXPECT_TRUE(detect_all(*excise, plan).empty());
  // A method-precondition step (its `__` name), even outside any network,
  // exists to consume, never to produce.
  const std::optional<bb::ActionId> check =
      blackboard::method_precondition_action(task.domain, method(task, "m-get-pizza"));
  ASSERT_TRUE(check);
  ASSERT_TRUE(plan.add_primitive_step(*check));
  EXPECT_TRUE(detect_all(*excise, plan).empty());
  // A step of a declared action added by planning is not mandatory.
  const bb::StepId extra = *plan.add_primitive_step(action(task, "dress-up"));
  EXPECT_EQ(detect_all(*excise, plan), std::vector<ks::Flaw>{flaw(extra)});
  expect_split_detection_agrees(*excise, plan);
}

}  // namespace
}  // namespace ipem::plugins::testing

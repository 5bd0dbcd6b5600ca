// excise-timed-out (paper 3.3.3) on Figure 1 of the paper: an executed move
// stays in the plan, predicting its effects, until it times out; then it is
// excised with its ranges.

#include <gtest/gtest.h>

#include "tests/plugins/execution_test_support.h"

namespace ipem::plugins::testing {
namespace {

using excise_timed_out::kExcise;

// s2 move(a, b, c) linked to the CWD (r0..r2) and producing on(a, c) for
// END (r3); s3 move(u2, t5, r1) producing on(u2, r1) for END (r4).
class ExciseTimedOutFigure1 : public ::testing::Test {
 protected:
  void SetUp() override {
    a_onto_c_ = add_move(plan_, "a", "b", "c");
    u2_onto_r1_ = add_move(plan_, "u2", "t5", "r1");
    ASSERT_EQ(link_to_world(plan_, a_onto_c_).size(), 3u);
    ASSERT_TRUE(plan_.add_range(a_onto_c_, 0, bb::kEndStep, 0));
    ASSERT_TRUE(plan_.add_range(u2_onto_r1_, 0, bb::kEndStep, 1));
  }

  bb::PlanningTask task_ = read_example("blocks/domain.pddl", "blocks/figure1.pddl");
  bb::Plan plan_{task_};
  std::unique_ptr<ks::KnowledgeSource> excise_ = make_excise_timed_out();
  bb::StepId a_onto_c_ = 0;
  bb::StepId u2_onto_r1_ = 0;
};

TEST_F(ExciseTimedOutFigure1, InfoDeclaresTheFlawClassAndFix) {
  const ks::KnowledgeSourceInfo& info = excise_->info();
  EXPECT_EQ(info.name, "excise-timed-out");
  EXPECT_EQ(info.version, "1.0");
  EXPECT_EQ(info.flaw_class, "timed-out-action");
  EXPECT_EQ(info.fix_kinds, std::vector<std::string>{"excise"});
  EXPECT_TRUE(info.options.empty());
  EXPECT_TRUE(bb::mask_contains(info.triggers, bb::EventKind::kStepStateChanged));
}

TEST_F(ExciseTimedOutFigure1, OnlyATimedOutStepIsAFlaw) {
  EXPECT_TRUE(detect_all(*excise_, plan_).empty());
  ASSERT_TRUE(plan_.set_step_state(a_onto_c_, bb::StepState::kExecuting));
  EXPECT_TRUE(detect_all(*excise_, plan_).empty());  // still predicting its effects
  ASSERT_TRUE(plan_.set_step_state(a_onto_c_, bb::StepState::kTimedOut));
  EXPECT_EQ(detect_all(*excise_, plan_), std::vector<ks::Flaw>{flaw(a_onto_c_)});
  EXPECT_EQ(excise_->describe(plan_, flaw(a_onto_c_)), "timed-out action s2 move(a, b, c)");
  // An unexecuted step offers nothing and cannot be excised this way.
  EXPECT_TRUE(excise_->fixes(plan_, flaw(u2_onto_r1_)).empty());
  EXPECT_FALSE(excise_->apply(plan_, flaw(u2_onto_r1_), ks::Fix{kExcise, {u2_onto_r1_}}));
}

TEST_F(ExciseTimedOutFigure1, ExcisionRemovesTheStepAndItsRanges) {
  ASSERT_TRUE(plan_.set_step_state(a_onto_c_, bb::StepState::kExecuting));
  ASSERT_TRUE(plan_.set_step_state(a_onto_c_, bb::StepState::kTimedOut));
  const ks::Flaw timed_out = flaw(a_onto_c_);
  const std::vector<ks::Fix> fixes = excise_->fixes(plan_, timed_out);
  ASSERT_EQ(summarize(fixes, 1), (FixSummary{{kExcise, a_onto_c_}}));
  EXPECT_FALSE(fixes[0].backtrackable);  // the time-out happened in the world
  apply_and_undo(*excise_, plan_, timed_out, fixes[0], [&] {
    EXPECT_FALSE(plan_.alive(a_onto_c_));
    for (bb::RangeId r : {0u, 1u, 2u, 3u}) EXPECT_FALSE(plan_.range_alive(r)) << r;
    EXPECT_TRUE(plan_.range_alive(4));
    EXPECT_TRUE(detect_all(*excise_, plan_).empty());
    // Its goal on(a, c) needs support again (the paper's Figure 1:iv).
    EXPECT_TRUE(contains(detect_all(*make_reduce(), plan_), flaw(bb::kEndStep, 0)));
    EXPECT_FALSE(excise_->apply(plan_, timed_out, fixes[0]));  // spent
  });
}

TEST_F(ExciseTimedOutFigure1, SplitDetectionFindsEachFlawOnce) {
  for (bb::StepId step : {a_onto_c_, u2_onto_r1_}) {
    ASSERT_TRUE(plan_.set_step_state(step, bb::StepState::kExecuting));
    ASSERT_TRUE(plan_.set_step_state(step, bb::StepState::kTimedOut));
  }
  EXPECT_EQ(detect_all(*excise_, plan_),
            (std::vector<ks::Flaw>{flaw(a_onto_c_), flaw(u2_onto_r1_)}));
  expect_split_detection_agrees(*excise_, plan_);
}

}  // namespace
}  // namespace ipem::plugins::testing

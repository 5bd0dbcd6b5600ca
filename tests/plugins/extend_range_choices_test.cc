// extend-range's choices beyond the paper's special case (3.3.4): a range
// from an unexecuted step may move to an executing step earlier in the
// plan that produces the same proposition, and such extensions, like the
// serendipitous ones, can be declined (keep), after which they are not
// offered again for the same alternatives.

#include <gtest/gtest.h>

#include "tests/plugins/execution_test_support.h"

namespace ipem::plugins::testing {
namespace {

using extend_range::kExtend;
using extend_range::kKeep;

// Figure 1's blocks: s2 move(a, b, r2) (unexecuted) takes a off b,
// predicting clear(b) (effect 1) for s3 move(b, t1, r3) (range r0); s3's
// other preconditions are linked to the CWD.
class ExtendRangeChoices : public ::testing::Test {
 protected:
  void SetUp() override {
    unstack_ = add_move(plan_, "a", "b", "r2");
    b_onto_r3_ = add_move(plan_, "b", "t1", "r3");
    ASSERT_EQ(plan_.add_range(unstack_, 1, b_onto_r3_, 1), 0u);
    ASSERT_TRUE(plan_.add_range(bb::kBeginStep, fact(plan_, "on", {"b", "t1"}), b_onto_r3_, 0));
    ASSERT_TRUE(plan_.add_range(bb::kBeginStep, fact(plan_, "clear", {"r3"}), b_onto_r3_, 2));
    ASSERT_TRUE(well_formed(plan_));
  }

  // s4 move(a, b, r1): another way of taking a off b, executing, ordered
  // before both moves above (as execution orders every parallel step).
  bb::StepId start_another_unstack() {
    const bb::StepId other = add_move(plan_, "a", "b", "r1");
    EXPECT_TRUE(plan_.add_order(other, unstack_));
    EXPECT_TRUE(plan_.add_order(other, b_onto_r3_));
    EXPECT_TRUE(plan_.set_step_state(other, bb::StepState::kExecuting));
    return other;
  }

  bb::PlanningTask task_ = read_example("blocks/domain.pddl", "blocks/figure1.pddl");
  bb::Plan plan_{task_};
  std::unique_ptr<ks::KnowledgeSource> extend_ = make_extend_range();
  std::unique_ptr<ks::KnowledgeSource> serendipitous_ =
      make_extend_range({"serendipitous=true", "executing-producers=false"});
  bb::StepId unstack_ = 0;
  bb::StepId b_onto_r3_ = 0;
  const ks::Flaw clear_b_ = flaw(3, 1, 0);  // {consumer, precondition, range}
};

// ---- declining: keep ----

TEST_F(ExtendRangeChoices, ASerendipitousExtensionCanBeDeclinedAndIsNotOfferedAgain) {
  world_adds(plan_, "clear", {"b"});  // the baby took a off b
  const bb::CwdFactId first = fact(plan_, "clear", {"b"});
  ASSERT_EQ(detect_all(*serendipitous_, plan_), std::vector<ks::Flaw>{clear_b_});
  const std::vector<ks::Fix> fixes = serendipitous_->fixes(plan_, clear_b_);
  ASSERT_EQ(summarize(fixes), (FixSummary{{kExtend, bb::kBeginStep, first}, {kKeep, 0, 0}}));
  EXPECT_TRUE(fixes[1].backtrackable);
  const std::size_t made = plan_.range_news_after(0);
  apply_and_undo(*serendipitous_, plan_, clear_b_, fixes[1], [&] {
    // The range is as it was, the search's refusal is on the blackboard
    // (an event that undo takes back), and the flaw is gone.
    EXPECT_EQ(plan_.events().back().kind, bb::EventKind::kRangeKept);
    EXPECT_EQ(plan_.events().back().range, 0u);
    EXPECT_TRUE(plan_.range_alive(0));
    EXPECT_EQ(plan_.range(0).producer, unstack_);
    EXPECT_EQ(plan_.range_news_after(0), plan_.mark());
    EXPECT_NE(plan_.dump().find(" kept until @"), std::string::npos) << plan_.dump();
    EXPECT_TRUE(detect_all(*serendipitous_, plan_).empty());
    EXPECT_FALSE(serendipitous_->apply(plan_, clear_b_, fixes[1]));  // nothing left to decline
    EXPECT_FALSE(serendipitous_->apply(plan_, clear_b_, fixes[0]));  // nor to take
    // The same fact taken away and put back is news: a new slot.
    world_removes(plan_, "clear", {"b"});
    world_adds(plan_, "clear", {"b"});
    const bb::CwdFactId again = fact(plan_, "clear", {"b"});
    ASSERT_EQ(detect_all(*serendipitous_, plan_), std::vector<ks::Flaw>{clear_b_});
    EXPECT_EQ(summarize(serendipitous_->fixes(plan_, clear_b_)),
              (FixSummary{{kExtend, bb::kBeginStep, again}, {kKeep, 0, 0}}));
  });
  EXPECT_EQ(plan_.range_news_after(0), made);
  EXPECT_EQ(detect_all(*serendipitous_, plan_), std::vector<ks::Flaw>{clear_b_});
}

TEST_F(ExtendRangeChoices, TheExtensionOfAnExecutedStepsRangeCannotBeDeclined) {
  ASSERT_TRUE(plan_.set_step_state(unstack_, bb::StepState::kExecuting));
  world_adds(plan_, "clear", {"b"});
  const std::vector<ks::Fix> fixes = extend_->fixes(plan_, clear_b_);
  ASSERT_EQ(summarize(fixes), (FixSummary{{kExtend, bb::kBeginStep, fact(plan_, "clear", {"b"})}}));
  EXPECT_FALSE(extend_->apply(plan_, clear_b_, ks::Fix{kKeep, {0}, true, 0}));
}

TEST_F(ExtendRangeChoices, KeepRefusesAnotherRangeAndAFlawThatIsGone) {
  world_adds(plan_, "clear", {"b"});
  EXPECT_FALSE(serendipitous_->apply(plan_, clear_b_, ks::Fix{kKeep, {1}, true, 0}));
  world_removes(plan_, "clear", {"b"});
  EXPECT_FALSE(serendipitous_->apply(plan_, clear_b_, ks::Fix{kKeep, {0}, true, 0}));
  EXPECT_FALSE(plan_.keep_range(99));
}

// ---- to an executing step (paper 3.3.4: a producer before the range's own) ----

TEST_F(ExtendRangeChoices, ARangeMovesToAnExecutingStepThatProducesTheSame) {
  const bb::StepId other = start_another_unstack();
  ASSERT_EQ(detect_all(*extend_, plan_), std::vector<ks::Flaw>{clear_b_});
  EXPECT_EQ(extend_->describe(plan_, clear_b_),
            "unextended range r0 clear(b) from s2 move(a, b, r2) to s3 move(b, t1, r3) could "
            "start at s4 move(a, b, r1)");
  const std::vector<ks::Fix> fixes = extend_->fixes(plan_, clear_b_);
  ASSERT_EQ(summarize(fixes), (FixSummary{{kExtend, other, 1}, {kKeep, 0, 0}}));
  EXPECT_FALSE(contains(detect_all(*make_excise_redundant(), plan_), flaw(unstack_)));
  apply_and_undo(*extend_, plan_, clear_b_, fixes[0], [&] {
    EXPECT_FALSE(plan_.range_alive(0));
    const bb::Range& extended = plan_.range(plan_.ranges_consumed_by(b_onto_r3_).back());
    EXPECT_EQ(extended.producer, other);
    EXPECT_EQ(extended.effect, 1u);
    EXPECT_TRUE(detect_all(*extend_, plan_).empty());
    // The unstacking the plan had chosen now produces for nothing.
    EXPECT_TRUE(contains(detect_all(*make_excise_redundant(), plan_), flaw(unstack_)));
  });
  expect_split_detection_agrees(*extend_, plan_);
  apply_and_undo(*extend_, plan_, clear_b_, fixes[1], [&] {
    EXPECT_TRUE(plan_.range_alive(0));
    EXPECT_TRUE(detect_all(*extend_, plan_).empty());
  });
  // The option switches the case off.
  EXPECT_TRUE(detect_all(*make_extend_range({"executing-producers=false"}), plan_).empty());
}

TEST_F(ExtendRangeChoices, AnExecutionThatHadStartedWhenTheRangeWasMadeIsNoNews) {
  const bb::StepId other = start_another_unstack();
  // The planner links s3's clear(b) to s2 although s4 was executing: its
  // choice, not to be offered back.
  ASSERT_TRUE(plan_.remove_range(0));
  const bb::RangeId chosen = *plan_.add_range(unstack_, 1, b_onto_r3_, 1);
  EXPECT_GT(plan_.range_news_after(chosen), plan_.step_started_at(other));
  EXPECT_TRUE(detect_all(*extend_, plan_).empty());
}

TEST_F(ExtendRangeChoices, NoExtensionToATimedOutOrUnorderedStepOrPastAClobberer) {
  const bb::StepId other = add_move(plan_, "a", "b", "r1");
  ASSERT_TRUE(plan_.set_step_state(other, bb::StepState::kExecuting));
  // Not ordered before the consumer: it may come after it.
  EXPECT_TRUE(detect_all(*extend_, plan_).empty());
  ASSERT_TRUE(plan_.add_order(other, b_onto_r3_));
  ASSERT_EQ(detect_all(*extend_, plan_), std::vector<ks::Flaw>{clear_b_});
  // s5 move(?x, ?y, ?z) may put something on b between the two.
  const bb::StepId loose = *plan_.add_primitive_step(action(task_, "move"));
  EXPECT_TRUE(detect_all(*extend_, plan_).empty());
  ASSERT_TRUE(plan_.add_order(loose, other));
  EXPECT_EQ(detect_all(*extend_, plan_), std::vector<ks::Flaw>{clear_b_});
  // Timed out, it predicts nothing more (what it achieved is in the CWD).
  ASSERT_TRUE(plan_.set_step_state(other, bb::StepState::kTimedOut));
  EXPECT_TRUE(detect_all(*extend_, plan_).empty());
}

TEST_F(ExtendRangeChoices, BothAlternativesAreOfferedInOrderThenKeep) {
  const bb::StepId other = start_another_unstack();
  world_adds(plan_, "clear", {"b"});
  const auto both = make_extend_range({"serendipitous=true"});
  ASSERT_EQ(detect_all(*both, plan_), std::vector<ks::Flaw>{clear_b_});
  EXPECT_EQ(summarize(both->fixes(plan_, clear_b_)),
            (FixSummary{{kExtend, bb::kBeginStep, fact(plan_, "clear", {"b"})},
                        {kExtend, other, 1},
                        {kKeep, 0, 0}}));
  EXPECT_EQ(both->describe(plan_, clear_b_),
            "unextended range r0 clear(b) from s2 move(a, b, r2) to s3 move(b, t1, r3) could "
            "start at BEGIN or at s4 move(a, b, r1)");
  // One keep declines both.
  ASSERT_TRUE(both->apply(plan_, clear_b_, ks::Fix{kKeep, {0}, true, 0}));
  EXPECT_TRUE(detect_all(*both, plan_).empty());
}

}  // namespace
}  // namespace ipem::plugins::testing

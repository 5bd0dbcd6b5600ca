// excise-range (paper 3.3.1) on Figure 1 of the paper: the baby moves blocks
// under the plan, ranges from BEGIN lose their facts and are excised.

#include <gtest/gtest.h>

#include "tests/plugins/execution_test_support.h"

namespace ipem::plugins::testing {
namespace {

using excise_range::kExcise;

// Figure 1:i: s2 move(a, b, c) in parallel with s3 move(u2, t5, r1), every
// precondition linked to the CWD (s2: r0 on(a, b), r1 clear(a), r2 clear(c);
// s3: r3 on(u2, t5), r4 clear(u2), r5 clear(r1)), each supporting a goal.
class ExciseRangeFigure1 : public ::testing::Test {
 protected:
  void SetUp() override {
    a_onto_c_ = add_move(plan_, "a", "b", "c");
    u2_onto_r1_ = add_move(plan_, "u2", "t5", "r1");
    ASSERT_EQ(link_to_world(plan_, a_onto_c_), (std::vector<bb::RangeId>{0, 1, 2}));
    ASSERT_EQ(link_to_world(plan_, u2_onto_r1_), (std::vector<bb::RangeId>{3, 4, 5}));
    ASSERT_TRUE(plan_.add_range(a_onto_c_, 0, bb::kEndStep, 0));
    ASSERT_TRUE(plan_.add_range(u2_onto_r1_, 0, bb::kEndStep, 1));
    ASSERT_TRUE(well_formed(plan_));
  }

  bb::PlanningTask task_ = read_example("blocks/domain.pddl", "blocks/figure1.pddl");
  bb::Plan plan_{task_};
  std::unique_ptr<ks::KnowledgeSource> excise_ = make_excise_range();
  bb::StepId a_onto_c_ = 0;
  bb::StepId u2_onto_r1_ = 0;
};

TEST_F(ExciseRangeFigure1, InfoDeclaresTheFlawClassAndFix) {
  const ks::KnowledgeSourceInfo& info = excise_->info();
  EXPECT_EQ(info.name, "excise-range");
  EXPECT_EQ(info.version, "1.0");
  EXPECT_EQ(info.flaw_class, "unsupported-range");
  EXPECT_EQ(info.fix_kinds, std::vector<std::string>{"excise"});
  EXPECT_TRUE(info.options.empty());
  EXPECT_TRUE(bb::mask_contains(info.triggers, bb::EventKind::kCwdFactRemoved));
  EXPECT_TRUE(bb::mask_contains(info.triggers, bb::EventKind::kCwdFactAdded));
  EXPECT_TRUE(bb::mask_contains(info.triggers, bb::EventKind::kBindingAdded));
}

TEST_F(ExciseRangeFigure1, NoFlawWhileTheWorldHoldsWhatThePlanAssumes) {
  EXPECT_TRUE(detect_all(*excise_, plan_).empty());
  // A fact nobody relies on may come and go.
  world_removes(plan_, "clear", {"r3"});
  world_adds(plan_, "on", {"d", "r3"});
  EXPECT_TRUE(detect_all(*excise_, plan_).empty());
}

TEST_F(ExciseRangeFigure1, TheBabyTakesR1AndTheRangeIsExcised) {
  // The baby moves d from t3 to r1.
  world_removes(plan_, "on", {"d", "t3"});
  world_removes(plan_, "clear", {"r1"});
  world_adds(plan_, "on", {"d", "r1"});
  world_adds(plan_, "clear", {"t3"});
  const ks::Flaw clear_r1 = flaw(u2_onto_r1_, 2, 5);
  ASSERT_EQ(detect_all(*excise_, plan_), std::vector<ks::Flaw>{clear_r1});
  EXPECT_EQ(excise_->describe(plan_, clear_r1),
            "unsupported range r5 clear(r1) from BEGIN to s3 move(u2, t5, r1)");
  const std::vector<ks::Fix> fixes = excise_->fixes(plan_, clear_r1);
  ASSERT_EQ(summarize(fixes, 1), (FixSummary{{kExcise, 5}}));
  EXPECT_FALSE(fixes[0].backtrackable);  // caused by the world (paper 3.4.1)
  apply_and_undo(*excise_, plan_, clear_r1, fixes[0], [&] {
    EXPECT_FALSE(plan_.range_alive(5));
    EXPECT_TRUE(detect_all(*excise_, plan_).empty());
    // The consumer's precondition is open again, for reduce.
    EXPECT_EQ(detect_all(*make_reduce(), plan_), std::vector<ks::Flaw>{flaw(u2_onto_r1_, 2)});
    EXPECT_FALSE(excise_->apply(plan_, clear_r1, fixes[0]));  // spent
    EXPECT_TRUE(excise_->fixes(plan_, clear_r1).empty());
  });
}

TEST_F(ExciseRangeFigure1, AFactPutBackIsANewSlotSoTheRangeStaysUnsupported) {
  world_removes(plan_, "clear", {"a"});
  world_adds(plan_, "clear", {"a"});
  EXPECT_EQ(detect_all(*excise_, plan_), std::vector<ks::Flaw>{flaw(a_onto_c_, 1, 1)});
}

TEST_F(ExciseRangeFigure1, SplitDetectionFindsEachFlawOnce) {
  // The baby's second move: a from b to u2, against both steps.
  world_removes(plan_, "on", {"a", "b"});
  world_removes(plan_, "clear", {"u2"});
  world_adds(plan_, "on", {"a", "u2"});
  world_adds(plan_, "clear", {"b"});
  const std::vector<ks::Flaw> expected = {flaw(a_onto_c_, 0, 0), flaw(u2_onto_r1_, 1, 4)};
  EXPECT_EQ(detect_all(*excise_, plan_), expected);
  expect_split_detection_agrees(*excise_, plan_);
}

constexpr std::string_view kGridDomain = R"(
(define (domain grid)
  (:requirements :strips :typing :negative-preconditions)
  (:types cell)
  (:predicates (free ?c - cell) (visited ?c - cell))
  (:action step :parameters (?to - cell)
    :precondition (and (free ?to) (not (visited ?to)))
    :effect (and (visited ?to) (not (free ?to)))))
)";

constexpr std::string_view kGridProblem = R"(
(define (problem corridor) (:domain grid)
  (:objects c1 c2 c3 - cell)
  (:init (free c2) (free c3) (visited c1))
  (:goal (visited c2)))
)";

TEST(ExciseRangeClosedWorld, AnAtomThatAppearsUnsupportsItsClosedWorldRange) {
  const bb::PlanningTask task = read_text(kGridDomain, kGridProblem);
  bb::Plan plan(task);
  const auto excise = make_excise_range();
  const bb::StepId step = *plan.add_primitive_step(action(task, "step"));
  const bb::RangeId unvisited = *plan.add_closed_world_range(step, 1);  // not visited(?to)
  EXPECT_TRUE(detect_all(*excise, plan).empty());
  // visited(c2) appears; ?to may still be c3, so the range is fine as it is.
  world_adds(plan, "visited", {"c2"});
  EXPECT_TRUE(detect_all(*excise, plan).empty());
  // Once ?to is c2 the world contradicts the range.
  ASSERT_TRUE(plan.codesignate(plan.args(step)[0], object(task, "c2")));
  const ks::Flaw contradicted = flaw(step, 1, unvisited);
  ASSERT_EQ(detect_all(*excise, plan), std::vector<ks::Flaw>{contradicted});
  const std::vector<ks::Fix> fixes = excise->fixes(plan, contradicted);
  ASSERT_EQ(fixes.size(), 1u);
  EXPECT_FALSE(fixes[0].backtrackable);
  apply_and_undo(*excise, plan, contradicted, fixes[0], [&] {
    EXPECT_FALSE(plan.range_alive(unvisited));
    EXPECT_TRUE(detect_all(*excise, plan).empty());
  });
  expect_split_detection_agrees(*excise, plan);
}

}  // namespace
}  // namespace ipem::plugins::testing

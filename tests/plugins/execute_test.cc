// execute (paper 3.3.2) on Figure 1 of the paper: when a step is ready for
// execution (each condition failing on its own keeps it back), and what
// committing to its execution does to the plan.

#include <gtest/gtest.h>

#include "tests/plugins/execution_test_support.h"

namespace ipem::plugins::testing {
namespace {

using execute::ground_arguments;
using execute::kExecute;

// Figure 1:i: s2 move(a, b, c) in parallel with s3 move(u2, t5, r1), every
// precondition linked to the CWD (r0..r2 for s2, r3..r5 for s3), producing
// the goals (r6, r7).
class ExecuteFigure1 : public ::testing::Test {
 protected:
  void SetUp() override {
    a_onto_c_ = add_move(plan_, "a", "b", "c");
    u2_onto_r1_ = add_move(plan_, "u2", "t5", "r1");
    ASSERT_EQ(link_to_world(plan_, a_onto_c_).size(), 3u);
    ASSERT_EQ(link_to_world(plan_, u2_onto_r1_).size(), 3u);
    ASSERT_TRUE(plan_.add_range(a_onto_c_, 0, bb::kEndStep, 0));
    ASSERT_TRUE(plan_.add_range(u2_onto_r1_, 0, bb::kEndStep, 1));
    ASSERT_TRUE(well_formed(plan_));
  }

  bool ready(bb::StepId step) const { return contains(detect_all(*execute_, plan_), flaw(step)); }
  bb::VarId node(const std::string& name) const { return object(task_, name); }
  // move(block, from, ?to) with a fresh destination.
  bb::StepId add_loose_move(const std::string& block, const std::string& from) {
    const std::vector<bb::VarId> args = {node(block), node(from), bb::kFreshVariable};
    return *plan_.add_primitive_step(action(task_, "move"), args);
  }

  bb::PlanningTask task_ = read_example("blocks/domain.pddl", "blocks/figure1.pddl");
  bb::Plan plan_{task_};
  std::unique_ptr<ks::KnowledgeSource> execute_ = make_execute();
  bb::StepId a_onto_c_ = 0;
  bb::StepId u2_onto_r1_ = 0;
};

TEST_F(ExecuteFigure1, InfoDeclaresTheFlawClassFixAndOption) {
  const ks::KnowledgeSourceInfo& info = execute_->info();
  EXPECT_EQ(info.name, "execute");
  EXPECT_EQ(info.version, "1.0");
  EXPECT_EQ(info.flaw_class, "unexecuted-action");
  EXPECT_EQ(info.fix_kinds, std::vector<std::string>{"execute"});
  ASSERT_EQ(info.options.size(), 1u);
  EXPECT_EQ(info.options[0].name, "codesignation");
  EXPECT_EQ(info.options[0].default_value, "necessary");
  EXPECT_TRUE(bb::mask_contains(info.triggers, bb::EventKind::kCwdFactRemoved));
  EXPECT_TRUE(bb::mask_contains(info.triggers, bb::EventKind::kStepStateChanged));
  EXPECT_TRUE(bb::mask_contains(info.triggers, bb::EventKind::kOrderAdded));
}

TEST_F(ExecuteFigure1, BothParallelMovesAreReady) {
  EXPECT_EQ(detect_all(*execute_, plan_),
            (std::vector<ks::Flaw>{flaw(a_onto_c_), flaw(u2_onto_r1_)}));
  EXPECT_EQ(execute_->describe(plan_, flaw(a_onto_c_)),
            "unexecuted action s2 move(a, b, c) is ready");
  EXPECT_EQ(ground_arguments(plan_, a_onto_c_),
            (std::vector<std::optional<bb::ObjectId>>{node("a"), node("b"), node("c")}));
  expect_split_detection_agrees(*execute_, plan_);
}

TEST_F(ExecuteFigure1, ExecutionOrdersParallelStepsAfterAndDropsTheConsumedRanges) {
  const ks::Flaw start = flaw(a_onto_c_);
  const std::vector<ks::Fix> fixes = execute_->fixes(plan_, start);
  ASSERT_EQ(summarize(fixes, 1), (FixSummary{{kExecute, a_onto_c_}}));
  EXPECT_FALSE(fixes[0].backtrackable);  // the world cannot be undone
  apply_and_undo(*execute_, plan_, start, fixes[0], [&] {
    EXPECT_EQ(plan_.state(a_onto_c_), bb::StepState::kExecuting);
    EXPECT_TRUE(plan_.necessarily_before(a_onto_c_, u2_onto_r1_));
    for (bb::RangeId r : {0u, 1u, 2u}) EXPECT_FALSE(plan_.range_alive(r)) << r;
    EXPECT_TRUE(plan_.range_alive(6));  // it still predicts on(a, c) for END
    // The step holds its own arguments now that its ranges are gone.
    const std::string dump = plan_.dump();
    for (const char* name : {"a", "b", "c"})
      EXPECT_NE(dump.find(std::string(" = ") + name + " by step s2\n"), std::string::npos) << dump;
    EXPECT_EQ(ground_arguments(plan_, a_onto_c_),
              (std::vector<std::optional<bb::ObjectId>>{node("a"), node("b"), node("c")}));
    // The other move comes right after an executed one: still ready.
    EXPECT_EQ(detect_all(*execute_, plan_), std::vector<ks::Flaw>{flaw(u2_onto_r1_)});
    EXPECT_FALSE(execute_->apply(plan_, start, fixes[0]));  // spent
    // Once it is gone, the step's bindings go with it.
    ASSERT_TRUE(plan_.remove_step(a_onto_c_));
    EXPECT_EQ(plan_.dump().find("by step s2"), std::string::npos);
  });
}

TEST_F(ExecuteFigure1, A_OnlyUnexecutedPrimitiveStepsAreReady) {
  ASSERT_TRUE(plan_.set_step_state(a_onto_c_, bb::StepState::kExecuting));
  EXPECT_FALSE(ready(a_onto_c_));
  ASSERT_TRUE(plan_.set_step_state(a_onto_c_, bb::StepState::kTimedOut));
  EXPECT_FALSE(ready(a_onto_c_));
  EXPECT_FALSE(ready(bb::kBeginStep));
  EXPECT_FALSE(ready(bb::kEndStep));
}

TEST_F(ExecuteFigure1, B_EveryPreconditionMustRestOnTheWorld) {
  const std::size_t mark = plan_.mark();
  ASSERT_TRUE(plan_.remove_range(2));  // clear(c): unsupported precondition
  EXPECT_FALSE(ready(a_onto_c_));
  EXPECT_TRUE(ready(u2_onto_r1_));
  plan_.undo_to(mark);
  world_removes(plan_, "clear", {"c"});  // unsupported range
  EXPECT_FALSE(ready(a_onto_c_));
  EXPECT_TRUE(ready(u2_onto_r1_));
  plan_.undo_to(mark);

  // s4 move(a, b, r2) is executing and predicts clear(b) for s5 move(b, t1,
  // r3): a prediction is not the world, even from an executed step.
  const bb::StepId unstack = add_move(plan_, "a", "b", "r2");
  ASSERT_TRUE(plan_.set_step_state(unstack, bb::StepState::kExecuting));
  const bb::StepId b_onto_r3 = add_move(plan_, "b", "t1", "r3");
  const bb::RangeId predicted = *plan_.add_range(unstack, 1, b_onto_r3, 1);
  ASSERT_TRUE(plan_.add_range(bb::kBeginStep, fact(plan_, "on", {"b", "t1"}), b_onto_r3, 0));
  ASSERT_TRUE(plan_.add_range(bb::kBeginStep, fact(plan_, "clear", {"r3"}), b_onto_r3, 2));
  EXPECT_FALSE(ready(b_onto_r3));
  // Once the world shows clear(b) and the range starts at BEGIN, it is.
  world_adds(plan_, "clear", {"b"});
  ASSERT_TRUE(plan_.remove_range(predicted));
  ASSERT_TRUE(plan_.add_range(bb::kBeginStep, fact(plan_, "clear", {"b"}), b_onto_r3, 1));
  EXPECT_TRUE(ready(b_onto_r3));
}

TEST_F(ExecuteFigure1, C_NothingUnexecutedMayComeBefore) {
  const bb::StepId earlier = *plan_.add_primitive_step(action(task_, "move"));
  ASSERT_TRUE(plan_.add_order(earlier, a_onto_c_));
  EXPECT_FALSE(ready(a_onto_c_));
  EXPECT_TRUE(ready(u2_onto_r1_));
  ASSERT_TRUE(plan_.set_step_state(earlier, bb::StepState::kTimedOut));
  EXPECT_TRUE(ready(a_onto_c_));
}

TEST_F(ExecuteFigure1, D_NoUnresolvedConflict) {
  const std::size_t mark = plan_.mark();
  // As consumer: s4 move(d, t3, c) may take clear(c) from under s2.
  const bb::StepId d_onto_c = add_move(plan_, "d", "t3", "c");
  EXPECT_FALSE(ready(a_onto_c_));
  EXPECT_TRUE(ready(u2_onto_r1_));
  ASSERT_TRUE(plan_.add_order(a_onto_c_, d_onto_c));  // promotion resolves it
  EXPECT_TRUE(ready(a_onto_c_));
  plan_.undo_to(mark);
  // As clobberer: s2 deletes clear(c), which s4 move(c, t2, r2) relies on.
  const bb::StepId c_onto_r2 = add_move(plan_, "c", "t2", "r2");
  ASSERT_EQ(link_to_world(plan_, c_onto_r2).size(), 3u);
  EXPECT_FALSE(ready(a_onto_c_));
  EXPECT_FALSE(ready(c_onto_r2));
  EXPECT_TRUE(ready(u2_onto_r1_));
  plan_.undo_to(mark);
  // A loose move only possibly clobbers: a conflict only for the possible
  // reading, as linearize's option of the same name reads it.
  ASSERT_TRUE(plan_.add_primitive_step(action(task_, "move")));
  EXPECT_TRUE(ready(a_onto_c_));
  const auto possible = make_execute({"codesignation=possible"});
  EXPECT_FALSE(contains(detect_all(*possible, plan_), flaw(a_onto_c_)));
}

TEST_F(ExecuteFigure1, E_NoExecutingStepMayRaceItsEffects) {
  // s4 move(d, t3, ?to) is executing; ?to may be b or t5, whose clear(...)
  // s2 and s3 are about to bring about.
  const bb::StepId racing = add_loose_move("d", "t3");
  ASSERT_TRUE(plan_.set_step_state(racing, bb::StepState::kExecuting));
  EXPECT_FALSE(ready(a_onto_c_));
  EXPECT_FALSE(ready(u2_onto_r1_));
  const std::size_t mark = plan_.mark();
  ASSERT_TRUE(plan_.codesignate(plan_.args(racing)[2], node("r2")));
  EXPECT_TRUE(ready(a_onto_c_));
  EXPECT_TRUE(ready(u2_onto_r1_));
  plan_.undo_to(mark);
  ASSERT_TRUE(plan_.set_step_state(racing, bb::StepState::kTimedOut));  // expects nothing more
  EXPECT_TRUE(ready(a_onto_c_));
}

constexpr std::string_view kGreetDomain = R"(
(define (domain greet)
  (:requirements :strips :typing)
  (:types hand)
  (:predicates (awake) (waved))
  (:action wave :parameters (?h - hand) :precondition (awake) :effect (waved)))
)";

constexpr std::string_view kGreetProblem = R"(
(define (problem hello) (:domain greet)
  (:objects left right - hand)
  (:init (awake))
  (:goal (waved)))
)";

TEST(ExecuteArguments, EveryArgumentButTheIvarsMustDenoteOneObject) {
  const bb::PlanningTask task = read_text(kGreetDomain, kGreetProblem);
  bb::Plan plan(task);
  const auto execute = make_execute();
  const bb::StepId wave = *plan.add_primitive_step(action(task, "wave"));
  ASSERT_TRUE(plan.add_range(bb::kBeginStep, fact(plan, "awake", {}), wave, 0));
  EXPECT_TRUE(detect_all(*execute, plan).empty());  // which hand?
  EXPECT_EQ(ground_arguments(plan, wave), std::vector<std::optional<bb::ObjectId>>{std::nullopt});
  ASSERT_TRUE(plan.separate(plan.args(wave)[0], object(task, "left")));
  EXPECT_EQ(detect_all(*execute, plan), std::vector<ks::Flaw>{flaw(wave)});
  EXPECT_EQ(ground_arguments(plan, wave),
            std::vector<std::optional<bb::ObjectId>>{object(task, "right")});
  const std::vector<ks::Fix> fixes = execute->fixes(plan, flaw(wave));
  ASSERT_EQ(fixes.size(), 1u);
  apply_and_undo(*execute, plan, flaw(wave), fixes[0], [&] {
    EXPECT_EQ(plan.bindings().value(plan.args(wave)[0]), object(task, "right"));
    EXPECT_NE(plan.dump().find(" = right by step s2\n"), std::string::npos) << plan.dump();
  });
}

// Dinner with Sandy (paper section 5): ask is executed with its Ivar open.
TEST(ExecuteDinner, AskRunsWithItsIvarOpenAndWaitsForUnexpandedSteps) {
  const bb::PlanningTask task = read_example("dinner/domain.hddl", "dinner/sandy.hddl");
  bb::Plan plan(task);
  const auto execute = make_execute();
  const auto expand = make_expand();
  ASSERT_TRUE(expand->apply(plan, flaw(2), expand->fixes(plan, flaw(2)).at(0)));
  const bb::StepId ask = plan.children(2)[0];
  const bb::StepId get = plan.children(2)[1];
  const bb::StepId dine = plan.children(2)[2];
  EXPECT_TRUE(detect_all(*execute, plan).empty());  // can-ask(sandy) is not linked yet
  ASSERT_TRUE(plan.add_range(bb::kBeginStep, fact(plan, "can-ask", {"sandy"}), ask, 0));
  EXPECT_EQ(detect_all(*execute, plan), std::vector<ks::Flaw>{flaw(ask)});
  EXPECT_EQ(ground_arguments(plan, ask),
            (std::vector<std::optional<bb::ObjectId>>{object(task, "sandy"), std::nullopt}));
  const std::size_t mark = plan.mark();
  ASSERT_TRUE(plan.add_order(get, ask));  // an unexpanded compound before it
  EXPECT_TRUE(detect_all(*execute, plan).empty());
  plan.undo_to(mark);
  apply_and_undo(*execute, plan, flaw(ask), execute->fixes(plan, flaw(ask)).at(0), [&] {
    EXPECT_EQ(plan.state(ask), bb::StepState::kExecuting);
    EXPECT_TRUE(plan.necessarily_before(ask, get));
    EXPECT_TRUE(plan.necessarily_before(ask, dine));
    EXPECT_TRUE(plan.bindings().is_ivar(plan.args(ask)[1]));
    EXPECT_FALSE(plan.bindings().value(plan.args(ask)[1]));
  });
  expect_split_detection_agrees(*execute, plan);
}

}  // namespace
}  // namespace ipem::plugins::testing

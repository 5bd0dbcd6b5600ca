// The executive end to end on small scenarios for each way a run can go:
// parallel effectors, a hanging action caught by its time-out, an
// unreachable goal, a plan that can never start, the horizon and the
// budgets, determinism. The paper's two examples are in
// paper_figures_test.cc.

#include "scheduler/executive.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "scheduler/executive_test_support.h"  // tests/scheduler

namespace ipem::scheduler {
namespace {

namespace bb = ipem::blackboard;
using testing::ExecutiveRun;
using testing::expect_in_order;
using testing::Expected;
using testing::find_event;
using testing::scenario_path;
using Kind = TraceEvent::Kind;

sim::Scenario scenario_text(const std::string& text) {
  return sim::read_scenario_text(text, scenario_path("test.scenario"));
}

constexpr const char* kSussmanHeader = R"((define (scenario t)
  (:domain "../domains/blocks/domain.pddl")
  (:problem "../domains/blocks/sussman.pddl")
)";

TEST(Executive, AQuietWorldRunsThePlanToTheGoals) {
  ExecutiveRun run(scenario_text(std::string(kSussmanHeader) + ")"), "best-first");
  const ExecutionResult& result = run.run();
  ASSERT_EQ(result.outcome, ExecutionOutcome::kGoalsAchieved) << run.dump();
  EXPECT_EQ(result.executions, 3u);   // the Sussman anomaly takes three moves
  EXPECT_EQ(result.commitments, 6u);  // each executed, then excised when timed out
  EXPECT_EQ(run.executive->plan().live_steps().size(), 2u);
}

TEST(Executive, IndependentActionsRunInParallelOnSeveralEffectors) {
  ExecutiveRun run(sim::read_scenario(scenario_path("random-baby.scenario")), "best-first");
  // figure1.pddl's two goals are independent: with two effectors both moves
  // start before either ends.
  run.run();
  const std::size_t first_start = find_event(run.trace, 0, {Kind::kStarted, {}});
  const std::size_t second_start = find_event(run.trace, first_start, {Kind::kStarted, {}});
  const std::size_t first_end = find_event(run.trace, 0, {Kind::kTimedOut, {}});
  ASSERT_LE(second_start, run.trace.size()) << run.dump();
  EXPECT_LT(second_start, first_end) << run.dump();
}

TEST(Executive, AHangingActionIsCaughtByItsTimeOutAndThePlanRepaired) {
  ExecutiveRun run(scenario_text(std::string(kSussmanHeader) +
                                 "(:action move :duration 2 :timeout 5)"
                                 "(:failure move :occurrence 1 :mode hang :effects ()))"),
                   "best-first");
  const ExecutionResult& result = run.run();
  ASSERT_EQ(result.outcome, ExecutionOutcome::kGoalsAchieved) << result.message << run.dump();
  expect_in_order(run, {{Kind::kStarted, {}},
                        {Kind::kTimedOut, {"no end reported by its time-out"}},
                        {Kind::kCommitment, {"timed-out-action", "-> excise"}},
                        {Kind::kDone, {"goals achieved"}}});
  EXPECT_EQ(result.executions, 4u);  // the hanging move is tried again
}

TEST(Executive, AGoalNoPlanReachesEndsTheRunUnreachableSayingWhy) {
  ExecutiveRun run(scenario_text(R"((define (scenario t)
      (:domain "../domains/unsolvable/domain.pddl")
      (:problem "../domains/unsolvable/locked-vault.pddl")))"),
                   "best-first");
  const ExecutionResult& result = run.run();
  EXPECT_EQ(result.outcome, ExecutionOutcome::kUnreachable);
  EXPECT_NE(result.message.find("no plan"), std::string::npos) << result.message;
  EXPECT_EQ(result.executions, 0u);
  // The policy `afresh` tries one new plan; with nothing new observed since,
  // a second would only repeat it.
  EXPECT_EQ(result.restarts, 1u);
  EXPECT_LE(find_event(run.trace, 0, {Kind::kRestarted, {"starting afresh"}}), run.trace.size());
}

// examples/plugins/bind-variable: without the plugin, `paint`'s colour is
// bound by nothing, so the flawless plan can never start. That is a dead
// end like any other: one fresh start, then (nothing new observed) the run
// ends, saying why.
TEST(Executive, AFlawlessPlanThatCanNeverStartIsADeadEnd) {
  ExecutiveRun run(sim::read_scenario(std::filesystem::path(IPEM_SOURCE_DIR) / "examples" /
                                      "plugins" / "bind-variable" / "box.scenario"),
                   "best-first");
  const ExecutionResult& result = run.run();
  EXPECT_EQ(result.outcome, ExecutionOutcome::kUnreachable) << run.dump();
  EXPECT_EQ(result.restarts, 1u) << run.dump();
  EXPECT_EQ(result.executions, 0u);
  EXPECT_NE(result.message.find("no plan reaches the goals from what is known of the world: the "
                                "plan has no flaw left, but its actions can never be executed"),
            std::string::npos)
      << result.message;
}

TEST(Executive, TheHorizonAndTheCycleBudgetEndTheRun) {
  ExecutiveOptions horizon;
  horizon.horizon = 1.0;
  ExecutiveRun late(sim::read_scenario(scenario_path("figure1.scenario")), "best-first", {},
                    std::move(horizon));
  EXPECT_EQ(late.run().outcome, ExecutionOutcome::kHorizon) << late.dump();

  ExecutiveOptions budget;
  budget.budget.cycles = 3;
  ExecutiveRun short_of_cycles(sim::read_scenario(scenario_path("figure1.scenario")), "best-first",
                               {}, std::move(budget));
  const ExecutionResult& result = short_of_cycles.run();
  EXPECT_EQ(result.outcome, ExecutionOutcome::kBudget);
  EXPECT_EQ(result.cycles, 3u);
}

// ExecutiveOptions::repair_cycles: a repair that reaches no commitment
// within its budget makes the run start afresh, at most max_restarts times,
// and the run still reaches the goals. Figure 1's baby strikes while the
// plan is being made; one cycle is never enough to get anywhere after it.
TEST(Executive, ARepairPastItsCycleBudgetStartsAfreshAndTheRunStillSucceeds) {
  ExecutiveOptions tight;
  tight.repair_cycles = 1;
  tight.max_restarts = 2;
  ExecutiveRun run(sim::read_scenario(scenario_path("figure1.scenario")), "best-first", {},
                   std::move(tight));
  const ExecutionResult& result = run.run();
  ASSERT_EQ(result.outcome, ExecutionOutcome::kGoalsAchieved) << result.message << run.dump();
  EXPECT_EQ(result.restarts, 2u) << run.dump();
  EXPECT_LE(find_event(run.trace, 0, {Kind::kRestarted, {"within its cycle budget"}}),
            run.trace.size())
      << run.dump();

  ExecutiveOptions never;
  never.repair_cycles = 0;
  ExecutiveRun patient(sim::read_scenario(scenario_path("figure1.scenario")), "best-first", {},
                       std::move(never));
  EXPECT_EQ(patient.run().outcome, ExecutionOutcome::kGoalsAchieved) << patient.dump();
  EXPECT_EQ(patient.result.restarts, 0u);
}

TEST(Executive, TheSameScenarioGivesTheSameTraceForAnyThreadCount) {
  std::vector<std::vector<std::string>> traces;
  for (int threads : {1, 2, 4}) {
    ExecutiveOptions options;
    options.scheduler.threads = threads;
    ExecutiveRun run(sim::read_scenario(scenario_path("random-baby.scenario")), "best-first", {},
                     std::move(options));
    run.run();
    traces.push_back(run.lines());
  }
  EXPECT_EQ(traces[0], traces[1]);
  EXPECT_EQ(traces[0], traces[2]);
}

}  // namespace
}  // namespace ipem::scheduler

// The executive end to end on the paper's two examples (Figure 1: the
// mischievous baby and the bumped manipulator; Figure 2: dinner with Sandy)
// and on small scenarios for each way a run can go: parallel effectors, a
// hanging action caught by its time-out, an unreachable goal, the horizon
// and the budgets, determinism.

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
using testing::Expected;
using testing::find_event;
using testing::scenario_path;
using Kind = TraceEvent::Kind;

sim::Scenario scenario_text(const std::string& text) {
  return sim::read_scenario_text(text, scenario_path("test.scenario"));
}

// Asserts that the events happen in this order (others may come between).
void expect_in_order(const ExecutiveRun& run, const std::vector<Expected>& expected) {
  std::size_t at = 0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const std::size_t next = find_event(run.trace, at, expected[i]);
    std::string fragments;
    for (const std::string& f : expected[i].fragments) fragments += " '" + f + "'";
    ASSERT_LE(next, run.trace.size())
        << "expected event " << i << " (" << to_string(expected[i].kind) << fragments
        << ") after event " << at << "; the trace:\n"
        << run.dump();
    at = next;
  }
}

// Paper section 4, in the order the paper tells it.
const std::vector<Expected> kFigureOneStory = {
    // The baby moves d onto r1 before execution starts: the range that
    // relied on (clear r1) is excised, then (clear r2) supports the move.
    {Kind::kObserved, {"+(on d r1)", "exogenous"}},
    {Kind::kCommitment, {"unsupported-range", "clear(r1)", "-> excise"}},
    {Kind::kDecision, {"unsupported-precondition", "clear(", "-> prior"}},
    // The baby moves a onto u2: two unsupported ranges, both excised.
    {Kind::kObserved, {"+(on a u2)", "exogenous"}},
    {Kind::kCommitment, {"unsupported-range", "-> excise"}},
    {Kind::kCommitment, {"unsupported-range", "-> excise"}},
    // (clear u2) by reduction parallel on the move of a, (a on u2) by prior.
    {Kind::kDecision, {"clear(u2)", "-> parallel"}},
    {Kind::kStarted, {"(move a u2 c)"}},
    // Picking a up clears u2: the range is extended to BEGIN.
    {Kind::kObserved, {"+(clear u2)", "by (move a u2 c)"}},
    {Kind::kDecision, {"unextended-range", "clear(u2)", "-> extend"}},
    // The manipulator bumps into d and r1; the move times out, is excised,
    // and new reductions repair the plan.
    {Kind::kObserved, {"+(on d c)", "by (move a u2 c)"}},
    {Kind::kTimedOut, {"(move a u2 c)"}},
    {Kind::kCommitment, {"timed-out-action", "move(a, u2, c)", "-> excise"}},
    {Kind::kDecision, {"unsupported-precondition", "-> new"}},
    {Kind::kDone, {"goals achieved"}},
};

class FigureOne : public ::testing::TestWithParam<std::string> {};

TEST_P(FigureOne, TheDecisionsHappenInThePapersOrderAndTheGoalsHold) {
  ExecutiveRun run(sim::read_scenario(scenario_path("figure1.scenario")), GetParam());
  const ExecutionResult& result = run.run();
  ASSERT_EQ(result.outcome, ExecutionOutcome::kGoalsAchieved) << result.message << "\n"
                                                              << run.dump();
  expect_in_order(run, kFigureOneStory);
  // The two excisions after the second move are those of the paper.
  EXPECT_LE(find_event(run.trace, 0, {Kind::kCommitment, {"unsupported-range", "on(a, b)"}}),
            run.trace.size());
  EXPECT_LE(find_event(run.trace, 0, {Kind::kCommitment, {"unsupported-range", "clear(u2)"}}),
            run.trace.size());
  // The world agrees: a on c, and some u-block on some r-place.
  const sim::World& world = run.simulator->world();
  const auto atom = [&](std::string_view predicate, std::vector<std::string_view> args) {
    const bb::Domain& domain = run.scenario.task->domain;
    bb::GroundAtom out{0, {}};
    for (bb::PredicateId p = 0; p < domain.predicates.size(); ++p)
      if (domain.symbols.name(domain.predicates[p].name) == predicate) out.predicate = p;
    for (std::string_view name : args)
      for (bb::ObjectId o = 0; o < run.scenario.task->problem.objects.size(); ++o)
        if (domain.symbols.name(run.scenario.task->problem.objects[o].name) == name)
          out.args.push_back(o);
    return out;
  };
  EXPECT_TRUE(world.holds(atom("on", {"a", "c"})));
  EXPECT_TRUE(world.holds(atom("on", {"u2", "r1"})) || world.holds(atom("on", {"u2", "r2"})) ||
              world.holds(atom("on", {"u2", "r3"})));
  EXPECT_EQ(result.restarts, 0u) << "the plan is repaired, never made again";
}

INSTANTIATE_TEST_SUITE_P(BothStrategies, FigureOne, ::testing::Values("best-first", "ipem"));

class FigureTwo : public ::testing::TestWithParam<std::string> {};

// Paper section 5: the expansion of GET meal waits for ASK's answer.
TEST_P(FigureTwo, AskIsExecutedBeforeGetIsExpandedWhichThenTakesFondue) {
  ExecutiveRun run(sim::read_scenario(scenario_path("dinner.scenario")), GetParam());
  const ExecutionResult& result = run.run();
  ASSERT_EQ(result.outcome, ExecutionOutcome::kGoalsAchieved) << result.message << "\n"
                                                              << run.dump();
  expect_in_order(run, {
                           {Kind::kCommitment, {"unexecuted-action", "ask(sandy"}},
                           {Kind::kStarted, {"(ask sandy ?)"}},
                           {Kind::kWaiting, {}},
                           {Kind::kSensed, {"fondue"}},
                           {Kind::kObserved, {"+(likes sandy fondue)"}},
                           {Kind::kDecision, {"unextended-range", "likes(sandy", "-> extend"}},
                           {Kind::kDecision, {"unexpanded-action", "get(", "-> method"}},
                           {Kind::kStarted, {"(order-formal chalet fondue)"}},
                           {Kind::kStarted, {"(dine sandy fondue)"}},
                           {Kind::kDone, {"goals achieved"}},
                       });
  // No expansion of get was tried before the answer came.
  const std::size_t sensed = find_event(run.trace, 0, {Kind::kSensed, {}});
  const std::size_t expanded = find_event(run.trace, 0, {Kind::kDecision, {"get("}});
  EXPECT_LT(sensed, expanded);
}

INSTANTIATE_TEST_SUITE_P(BothStrategies, FigureTwo, ::testing::Values("best-first", "ipem"));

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

// Execution must not start a step inside a conflict the plan has not
// resolved (paper 3.3.2, condition (d)): execute and linearize read
// conflicts the same way under every strategy. Each shipped strategy, and
// the template strategy of examples/templates/strategy, runs scenarios in
// the simulator; at every execution the plan is checked, as it was when the
// step started, with the linearize knowledge source as that strategy
// configures it (best-first: possible codesignation, TWEAK's reading; the
// paper's strategies: necessary codesignation).

#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "knowledge_sources/flaw_classes.h"
#include "knowledge_sources/guard.h"
#include "knowledge_sources/plugin_api.h"
#include "scheduler/executive.h"
#include "scheduler/executive_test_support.h"  // tests/scheduler

IPEM_DECLARE_STATIC_PLUGIN(fewest_fixes_first);

namespace ipem::scheduler {
namespace {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;
using testing::ExecutiveRun;
using testing::scenario_path;
using Kind = TraceEvent::Kind;

void add_template_strategy(ks::Registry& registry) {
  registry.register_static(IPEM_STATIC_PLUGIN_INFO(fewest_fixes_first)());
}

// examples/scenarios/party.scenario: fondue-party is ready at once, but it
// possibly clobbers (likes sandy ?f) for as long as nothing has bound ?f,
// which only the world's fact at time 50 does (a serendipitous extension,
// so the strategies that have the option turn serendipity on).
constexpr const char* kParty = "party.scenario";

struct Case {
  std::string name;
  std::string scenario;  // a file of examples/scenarios
  std::optional<std::uint64_t> seed;
};

sim::Scenario load(const Case& c) {
  sim::Scenario scenario = sim::read_scenario(scenario_path(c.scenario));
  if (c.seed) scenario.settings.seed = *c.seed;
  return scenario;
}

// What the plan looked like when execute's commitment was about to be
// carried out: the step and the conflicts linearize reports that involve it.
struct AboutToStart {
  bb::StepId step = bb::kNoStep;
  std::vector<std::string> conflicts;
};

class ExecutionConflicts : public ::testing::TestWithParam<std::string> {
 protected:
  // Runs `c` under the parameter's strategy; returns how many started steps
  // were checked. Every check that fails is a test failure.
  std::size_t run_and_check(const Case& c) {
    const std::string strategy = GetParam();
    std::vector<std::string> strategy_settings;
    if (strategy != "fewest-fixes-first" && c.name == "party")
      strategy_settings.push_back("serendipity=true");

    // Linearize as the strategy sets it up, apart from the executive's own.
    ks::Registry registry;
    plugins::register_builtin_plugins(registry);
    add_template_strategy(registry);
    const ks::SearchSettings settings =
        registry.create_strategy(*registry.find_strategy(strategy), strategy_settings)
            ->search_settings();
    std::vector<ks::GuardedKnowledgeSource> sources =
        ks::make_guarded_knowledge_sources(registry, settings.knowledge_source_settings);
    const ks::GuardedKnowledgeSource* linearize = nullptr;
    for (const ks::GuardedKnowledgeSource& source : sources)
      if (source.info().flaw_class == knowledge_sources::kUnresolvedConflict) linearize = &source;
    EXPECT_NE(linearize, nullptr);
    if (linearize == nullptr) return 0;

    std::map<std::uint64_t, AboutToStart> about_to_start;  // by cycle
    const Executive* executive = nullptr;
    ExecutiveOptions options;
    options.after_cycle = [&](const bb::Plan& plan, std::uint64_t cycle, sim::Time) {
      const Scheduler& scheduler = executive->scheduler();
      if (scheduler.status() != RunStatus::kCommitment) return;
      const PendingCommitment& pending = *scheduler.pending_commitment();
      if (pending.record.flaw_class != kUnexecutedActionClass) return;
      AboutToStart& check = about_to_start[cycle];
      check = AboutToStart{pending.flaw.key[0], {}};
      std::vector<ks::Flaw> flaws;
      EXPECT_FALSE(linearize->detect(plan, {0, static_cast<bb::StepId>(plan.step_count())}, flaws));
      for (const ks::Flaw& flaw : flaws) {
        const bb::Range& range = plan.range(flaw.key[2]);
        if (flaw.key[0] == check.step || range.producer == check.step ||
            range.consumer == check.step)
          check.conflicts.push_back(linearize->describe(plan, flaw));
      }
    };
    ExecutiveRun run(load(c), strategy, strategy_settings, std::move(options),
                     &add_template_strategy);
    executive = run.executive.get();
    run.run();

    std::size_t checked = 0;
    for (const TraceEvent& event : run.trace) {
      if (event.kind != Kind::kStarted) continue;
      const auto found = about_to_start.find(event.cycle);
      if (found == about_to_start.end()) {
        ADD_FAILURE() << c.name << ": " << event.text << " started at cycle " << event.cycle
                      << " without an execute commitment pending";
        continue;
      }
      ++checked;
      EXPECT_EQ(found->second.step, event.step) << c.name << ": " << event.text;
      std::string conflicts;
      for (const std::string& conflict : found->second.conflicts) conflicts += "\n  " + conflict;
      EXPECT_TRUE(found->second.conflicts.empty())
          << c.name << ", " << strategy << ": " << event.text << " started at cycle " << event.cycle
          << " (t=" << event.time << ") in unresolved conflicts:" << conflicts << "\nthe trace:\n"
          << run.dump();
    }
    return checked;
  }
};

TEST_P(ExecutionConflicts, NoStepStartsInAConflictTheStrategysLinearizeStillReports) {
  const std::vector<Case> cases = {
      {"figure1", "figure1.scenario", std::nullopt},
      {"dinner", "dinner.scenario", std::nullopt},
      {"random baby, seed 42", "random-baby.scenario", std::nullopt},
      {"random baby, seed 1", "random-baby.scenario", 1},
      {"random baby, seed 2", "random-baby.scenario", 2},
      {"random baby, seed 3", "random-baby.scenario", 3},
      {"party", kParty, std::nullopt},
  };
  std::size_t checked = 0;
  for (const Case& c : cases) checked += run_and_check(c);
  EXPECT_GE(checked, cases.size()) << "too few executions to check anything";
}

// The case that used to fail: under best-first, linearize reads conflicts
// with possible codesignation, and execute used to read them with
// necessary codesignation, so fondue-party started at time 0 while it
// possibly clobbered (likes sandy ?f). Now it starts only once the conflict
// is resolved: the executive, with nothing running that could answer
// anything, lets the search work on the conflict best-first postpones,
// instead of waiting for the world's fact at time 50.
TEST(ExecutionConflictsBestFirst, APostponedConflictIsResolvedBeforeItsStepStarts) {
  ExecutiveRun run(sim::read_scenario(scenario_path(kParty)), "best-first", {"serendipity=true"});
  const ExecutionResult& result = run.run();
  ASSERT_EQ(result.outcome, ExecutionOutcome::kGoalsAchieved) << result.message << run.dump();
  const std::size_t resolved = testing::find_event(
      run.trace, 0, {Kind::kDecision, {"unresolved-conflict", "fondue-party", "likes(sandy"}});
  const std::size_t party = testing::find_event(run.trace, 0, {Kind::kStarted, {"fondue-party"}});
  ASSERT_LE(resolved, run.trace.size()) << run.dump();
  ASSERT_LE(party, run.trace.size()) << run.dump();
  EXPECT_LT(resolved, party) << run.dump();
  EXPECT_EQ(testing::find_event(run.trace, 0, {Kind::kWaiting, {}}), run.trace.size() + 1)
      << "nothing was running: there was nothing to wait for\n"
      << run.dump();
}

INSTANTIATE_TEST_SUITE_P(EveryStrategy, ExecutionConflicts,
                         ::testing::Values("best-first", "ipem", "fewest-fixes-first"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;
                           for (char& ch : name)
                             if (ch == '-') ch = '_';
                           return name;
                         });

}  // namespace
}  // namespace ipem::scheduler

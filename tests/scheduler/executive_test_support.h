#pragma once
// Runs the Executive on a scenario with every shipped plugin linked
// statically, recording the trace, for the executive tests.

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "blackboard/method_preconditions.h"
#include "blackboard/plan.h"
#include "knowledge_sources/registry.h"
#include "plugins/builtin/builtin_plugins.h"
#include "scheduler/executive.h"
#include "sim/scenario.h"
#include "sim/simulator.h"

namespace ipem::scheduler::testing {

inline std::filesystem::path scenario_path(const std::string& name) {
  return std::filesystem::path(IPEM_SOURCE_DIR) / "examples" / "scenarios" / name;
}

struct ExecutiveRun {
  sim::Scenario scenario;
  blackboard::PlanningTask task;  // prepared, as `ipem run` does
  knowledge_sources::Registry registry;
  std::unique_ptr<sim::Simulator> simulator;
  std::unique_ptr<Executive> executive;
  std::vector<TraceEvent> trace;
  ExecutionResult result;
  // Told of every event with the plan as it is then, when set before run().
  std::function<void(const TraceEvent&, const blackboard::Plan&)> watch;

  // `add_plugins`, when given, registers more plugins (a strategy of a
  // test's own) after the built-in ones.
  ExecutiveRun(sim::Scenario read, const std::string& strategy,
               std::vector<std::string> strategy_settings = {}, ExecutiveOptions options = {},
               const std::function<void(knowledge_sources::Registry&)>& add_plugins = {})
      : scenario(std::move(read)), task(*scenario.task) {
    blackboard::prepare_hierarchical_task(task);
    plugins::register_builtin_plugins(registry);
    if (add_plugins) add_plugins(registry);
    std::shared_ptr<const knowledge_sources::Strategy> chosen =
        registry.create_strategy(*registry.find_strategy(strategy), strategy_settings);
    const knowledge_sources::SearchSettings settings = chosen->search_settings();
    std::vector<knowledge_sources::GuardedKnowledgeSource> sources =
        knowledge_sources::make_guarded_knowledge_sources(registry,
                                                          settings.knowledge_source_settings);
    simulator = std::make_unique<sim::Simulator>(*scenario.task, scenario.settings);
    if (options.cycle_time == 0 && scenario.cycle_time) options.cycle_time = *scenario.cycle_time;
    if (!options.horizon) options.horizon = scenario.horizon;
    if (!options.budget.cycles) options.budget.cycles = 20000;
    options.on_event = [this](const TraceEvent& event) {
      trace.push_back(event);
      if (watch) watch(event, executive->plan());
    };
    executive = std::make_unique<Executive>(task, std::move(sources),
                                            StrategyHandle{chosen, strategy, "test"}, *simulator,
                                            std::move(options));
  }

  ExecutionResult& run() { return result = executive->run(); }

  // "kind: text" per event, for failure messages and order checks.
  std::vector<std::string> lines() const {
    std::vector<std::string> out;
    for (const TraceEvent& event : trace)
      out.push_back(std::string(to_string(event.kind)) + ": " + event.text);
    return out;
  }
  std::string dump() const {
    std::string out;
    for (const std::string& line : lines()) out += line + "\n";
    return out;
  }
};

// One expected event: its kind, and fragments its text must contain.
struct Expected {
  TraceEvent::Kind kind;
  std::vector<std::string> fragments;
};

// The index just after the first event at or after `from` that matches;
// trace.size() + 1 when none does.
inline std::size_t find_event(const std::vector<TraceEvent>& trace, std::size_t from,
                              const Expected& expected) {
  for (std::size_t i = from; i < trace.size(); ++i) {
    if (trace[i].kind != expected.kind) continue;
    bool all = true;
    for (const std::string& fragment : expected.fragments)
      all = all && trace[i].text.find(fragment) != std::string::npos;
    if (all) return i + 1;
  }
  return trace.size() + 1;
}

// Asserts that the events happen in this order (others may come between).
inline void expect_in_order(const ExecutiveRun& run, const std::vector<Expected>& expected) {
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

}  // namespace ipem::scheduler::testing

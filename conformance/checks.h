#pragma once
// The standard checks of one knowledge source or strategy of a loaded
// plugin, run on the kit's sample plans (samples.h). Each check is a pure
// function of the component and the samples, so the same plugin always
// gets the same report (timings aside).

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "conformance/report.h"
#include "conformance/samples.h"
#include "knowledge_sources/registry.h"

namespace ipem::conformance {

struct CheckOptions {
  // Thread counts the detect-threads check runs FlawDetector with; all must
  // give the same flaws.
  std::vector<int> threads = {1, 2};
  // Block sizes it splits every sample plan's step ids into (a source that
  // ignores the steps it is given reports flaws twice once split).
  std::vector<std::size_t> block_sizes = {32, 3, 1};
  // Flaws per sample plan whose fixes are applied and undone (spread over
  // the list); every fix of such a flaw is tried, up to max_fixes_per_flaw.
  std::size_t max_flaws_per_sample = 32;
  std::size_t max_fixes_per_flaw = 16;
  // The detect budget on a plan of large_plan_steps steps; nullopt skips it.
  std::optional<std::chrono::duration<double>> detect_budget;
  std::size_t large_plan_steps = 1000;
  // Why the budget is skipped, when it is (e.g. a sanitizer build).
  std::string budget_skipped;
  // Knowledge sources with each non-default option setting
  // (option_settings): fewer flaws per sample plan, and fixes per flaw.
  std::size_t max_flaws_per_variant = 4;
  std::size_t max_fixes_per_variant = 4;
  // Changes per sample plan the trigger checks make (changes.h), with the
  // defaults and with each other option setting.
  std::size_t max_changes_per_sample = 48;
  std::size_t max_changes_per_variant = 12;
  // The strategy's planning runs, one per task and thread count: each ends
  // after run_cycles cycles or run_time of wall time, whichever comes first.
  // A run that overruns run_time by far fails, unless check_run_time is off
  // (sanitizer builds, whose timings say nothing about the plugin).
  std::uint64_t run_cycles = 1000;
  std::chrono::duration<double> run_time{1.0};
  bool check_run_time = true;
};

// The non-default settings ("name=value") the option-variation checks try
// for `spec`: an enum's other choices, a bool's other value, an int's or a
// double's minimum and maximum (an unbounded side: the default -/+ 1,000;
// each clamped to [-1,000,000, 1,000,000] within the declared range); none
// for a string. Never the default itself.
std::vector<std::string> option_settings(const knowledge_sources::OptionSpec& spec);

// Checks metadata, detect, fixes, apply and undo of knowledge source
// `index` of `registry`, with its defaults and with each other legal setting
// of each option (option_settings), one at a time.
ComponentReport check_knowledge_source(const knowledge_sources::Registry& registry,
                                       std::uint32_t index, const SampleSet& samples,
                                       const CheckOptions& options);

// Checks metadata, prefer (a deterministic strict weak ordering), that
// every call accepts every flaw class, unknown ones included, and that it
// plans each of the samples' tasks with the built-in knowledge sources
// (valid plans, deterministic run after run and for every thread count).
ComponentReport check_strategy(const knowledge_sources::Registry& registry, std::uint32_t index,
                               const SampleSet& samples, const CheckOptions& options);

// plans-tasks and run-deterministic, part of check_strategy: the strategy
// plans each of the samples' tasks, twice with the first thread count and
// once with each other one (strategy_run_checks.cc).
void check_strategy_runs(const knowledge_sources::Registry& registry, std::uint32_t index,
                         const SampleSet& samples, const CheckOptions& options,
                         ComponentReport& report);

// The flaw class the strategy checks fabricate tasks of: no plugin has it.
inline constexpr const char* kUnknownFlawClass = "conformance-unknown-class";

}  // namespace ipem::conformance

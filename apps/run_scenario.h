#pragma once
// One `ipem run`: its arguments and the run itself, shared by `run`, `demo`
// (run_command.cc) and `replay` (replay_command.cc), which runs a trace's
// scenario again with the trace's arguments and compares the events.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/arguments.h"
#include "apps/command.h"
#include "apps/planner.h"
#include "apps/run_trace.h"
#include "pddl/reader.h"
#include "scheduler/budget.h"
#include "scheduler/executive.h"

namespace ipem::apps {

// The goals were not reached, or a replay differs.
inline constexpr int kExitNotReached = 1;

struct RunArguments {
  std::string scenario;
  PlannerConfig config;
  scheduler::Budget budget;
  std::optional<std::size_t> effectors;
  std::optional<std::uint64_t> seed;
  scheduler::BacktrackPolicy policy = scheduler::BacktrackPolicy::kAfresh;
  std::optional<std::uint64_t> repair_cycles;  // --repair-cycles; unset: the executive's rule
  std::optional<double> cycle_time;
  std::optional<double> horizon;
  std::optional<std::string> trace;
  std::optional<std::string> dot_dir;
  bool realtime = false;
  double speed = 1.0;
  bool interactive = false;
  bool quiet = false;
  // --world "PROGRAM ARGS...": an external world over the effector protocol.
  std::vector<std::string> world_command;
  std::optional<double> world_timeout;  // --world-timeout, seconds
  // How the scenario's domain and problem are read (--strict).
  ReadingOptions reading;
  pddl::ReadOptions read_options;
  // What the trace header records: every argument that decides the run.
  std::vector<std::string> replayable;
};

// Parses the arguments of `ipem run` (`demo`: no SCENARIO expected).
// Throws UsageError.
RunArguments parse_run_arguments(const std::vector<std::string>& args, bool demo);

// Runs `scenario_path` as `parsed` says, printing the trace and the outcome
// to `io`; returns the exit code. With `replayed`, the interventions of a
// recorded interactive run are made again at their cycles; with
// `events_out`, every event's JSON line is kept there.
int run_scenario(const RunArguments& parsed, const std::filesystem::path& scenario_path,
                 CommandIo io, const std::vector<Intervention>* replayed,
                 std::vector<nlohmann::json>* events_out);

}  // namespace ipem::apps

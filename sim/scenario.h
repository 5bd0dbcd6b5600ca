#pragma once
// Scenario files: a domain, a problem and everything the simulator needs
// (sim::SimulationSettings), written as PDDL-style s-expressions so that one
// file tells a whole story, such as the mischievous baby of the paper's
// Figure 1. The format is documented in docs/scenarios.md.
//
// The reader uses the PDDL reader's own lexer and s-expression parser, so
// every refusal is a pddl::ReadError whose message is
// `file:line:col: what was expected, what was found`, like the domain's. It
// resolves every name (actions, objects, predicates, effects as written in
// the schema, Ivar parameters) against the task it reads, and checks what
// sim::validate checks itself, at the place it was written; validate still
// runs last as a safety net.
//
// This is its own library, `ipem_scenario` (ipem_sim + ipem_pddl), because the
// simulator core never reads text and should not have to link the reader.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "blackboard/schema.h"
#include "pddl/reader.h"
#include "sim/effector.h"
#include "sim/settings.h"

namespace ipem::sim {

struct Scenario {
  std::string name;  // as written after `scenario`
  std::filesystem::path file;
  // Resolved against the scenario file's folder when written relative.
  std::filesystem::path domain_file;
  std::filesystem::path problem_file;
  // Shared so it outlives a Simulator, and plans made from it, that keep
  // references into it.
  std::shared_ptr<const blackboard::PlanningTask> task;
  SimulationSettings settings;
  // Simulated time after which a run gives up; none: no limit.
  std::optional<Time> horizon;
  // Simulated time one planning cycle of the executive takes, so that the
  // world can change while the plan is being made; none: planning is
  // instantaneous (scheduler/executive.h).
  std::optional<Time> cycle_time;
};

// Reads `file`. Throws pddl::ReadError: for the scenario's own mistakes at
// their place in `file`; for the domain's or problem's, their own error,
// which names their file. `options` are how the domain and problem are read
// (their warnings, such as a problem naming another domain, go there).
Scenario read_scenario(const std::filesystem::path& file, const pddl::ReadOptions& options = {});

// The same from text in memory, as if read from `as_file`: relative domain
// and problem paths are resolved against its folder, and messages name it.
Scenario read_scenario_text(std::string_view text, const std::filesystem::path& as_file,
                            const pddl::ReadOptions& options = {});

}  // namespace ipem::sim

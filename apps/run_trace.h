#pragma once
// The trace of `ipem run`: one readable line per event for a person, and
// JSON lines (`--trace FILE`) for `ipem replay` and for tools. A trace file
// is a header line (`"type": "run"`, with the arguments the run was given),
// one line per executive event (`"type"` its kind: decision, commitment,
// started, observed, sensed, finished, failed, timed-out, backtracked,
// restarted, waiting, done), one line per change a person made at the
// interactive prompt (`"type": "inject"` / `"fail"`, with the cycle before
// which it happened), and a result line (`"type": "result"`). Every event
// line carries `time` (simulated) and `cycle`. docs/running.md documents
// the fields.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "blackboard/schema.h"
#include "scheduler/executive.h"
#include "sim/world.h"

namespace ipem::apps {

// The version of the trace format, in the header's "trace" field.
inline constexpr int kTraceFormatVersion = 1;

nlohmann::json trace_header(const std::filesystem::path& scenario,
                            const std::vector<std::string>& arguments);
nlohmann::json trace_event(const blackboard::PlanningTask& task,
                           const scheduler::TraceEvent& event);
nlohmann::json trace_result(const scheduler::ExecutionResult& result);

// "[   2.500] #14 commitment  unexecuted-action move(a, u2, c) -> execute".
std::string readable(const scheduler::TraceEvent& event);

// A change a person typed at the interactive prompt, as recorded and
// replayed: facts made true or false now, or a running execution failed.
struct Intervention {
  std::uint64_t cycle = 0;  // made before this cycle
  std::vector<sim::GroundLiteral> changes;
  std::optional<sim::ExecutionId> fail;  // set: fail this execution instead
};
nlohmann::json intervention_json(const blackboard::PlanningTask& task,
                                 const Intervention& intervention);
// Throws std::invalid_argument naming what is wrong.
Intervention intervention_from_json(const blackboard::PlanningTask& task,
                                    const nlohmann::json& line);

// "(on a b)" with names of the task; nullopt and `error` set when it is not
// one ground atom of the domain.
std::optional<blackboard::GroundAtom> parse_ground_atom(const blackboard::PlanningTask& task,
                                                        const std::string& text,
                                                        std::string& error);

}  // namespace ipem::apps

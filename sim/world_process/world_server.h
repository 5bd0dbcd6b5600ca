#pragma once
// The reference world of docs/effector-protocol.md: a sim::Simulator that
// answers one request at a time with the protocol's lines. `ipem-sim-world`
// (main.cc) serves it over stdin and stdout, so any ProcessEffector test or
// user has a world that behaves exactly like the in-process simulator; the
// tests' misbehaving world wraps the same class to break the rules on
// purpose, which keeps this code free of test switches.

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "blackboard/schema.h"
#include "sim/effector.h"
#include "sim/settings.h"
#include "sim/simulator.h"

namespace ipem::sim {

// `DOMAIN PROBLEM [--effectors N] [--duration D] [--sense ACTION:PARAMETER=OBJECT]...`:
// how many effectors, every action's duration (default 1), and the object
// the world reveals for an Ivar parameter (by name, without '?').
struct WorldCommandLine {
  std::filesystem::path domain;
  std::filesystem::path problem;
  std::size_t effectors = 1;
  std::optional<Time> duration;
  std::vector<std::string> senses;  // "ACTION:PARAMETER=OBJECT"
};

// Throws std::invalid_argument naming the argument it cannot use.
WorldCommandLine parse_world_command_line(const std::vector<std::string>& arguments);
// Default SimulationSettings with the command line's changes; throws
// std::invalid_argument for a --sense that names nothing in `task`.
SimulationSettings world_settings(const blackboard::PlanningTask& task,
                                  const WorldCommandLine& command_line);

class WorldServer {
 public:
  // `task` must outlive the server. Throws std::invalid_argument as
  // Simulator does.
  WorldServer(const blackboard::PlanningTask& task, SimulationSettings settings);

  // The first line: protocol 1, effectors, every action's time-out. Ordered
  // JSON, so "type" comes first in every line a person reads.
  nlohmann::ordered_json hello() const;
  // The lines answering `request`, in order. None for `bye` (then done()),
  // for a type this world does not know (a newer ipem's, to be ignored), and
  // for a request it cannot use, which `problem` then says for stderr.
  std::vector<nlohmann::ordered_json> answer(const nlohmann::ordered_json& request,
                                             std::string& problem);
  bool done() const { return done_; }
  const Simulator& simulator() const { return simulator_; }

 private:
  std::vector<nlohmann::ordered_json> start(const nlohmann::ordered_json& request,
                                            std::string& problem);
  std::vector<nlohmann::ordered_json> cancel(const nlohmann::ordered_json& request,
                                             std::string& problem);
  std::vector<nlohmann::ordered_json> advance(const nlohmann::ordered_json& request,
                                              std::string& problem);
  nlohmann::ordered_json observation(const Observation& observed) const;
  nlohmann::ordered_json next() const;
  std::string name(blackboard::ObjectId object) const;

  const blackboard::PlanningTask& task_;
  Simulator simulator_;
  // The simulator numbers executions itself; the wire uses ipem's numbers.
  std::map<ExecutionId, ExecutionId> to_ipem_;
  std::map<ExecutionId, ExecutionId> to_simulator_;
  bool done_ = false;
};

// Writes the hello, then answers each line of `in` on `out` (flushed after
// every request) until bye or end of input; problems go to `err`, prefixed
// with `program`. Returns the exit status: 0.
int serve(WorldServer& server, std::istream& in, std::ostream& out, std::ostream& err,
          const std::string& program);

}  // namespace ipem::sim

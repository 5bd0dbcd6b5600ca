// `ipem replay TRACE`: runs a trace's scenario again and compares the events.

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "apps/arguments.h"
#include "apps/command.h"
#include "apps/run_scenario.h"
#include "apps/run_trace.h"
#include "pddl/reader.h"
#include "sim/scenario.h"

namespace ipem::apps {
namespace {

using nlohmann::json;

// Reads a trace, runs its scenario again with its arguments and the
// interventions it recorded, and compares event by event.
int run_replay(const std::vector<std::string>& args, CommandIo io) {
  std::vector<std::string> files;
  parse_command_line(args, po::options_description(),
                     [&files](const std::string& file) { files.push_back(file); });
  if (files.size() != 1) throw UsageError("expected one TRACE file");
  const std::string& trace = files[0];
  std::ifstream in(trace);
  if (!in) {
    io.err << "ipem replay: cannot read " << trace << "\n";
    return kExitBadInput;
  }
  json header;
  std::vector<json> recorded;
  std::vector<json> intervention_lines;
  std::size_t line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    json value = json::parse(line, nullptr, false);
    if (value.is_discarded() || !value.is_object() || !value.contains("type") ||
        !value["type"].is_string()) {
      io.err << trace << ":" << line_number << ": error: not a trace line (a JSON object "
             << "with a \"type\")\n";
      return kExitBadInput;
    }
    const std::string type = value["type"].get<std::string>();
    if (line_number == 1) {
      if (type != "run" || !value.contains("scenario") || !value["scenario"].is_string() ||
          !value.contains("arguments") || !value["arguments"].is_array()) {
        io.err << trace << ":1: error: a trace starts with its \"run\" header\n";
        return kExitBadInput;
      }
      header = std::move(value);
    } else if (type == "inject" || type == "fail") {
      intervention_lines.push_back(std::move(value));
    } else if (type != "result") {
      recorded.push_back(std::move(value));
    }
  }
  if (header.is_null()) {
    io.err << trace << ": error: the trace is empty\n";
    return kExitBadInput;
  }
  std::vector<std::string> run_args;
  for (const json& arg : header["arguments"])
    if (arg.is_string()) run_args.push_back(arg.get<std::string>());
  run_args.push_back("--quiet");
  const std::string scenario = header["scenario"].get<std::string>();
  run_args.push_back(scenario);
  const RunArguments parsed = parse_run_arguments(run_args, false);

  sim::Scenario read;
  try {
    read = sim::read_scenario(scenario);
  } catch (const pddl::ReadError& e) {
    io.err << e.diagnostic().where() << ": error: " << e.diagnostic().message << "\n";
    return kExitBadInput;
  }
  std::vector<Intervention> interventions;
  try {
    for (const json& line : intervention_lines)
      interventions.push_back(intervention_from_json(*read.task, line));
  } catch (const std::invalid_argument& e) {
    io.err << trace << ": error: an intervention line: " << e.what() << "\n";
    return kExitBadInput;
  }
  std::vector<json> replayed;
  std::ostringstream discard;
  const int code =
      run_scenario(parsed, scenario, CommandIo{discard, io.err}, &interventions, &replayed);
  const std::size_t common = std::min(recorded.size(), replayed.size());
  for (std::size_t i = 0; i < common; ++i)
    if (recorded[i] != replayed[i]) {
      io.out << "replay differs at event " << i + 1 << ":\n  trace:  " << recorded[i].dump()
             << "\n  replay: " << replayed[i].dump() << "\n";
      return kExitNotReached;
    }
  if (recorded.size() != replayed.size()) {
    io.out << "replay differs: the trace has " << recorded.size() << " events, the replay "
           << replayed.size() << "\n";
    return kExitNotReached;
  }
  io.out << "replay: the same " << recorded.size() << " events (exit " << code << ")\n";
  return kExitOk;
}

}  // namespace

Command replay_command() {
  return Command{"replay",
                 "Run a trace's scenario again and check the same events happen",
                 "ipem replay TRACE",
                 "Runs the scenario of a trace written by 'ipem run --trace' again, with the same\n"
                 "arguments and the changes typed at the interactive prompt, and compares the two\n"
                 "event by event. Exit 0 when they are the same; 1 at the first difference, which\n"
                 "it prints; 2 when the trace cannot be read.\n",
                 nullptr,
                 &run_replay};
}

}  // namespace ipem::apps

#include "sim/world_process/world_server.h"

#include <cmath>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <utility>

namespace ipem::sim {

namespace bb = ipem::blackboard;
using json = nlohmann::ordered_json;

namespace {

std::optional<std::uint32_t> find_named(const bb::SymbolTable& symbols, const auto& items,
                                        const std::string& name) {
  auto symbol = symbols.find(name);
  for (std::uint32_t i = 0; symbol && i < items.size(); ++i) {
    if (items[i].name == *symbol) return i;
  }
  return std::nullopt;
}

json refused(const json& execution, const char* status, std::string message) {
  return {{"type", "refused"},
          {"execution", execution},
          {"status", status},
          {"message", std::move(message)}};
}

}  // namespace

WorldCommandLine parse_world_command_line(const std::vector<std::string>& arguments) {
  WorldCommandLine result;
  std::vector<std::string> files;
  for (std::size_t i = 0; i < arguments.size(); ++i) {
    std::string option = arguments[i];
    std::string value;
    if (option.rfind("--", 0) != 0) {
      files.push_back(option);
      continue;
    }
    if (auto equals = option.find('='); equals != std::string::npos) {
      value = option.substr(equals + 1);
      option.resize(equals);
    } else if (i + 1 < arguments.size()) {
      value = arguments[++i];
    } else {
      throw std::invalid_argument(option + " needs a value");
    }
    if (option != "--effectors" && option != "--duration" && option != "--sense") {
      throw std::invalid_argument("unknown option " + option);
    }
    try {
      if (option == "--effectors") {
        std::size_t used = 0;
        result.effectors = std::stoul(value, &used);
        if (used != value.size() || result.effectors == 0) throw std::invalid_argument(value);
      } else if (option == "--duration") {
        std::size_t used = 0;
        result.duration = std::stod(value, &used);
        if (used != value.size()) throw std::invalid_argument(value);
      } else {
        result.senses.push_back(value);
      }
    } catch (const std::logic_error&) {  // stoul/stod's and ours
      throw std::invalid_argument("cannot use " + option + " " + value);
    }
  }
  if (files.size() != 2) throw std::invalid_argument("expected DOMAIN and PROBLEM files");
  result.domain = files[0];
  result.problem = files[1];
  return result;
}

SimulationSettings world_settings(const bb::PlanningTask& task,
                                  const WorldCommandLine& command_line) {
  SimulationSettings settings;
  settings.effectors = command_line.effectors;
  if (command_line.duration) {
    for (bb::ActionId a = 0; a < task.domain.actions.size(); ++a) {
      settings.actions[a].duration = *command_line.duration;
    }
  }
  for (const std::string& sense : command_line.senses) {
    const auto colon = sense.find(':');
    const auto equals = sense.find('=');
    if (colon == std::string::npos || equals == std::string::npos || equals < colon) {
      throw std::invalid_argument("--sense " + sense + ": expected ACTION:PARAMETER=OBJECT");
    }
    const bb::SymbolTable& symbols = task.domain.symbols;
    auto action = find_named(symbols, task.domain.actions, sense.substr(0, colon));
    auto parameter = action ? find_named(symbols, task.domain.actions[*action].parameters,
                                         sense.substr(colon + 1, equals - colon - 1))
                            : std::nullopt;
    auto object = find_named(symbols, task.problem.objects, sense.substr(equals + 1));
    if (!action || !parameter || !object) {
      throw std::invalid_argument("--sense " + sense + ": no such action, parameter or object");
    }
    settings.actions[*action].sensed[*parameter] = *object;
  }
  return settings;
}

WorldServer::WorldServer(const bb::PlanningTask& task, SimulationSettings settings)
    : task_(task), simulator_(task, std::move(settings)) {}

std::string WorldServer::name(bb::ObjectId object) const {
  return task_.domain.symbols.name(task_.problem.objects[object].name);
}

json WorldServer::next() const {
  auto next = simulator_.next_event_time();
  return next ? json(*next) : json(nullptr);
}

json WorldServer::hello() const {
  json timeouts = json::object();
  for (bb::ActionId a = 0; a < task_.domain.actions.size(); ++a) {
    timeouts[task_.domain.symbols.name(task_.domain.actions[a].name)] = simulator_.timeout(a);
  }
  return {{"type", "hello"},
          {"protocol", 1},
          {"effectors", simulator_.effector_count()},
          {"timeouts", timeouts},
          // What an action without settings would time out after: 2 x the
          // default duration.
          {"default_timeout", ActionSettings{}.timeout.value_or(2 * ActionSettings{}.duration)},
          {"time", simulator_.now()},
          {"next", next()}};
}

std::vector<json> WorldServer::answer(const json& request, std::string& problem) {
  problem.clear();
  if (!request.is_object() || !request.contains("type") || !request["type"].is_string()) {
    problem = "not a request: " + request.dump();
    return {};
  }
  const std::string& type = request["type"].get_ref<const std::string&>();
  if (type == "start") return start(request, problem);
  if (type == "cancel") return cancel(request, problem);
  if (type == "advance") return advance(request, problem);
  if (type == "bye") done_ = true;
  return {};  // bye, or a newer ipem's message: ignored
}

std::vector<json> WorldServer::start(const json& request, std::string& problem) {
  if (!request.contains("execution") || !request["execution"].is_number_unsigned()) {
    problem = "start without an execution number";
    return {};
  }
  const json& execution = request["execution"];
  if (to_simulator_.contains(execution.get<ExecutionId>())) {
    return {refused(execution, "bad-arguments",
                    "execution " + execution.dump() + " was started before")};
  }
  const std::string action_name = request.value("action", json()).is_string()
                                      ? request["action"].get<std::string>()
                                      : std::string();
  auto action = find_named(task_.domain.symbols, task_.domain.actions, action_name);
  if (!action) return {refused(execution, "unknown-action", "no action \"" + action_name + "\"")};
  if (!request.contains("args") || !request["args"].is_array()) {
    return {refused(execution, "bad-arguments", "no \"args\" array")};
  }
  GroundAction ground{*action, {}};
  for (const json& arg : request["args"]) {
    if (arg.is_null()) {
      ground.args.push_back(std::nullopt);
      continue;
    }
    auto object = arg.is_string() ? find_named(task_.domain.symbols, task_.problem.objects,
                                               arg.get<std::string>())
                                  : std::nullopt;
    if (!object) return {refused(execution, "bad-arguments", "no object " + arg.dump())};
    ground.args.push_back(object);
  }
  StartResult result = simulator_.start(ground);
  switch (result.status) {
    case StartStatus::kStarted:
      break;
    case StartStatus::kNoFreeEffector:
      return {refused(execution, "no-free-effector", result.message)};
    case StartStatus::kUnknownAction:
      return {refused(execution, "unknown-action", result.message)};
    case StartStatus::kBadArguments:
      return {refused(execution, "bad-arguments", result.message)};
  }
  to_ipem_[result.execution] = execution.get<ExecutionId>();
  to_simulator_[execution.get<ExecutionId>()] = result.execution;
  return {{{"type", "started"},
           {"execution", execution},
           {"effector", result.effector},
           {"next", next()}}};
}

std::vector<json> WorldServer::cancel(const json& request, std::string& problem) {
  if (!request.contains("execution") || !request["execution"].is_number_unsigned()) {
    problem = "cancel without an execution number";
    return {};
  }
  const json& execution = request["execution"];
  auto known = to_simulator_.find(execution.get<ExecutionId>());
  const bool running = known != to_simulator_.end() && simulator_.cancel(known->second);
  return {
      {{"type", "cancelled"}, {"execution", execution}, {"running", running}, {"next", next()}}};
}

std::vector<json> WorldServer::advance(const json& request, std::string& problem) {
  if (!request.contains("until") || !request["until"].is_number()) {
    problem = "advance without an \"until\" time";
    return {};
  }
  const Time until = request["until"].get<double>();
  if (!std::isfinite(until) || until < simulator_.now()) {
    problem = "advance until " + request["until"].dump() + ", before now";
    return {};
  }
  std::vector<json> lines;
  for (const Observation& observed : simulator_.advance_until(until)) {
    lines.push_back(observation(observed));
  }
  lines.push_back({{"type", "now"}, {"time", until}, {"next", next()}});
  return lines;
}

json WorldServer::observation(const Observation& observed) const {
  static constexpr const char* kTypes[] = {"added", "deleted", "sensed", "finished", "failed"};
  json line = {{"type", kTypes[static_cast<int>(observed.kind)]}, {"time", observed.time}};
  line["execution"] = observed.execution ? json(to_ipem_.at(*observed.execution)) : json(nullptr);
  switch (observed.kind) {
    case Observation::Kind::kFactAdded:
    case Observation::Kind::kFactDeleted: {
      json fact = json::array();
      fact.push_back(
          task_.domain.symbols.name(task_.domain.predicates[observed.fact.predicate].name));
      for (bb::ObjectId arg : observed.fact.args) fact.push_back(name(arg));
      line["fact"] = fact;
      break;
    }
    case Observation::Kind::kSensed: {
      json args = json::array();
      for (bb::ObjectId arg : observed.bindings) args.push_back(name(arg));
      line["args"] = args;
      break;
    }
    case Observation::Kind::kFinished:
      break;
    case Observation::Kind::kFailed:
      line["reason"] = observed.reason;
      break;
  }
  return line;
}

int serve(WorldServer& server, std::istream& in, std::ostream& out, std::ostream& err,
          const std::string& program) {
  out << server.hello().dump() << '\n' << std::flush;
  std::string line;
  std::string problem;
  while (!server.done() && std::getline(in, line)) {
    json request = json::parse(line, nullptr, false);
    if (request.is_discarded()) {
      err << program << ": not JSON, ignored: " << line << '\n';
      continue;
    }
    for (const json& answer : server.answer(request, problem)) out << answer.dump() << '\n';
    out << std::flush;
    if (!problem.empty()) err << program << ": " << problem << ", ignored\n";
  }
  return 0;
}

}  // namespace ipem::sim

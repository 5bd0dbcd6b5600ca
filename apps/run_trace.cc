#include "apps/run_trace.h"

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace ipem::apps {

namespace bb = ipem::blackboard;
using nlohmann::json;
using scheduler::TraceEvent;

namespace {

std::string object_name(const bb::PlanningTask& task, bb::ObjectId object) {
  return task.domain.name_of(task.problem.objects[object]);
}

json atom_json(const bb::PlanningTask& task, const bb::GroundAtom& atom) {
  json out = json::array();
  out.push_back(task.domain.name_of(task.domain.predicates[atom.predicate]));
  for (bb::ObjectId object : atom.args) out.push_back(object_name(task, object));
  return out;
}

std::optional<bb::ObjectId> find_object(const bb::PlanningTask& task, const std::string& name) {
  const std::optional<bb::Symbol> symbol = task.domain.symbols.find(name);
  if (!symbol) return std::nullopt;
  for (bb::ObjectId o = 0; o < task.problem.objects.size(); ++o)
    if (task.problem.objects[o].name == *symbol) return o;
  return std::nullopt;
}

std::optional<bb::GroundAtom> atom_from_names(const bb::PlanningTask& task,
                                              const std::vector<std::string>& names,
                                              std::string& error) {
  if (names.empty()) {
    error = "an atom needs a predicate";
    return std::nullopt;
  }
  const std::optional<bb::Symbol> symbol = task.domain.symbols.find(names[0]);
  std::optional<bb::PredicateId> predicate;
  if (symbol)
    for (bb::PredicateId p = 0; p < task.domain.predicates.size(); ++p)
      if (task.domain.predicates[p].name == *symbol) predicate = p;
  if (!predicate) {
    error = "unknown predicate '" + names[0] + "'";
    return std::nullopt;
  }
  const std::size_t arity = task.domain.predicates[*predicate].parameters.size();
  if (names.size() - 1 != arity) {
    error = "'" + names[0] + "' takes " + std::to_string(arity) + " argument(s), not " +
            std::to_string(names.size() - 1);
    return std::nullopt;
  }
  bb::GroundAtom atom{*predicate, {}};
  for (std::size_t i = 1; i < names.size(); ++i) {
    const std::optional<bb::ObjectId> object = find_object(task, names[i]);
    if (!object) {
      error = "unknown object '" + names[i] + "'";
      return std::nullopt;
    }
    atom.args.push_back(*object);
  }
  return atom;
}

}  // namespace

json trace_header(const std::filesystem::path& scenario,
                  const std::vector<std::string>& arguments) {
  return json{{"type", "run"},
              {"trace", kTraceFormatVersion},
              {"ipem", IPEM_VERSION},
              {"scenario", scenario.string()},
              {"arguments", arguments}};
}

json trace_event(const bb::PlanningTask& task, const TraceEvent& event) {
  json out{{"type", std::string(scheduler::to_string(event.kind))},
           {"time", event.time},
           {"cycle", event.cycle},
           {"text", event.text}};
  if (event.decision)
    out["decision"] = json{{"knowledge_source", event.decision->knowledge_source},
                           {"flaw_class", event.decision->flaw_class},
                           {"flaw", event.decision->flaw},
                           {"fix", event.decision->fix_kind},
                           {"backtrackable", event.decision->backtrackable}};
  if (event.observation && (event.observation->kind == sim::Observation::Kind::kFactAdded ||
                            event.observation->kind == sim::Observation::Kind::kFactDeleted)) {
    out["fact"] = atom_json(task, event.observation->fact);
    out["added"] = event.observation->kind == sim::Observation::Kind::kFactAdded;
  }
  if (event.observation && event.observation->kind == sim::Observation::Kind::kSensed) {
    json values = json::array();
    for (bb::ObjectId object : event.observation->bindings)
      values.push_back(object_name(task, object));
    out["bindings"] = values;
  }
  if (event.execution) out["execution"] = *event.execution;
  if (event.step != bb::kNoStep) out["step"] = event.step;
  return out;
}

json trace_result(const scheduler::ExecutionResult& result) {
  return json{{"type", "result"},
              {"outcome", std::string(scheduler::to_string(result.outcome))},
              {"message", result.message},
              {"time", result.time},
              {"cycles", result.cycles},
              {"executions", result.executions},
              {"observations", result.observations},
              {"commitments", result.commitments},
              {"restarts", result.restarts}};
}

std::string readable(const TraceEvent& event) {
  char head[48];
  std::snprintf(head, sizeof head, "[%9.3f] #%-5llu %-12s", event.time,
                static_cast<unsigned long long>(event.cycle),
                std::string(scheduler::to_string(event.kind)).c_str());
  return std::string(head) + event.text;
}

json intervention_json(const bb::PlanningTask& task, const Intervention& intervention) {
  if (intervention.fail)
    return json{{"type", "fail"}, {"cycle", intervention.cycle}, {"execution", *intervention.fail}};
  json changes = json::array();
  for (const sim::GroundLiteral& change : intervention.changes)
    changes.push_back(json{{"fact", atom_json(task, change.atom)}, {"added", change.positive}});
  return json{{"type", "inject"}, {"cycle", intervention.cycle}, {"changes", changes}};
}

Intervention intervention_from_json(const bb::PlanningTask& task, const json& line) {
  Intervention out;
  if (!line.contains("cycle") || !line["cycle"].is_number_unsigned())
    throw std::invalid_argument("an intervention needs a whole 'cycle'");
  out.cycle = line["cycle"].get<std::uint64_t>();
  if (line.value("type", "") == "fail") {
    if (!line.contains("execution") || !line["execution"].is_number_unsigned())
      throw std::invalid_argument("a 'fail' line needs a whole 'execution'");
    out.fail = line["execution"].get<sim::ExecutionId>();
    return out;
  }
  if (!line.contains("changes") || !line["changes"].is_array())
    throw std::invalid_argument("an 'inject' line needs a 'changes' array");
  for (const json& change : line["changes"]) {
    if (!change.is_object() || !change.contains("fact") || !change["fact"].is_array() ||
        !change.contains("added") || !change["added"].is_boolean())
      throw std::invalid_argument("a change needs a 'fact' array and an 'added' boolean");
    std::vector<std::string> names;
    for (const json& name : change["fact"]) {
      if (!name.is_string()) throw std::invalid_argument("a fact is an array of names");
      names.push_back(name.get<std::string>());
    }
    std::string error;
    const std::optional<bb::GroundAtom> atom = atom_from_names(task, names, error);
    if (!atom) throw std::invalid_argument(error);
    out.changes.push_back(sim::GroundLiteral{*atom, change["added"].get<bool>()});
  }
  return out;
}

std::optional<bb::GroundAtom> parse_ground_atom(const bb::PlanningTask& task,
                                                const std::string& text, std::string& error) {
  std::string inner = text;
  const std::size_t open = inner.find('('), close = inner.rfind(')');
  if (open == std::string::npos || close == std::string::npos || close < open) {
    error = "write a fact as (predicate object ...)";
    return std::nullopt;
  }
  inner = inner.substr(open + 1, close - open - 1);
  std::istringstream words(inner);
  std::vector<std::string> names;
  for (std::string word; words >> word;) names.push_back(word);
  return atom_from_names(task, names, error);
}

}  // namespace ipem::apps

#include "sim/process_wire.h"

#include <cmath>
#include <set>
#include <sstream>

namespace ipem::sim::wire {

namespace bb = ipem::blackboard;
using json = nlohmann::json;

namespace {

const std::set<std::string, std::less<>> kMessageTypes = {
    "hello",   "started", "refused",  "cancelled", "added",
    "deleted", "sensed",  "finished", "failed",    "now"};

}  // namespace

bool known_message_type(std::string_view type) { return kMessageTypes.contains(type); }

std::string number(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

const json& required(const json& message, const char* name) {
  auto found = message.find(name);
  if (found == message.end()) throw WireError(std::string("no \"") + name + "\" field");
  return *found;
}

std::uint64_t get_unsigned(const json& message, const char* name) {
  const json& value = required(message, name);
  if (!value.is_number_unsigned()) {
    throw WireError(std::string("\"") + name + "\" is not a non-negative integer");
  }
  return value.get<std::uint64_t>();
}

Time get_time(const json& message, const char* name) {
  const json& value = required(message, name);
  if (!value.is_number() || !std::isfinite(value.get<double>())) {
    throw WireError(std::string("\"") + name + "\" is not a finite number");
  }
  return value.get<double>();
}

std::optional<std::optional<Time>> get_next(const json& message, bool must_be_present,
                                            Time not_before) {
  auto found = message.find("next");
  if (found == message.end()) {
    if (must_be_present) throw WireError("no \"next\" field");
    return std::nullopt;
  }
  if (found->is_null()) return std::optional<Time>();
  Time next = get_time(message, "next");
  if (next < not_before) {
    throw WireError("\"next\" " + number(next) + " is before " + number(not_before));
  }
  return std::optional<Time>(next);
}

std::string get_string(const json& message, const char* name, std::string otherwise) {
  auto found = message.find(name);
  if (found == message.end() || found->is_null()) return otherwise;
  if (!found->is_string()) throw WireError(std::string("\"") + name + "\" is not a string");
  return found->get<std::string>();
}

Names::Names(const bb::PlanningTask& task) : task_(task) {
  for (bb::ObjectId i = 0; i < task_.problem.objects.size(); ++i)
    objects_.emplace(task_.problem.objects[i].name, i);
  for (bb::PredicateId i = 0; i < task_.domain.predicates.size(); ++i)
    predicates_.emplace(task_.domain.predicates[i].name, i);
  for (bb::ActionId i = 0; i < task_.domain.actions.size(); ++i)
    actions_.emplace(task_.domain.actions[i].name, i);
}

bb::GroundAtom Names::fact(const json& fact) const {
  if (!fact.is_array() || fact.empty() || !fact[0].is_string()) {
    throw WireError("\"fact\" is not an array [predicate, object...]");
  }
  const std::string& name = fact[0].get_ref<const std::string&>();
  auto symbol = task_.domain.symbols.find(name);
  auto predicate = symbol ? predicates_.find(*symbol) : predicates_.end();
  if (predicate == predicates_.end()) throw WireError("unknown predicate \"" + name + "\"");
  bb::GroundAtom atom;
  atom.predicate = predicate->second;
  const std::size_t arity = task_.domain.predicates[atom.predicate].parameters.size();
  if (fact.size() - 1 != arity) {
    throw WireError("(" + name + ") takes " + std::to_string(arity) + " arguments, not " +
                    std::to_string(fact.size() - 1));
  }
  for (std::size_t i = 1; i < fact.size(); ++i) atom.args.push_back(object(fact[i]));
  return atom;
}

bb::ObjectId Names::object(const json& name) const {
  if (!name.is_string()) throw WireError("an object is not a name: " + name.dump());
  auto symbol = task_.domain.symbols.find(name.get_ref<const std::string&>());
  auto object = symbol ? objects_.find(*symbol) : objects_.end();
  if (object == objects_.end()) {
    throw WireError("unknown object \"" + name.get<std::string>() + "\"");
  }
  return object->second;
}

std::optional<bb::ActionId> Names::action(std::string_view name) const {
  auto symbol = task_.domain.symbols.find(std::string(name));
  auto action = symbol ? actions_.find(*symbol) : actions_.end();
  if (action == actions_.end()) return std::nullopt;
  return action->second;
}

}  // namespace ipem::sim::wire

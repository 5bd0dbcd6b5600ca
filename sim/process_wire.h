#pragma once
// The words of docs/effector-protocol.md as ProcessEffector reads them:
// names on the wire resolved against the task (objects, predicates, actions
// by name, never by ipem's ids), and the typed fields of a JSON line. Every
// reader throws WireError with the reason a line is unusable; the effector
// turns it into a warning and skips the line. Kept apart from
// process_effector.cc so that file can be about the conversation (which
// request, which answer, when to give up) and this one about the words.

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "blackboard/schema.h"
#include "sim/effector.h"

namespace ipem::sim::wire {

// Why a line of the program's output cannot be used.
struct WireError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Whether `type` is a message type of the protocol (hello, started, ...).
bool known_message_type(std::string_view type);

// A number as the messages print it (3.5, not 3.500000).
std::string number(double value);

// The field, or WireError "no "NAME" field".
const nlohmann::json& required(const nlohmann::json& message, const char* name);
// A non-negative integer field.
std::uint64_t get_unsigned(const nlohmann::json& message, const char* name);
// A finite number field.
Time get_time(const nlohmann::json& message, const char* name);
// "next": a time not before `not_before`, or null for nothing pending;
// nullopt when absent and not `must_be_present`.
std::optional<std::optional<Time>> get_next(const nlohmann::json& message, bool must_be_present,
                                            Time not_before);
// A string field, or `otherwise` when absent or null.
std::string get_string(const nlohmann::json& message, const char* name, std::string otherwise);

// The task's names, resolved to ids. `task` must outlive it.
class Names {
 public:
  explicit Names(const blackboard::PlanningTask& task);

  // ["on", "a", "b"] -> the ground atom; WireError for another shape, an
  // unknown predicate or object, or the wrong arity.
  blackboard::GroundAtom fact(const nlohmann::json& fact) const;
  // "a" -> its object id; WireError for a non-string or an unknown name.
  blackboard::ObjectId object(const nlohmann::json& name) const;
  // An action's id by name; nullopt for a name the task does not have.
  std::optional<blackboard::ActionId> action(std::string_view name) const;

 private:
  const blackboard::PlanningTask& task_;
  std::map<blackboard::Symbol, blackboard::ObjectId> objects_;
  std::map<blackboard::Symbol, blackboard::PredicateId> predicates_;
  std::map<blackboard::Symbol, blackboard::ActionId> actions_;
};

}  // namespace ipem::sim::wire

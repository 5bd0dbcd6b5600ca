#include "blackboard/method_preconditions.h"

#include <string>

namespace ipem::blackboard {
namespace {

std::string synthetic_name(const blackboard::Domain& domain, const blackboard::Method& method) {
  return std::string(kMethodPreconditionPrefix) + domain.symbols.name(method.name);
}

std::optional<blackboard::ActionId> find_action(const blackboard::Domain& domain,
                                                blackboard::Symbol name) {
  for (blackboard::ActionId a = 0; a < domain.actions.size(); ++a)
    if (domain.actions[a].name == name) return a;
  return std::nullopt;
}

}  // namespace

bool has_method_precondition(const blackboard::Method& method) {
  return !method.precondition.literals.empty() || !method.precondition.equalities.empty();
}

std::size_t prepare_hierarchical_task(blackboard::PlanningTask& task) {
  blackboard::Domain& domain = task.domain;
  std::size_t added = 0;
  for (const blackboard::Method& method : domain.methods) {
    if (!has_method_precondition(method)) continue;
    const blackboard::Symbol name = domain.symbols.intern(synthetic_name(domain, method));
    if (find_action(domain, name)) continue;
    blackboard::ActionSchema action;
    action.name = name;
    action.parameters = method.parameters;
    action.precondition = method.precondition;
    action.location = method.location;
    domain.actions.push_back(std::move(action));
    ++added;
  }
  return added;
}

std::optional<blackboard::ActionId> method_precondition_action(const blackboard::Domain& domain,
                                                               blackboard::MethodId method) {
  if (method >= domain.methods.size()) return std::nullopt;
  const std::optional<blackboard::Symbol> name =
      domain.symbols.find(synthetic_name(domain, domain.methods[method]));
  if (!name) return std::nullopt;
  return find_action(domain, *name);
}

bool is_synthetic_name(std::string_view name) { return name.starts_with(kSyntheticPrefix); }

bool is_synthetic_action(const blackboard::Domain& domain, blackboard::ActionId action) {
  return action < domain.actions.size() &&
         is_synthetic_name(domain.symbols.name(domain.actions[action].name));
}

}  // namespace ipem::blackboard

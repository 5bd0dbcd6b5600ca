#pragma once
// Actions the planner adds for its own bookkeeping and that are never part
// of a solution: blackboard::prepare_hierarchical_task
// (blackboard/method_preconditions.h) makes one
// `__method_precondition_<method>` action per HDDL method with a
// precondition, and expand adds a step of it to each such expansion. The
// solution layer sits below the plugins and must not link them, so it
// recognises these actions by the same rule as is_synthetic_name there: PDDL
// and HDDL names start with a letter, so only the planner can make a name
// that starts with `__`. Keep the two prefixes equal.

#include <string_view>

#include "blackboard/schema.h"

namespace ipem::solution {

inline constexpr std::string_view kSyntheticActionPrefix = "__";

inline bool is_synthetic_action(const blackboard::Domain& domain, blackboard::ActionId action) {
  return action < domain.actions.size() &&
         domain.symbols.name(domain.actions[action].name).starts_with(kSyntheticActionPrefix);
}

}  // namespace ipem::solution

#pragma once
// The ground atom a plan literal stands for under the plan's bindings.

#include <optional>

#include "blackboard/plan.h"

namespace ipem::blackboard {

// `literal`'s atom with every argument replaced by the object its class is
// bound to; nullopt while some argument is unbound. The sign is left out.
inline std::optional<GroundAtom> ground_literal(const Plan& plan, const PlanLiteral& literal) {
  GroundAtom atom{literal.predicate, {}};
  for (const VarId arg : literal.args) {
    const std::optional<ObjectId> value = plan.bindings().value(arg);
    if (!value) return std::nullopt;
    atom.args.push_back(*value);
  }
  return atom;
}

}  // namespace ipem::blackboard

#pragma once
// Canonical names for the parts of a plan, shared by Plan::dump(), the
// well-formedness messages and the DOT export so they all read alike.

#include <string>
#include <vector>

#include "blackboard/plan.h"

namespace ipem::blackboard {

// Names a node by its class: the constant the class is bound to, else
// `?x<n>` with n the smallest variable of the class, so the name depends on
// the classes only and not on union-find internals. Built once per text
// (one pass over the nodes); invalid once the plan changes.
class PlanNamer {
 public:
  explicit PlanNamer(const Plan& plan);

  std::string node(VarId node) const;
  // The node itself, ignoring its class (for constraints as posted).
  std::string raw_node(VarId node) const;
  std::string object(ObjectId object) const;
  // `on(a, ?x12)`, `not clear(?x3)`.
  std::string literal(const PlanLiteral& literal) const;
  std::string atom(const GroundAtom& atom) const;
  // `move(a, ?x12)`, `BEGIN`, `END`; `END(?x7, r1)` for a goal with variables.
  std::string step(StepId step) const;
  // `s3 move(a, ?x12)`.
  std::string labelled_step(StepId step) const;
  // `step s3`, `range r2`, `owner 17`, `none`.
  static std::string owner(ConstraintOwner owner);

 private:
  const Plan& plan_;
  std::vector<VarId> smallest_member_;  // indexed by class representative
};

}  // namespace ipem::blackboard

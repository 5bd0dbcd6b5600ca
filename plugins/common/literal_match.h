#pragma once
// Cheap, conservative tests of whether two literals could be made to match,
// shared by the knowledge sources that look for producers (reduce) and
// clobberers (linearize). "Possibly" here errs towards yes: a candidate it
// lets through may still fail when the plan posts the bindings (the fix is
// then not applicable), but one it rejects could never be posted.

#include <span>
#include <vector>

#include "blackboard/codesignation.h"
#include "blackboard/plan.h"
#include "blackboard/schema.h"

namespace ipem::plugins::common {

// Every pair a[i], b[i] necessarily codesignates. Sizes must agree.
bool necessarily_codesignate_all(const blackboard::Codesignation& bindings,
                                 std::span<const blackboard::VarId> a,
                                 std::span<const blackboard::VarId> b);

// Every pair a[i], b[i] possibly codesignates, and no two positions
// contradict each other: where a[i] and a[j] necessarily codesignate, b[i]
// and b[j] must possibly codesignate, and the other way round.
bool possibly_codesignate_all(const blackboard::Codesignation& bindings,
                              std::span<const blackboard::VarId> a,
                              std::span<const blackboard::VarId> b);

// Whether a fresh instance of a schema literal's arguments (`terms` over
// `parameters`: a constant, or a parameter of its declared type) could
// codesignate position by position with `nodes`: a constant must possibly
// codesignate with its node, a parameter's type must fit an object the node
// may still denote, and a parameter used twice needs nodes that possibly
// codesignate.
bool fresh_terms_could_match(const blackboard::Plan& plan,
                             const std::vector<blackboard::Parameter>& parameters,
                             const std::vector<blackboard::Term>& terms,
                             std::span<const blackboard::VarId> nodes);

}  // namespace ipem::plugins::common

#pragma once
// The changes the trigger checks (triggers-complete, anchors-complete;
// trigger_checks.cc) make to each sample plan: every kind of blackboard
// event, alone where the plan's mutators allow it (an order, a binding, a
// separation, a withdrawal, a CWD fact, a step state, a step, a variable,
// an Ivar settled), and the fixes of the built-in knowledge sources, which
// bring the mixtures a planner makes (a range with its order and bindings,
// an expansion, an execution, an excision).

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "blackboard/plan.h"
#include "conformance/samples.h"

namespace ipem::conformance {

struct PlanChange {
  std::string name;  // for reports: "add the order s3 < s5"
  // Changes the plan through its mutators; false when it does not apply
  // (the caller undoes to its mark).
  std::function<bool(blackboard::Plan&)> apply;
};

// The changes for `plan`, deterministic, at most `limit` (spread over the
// kinds). Each refers to ids of `plan` as it is, so apply it to `plan`
// restored to this state.
std::vector<PlanChange> sample_changes(const blackboard::Plan& plan, const SampleSet& samples,
                                       std::size_t limit);

}  // namespace ipem::conformance

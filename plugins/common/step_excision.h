#pragma once
// The knowledge source shape that excise-timed-out and excise-redundant
// share (paper 3.3.3 and 3.3.5): a flaw is one step that satisfies a test,
// anchored at the step (key {step}), with one fix, "excise", which removes
// the step with every range it produces or consumes. Only the test, the
// words that describe the flaw and whether the excision can be taken back
// differ, so each plugin makes one of these with its own.

#include <functional>
#include <memory>
#include <string>

#include "blackboard/plan.h"
#include "knowledge_sources/knowledge_source.h"

namespace ipem::plugins::common {

// Whether `step` is a flaw now; must be safe for any step id below
// plan.step_count(), dead steps included.
using StepTest = std::function<bool(const blackboard::Plan& plan, blackboard::StepId step)>;

// The steps whose test may have changed with `changes` (the source's
// KnowledgeSource::affected_anchors; its flaws are anchored at their step).
using StepAnchors =
    std::function<void(const blackboard::Plan& plan, const blackboard::PlanChanges& changes,
                       knowledge_sources::AnchorSet& anchors)>;

// `info.fix_kinds` must be {"excise"}, and info.detection kAnchors when
// `anchors` is given. `label` starts the description ("timed-out action"
// -> "timed-out action s4 move(a, b, c)").
std::unique_ptr<knowledge_sources::KnowledgeSource> make_step_excision(
    knowledge_sources::KnowledgeSourceInfo info, StepTest is_flaw, bool backtrackable,
    std::string label, StepAnchors anchors = {});

}  // namespace ipem::plugins::common

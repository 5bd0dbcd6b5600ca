#include "plugins/excise_timed_out/excise_timed_out.h"

#include "knowledge_sources/flaw_classes.h"
#include "plugins/common/step_excision.h"

namespace ipem::plugins::excise_timed_out {
namespace {

namespace bb = ipem::blackboard;
using knowledge_sources::KnowledgeSourceInfo;
using knowledge_sources::OptionValues;

bool timed_out(const bb::Plan& plan, bb::StepId step) {
  return plan.alive(step) && plan.state(step) == bb::StepState::kTimedOut;
}

}  // namespace

KnowledgeSourceInfo excise_timed_out_info() {
  using bb::EventKind;
  return KnowledgeSourceInfo{
      "excise-timed-out",
      "1.0",
      "Finds the executed steps that have timed out, from which no further effect is expected "
      "(paper 3.3.3), and excises each with every range it produces or consumes; what it "
      "achieved is in the current world description by then. The excision is a commitment "
      "that is never backtracked over.",
      std::string(knowledge_sources::kTimedOutAction),
      EventKind::kStepStateChanged | EventKind::kStepRemoved,
      {},
      {"excise"},
      /*may_report_dead_ends=*/false,
      /*fixes_may_keep_flaw=*/false,
      knowledge_sources::DetectionScope::kAnchors};
}

knowledge_sources::KnowledgeSourceFactory excise_timed_out_factory() {
  // World-caused: the excision is a commitment (paper 3.4.1).
  return [](const OptionValues&) {
    // A step's state is its own: only the steps changed themselves.
    return common::make_step_excision(
        excise_timed_out_info(), &timed_out, /*backtrackable=*/false, "timed-out action",
        [](const bb::Plan&, const bb::PlanChanges& changes, knowledge_sources::AnchorSet& anchors) {
          anchors.add(changes.changed_steps().ids());
        });
  };
}

}  // namespace ipem::plugins::excise_timed_out

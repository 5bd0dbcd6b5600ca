#include "plugins/excise_redundant/excise_redundant.h"

#include <algorithm>
#include "blackboard/method_preconditions.h"
#include "knowledge_sources/flaw_classes.h"
#include "plugins/common/step_excision.h"

namespace ipem::plugins::excise_redundant {
namespace {

namespace bb = ipem::blackboard;
using knowledge_sources::KnowledgeSourceInfo;
using knowledge_sources::OptionValues;

bool in_task_network(const bb::Plan& plan, bb::StepId step) {
  const std::span<const bb::StepId> network = plan.network_steps();
  return plan.parent(step) != bb::kNoStep ||
         std::find(network.begin(), network.end(), step) != network.end();
}

bool produces(const bb::Plan& plan, bb::StepId step) {
  const std::span<const bb::RangeId> produced = plan.ranges_produced_by(step);
  return std::any_of(produced.begin(), produced.end(),
                     [&](bb::RangeId r) { return plan.range_alive(r); });
}

bool redundant(const bb::Plan& plan, bb::StepId step) {
  return plan.alive(step) && plan.kind(step) == bb::StepKind::kPrimitive &&
         plan.state(step) == bb::StepState::kUnexecuted && !produces(plan, step) &&
         !in_task_network(plan, step) &&
         !blackboard::is_synthetic_action(plan.domain(), plan.schema(step));
}

}  // namespace

KnowledgeSourceInfo excise_redundant_info() {
  using bb::EventKind;
  return KnowledgeSourceInfo{
      "excise-redundant",
      "1.0",
      "Finds the unexecuted primitive steps that produce for no protection range (paper 3.3.5), "
      "outside any task network and not synthetic, and excises each with the ranges it "
      "consumes, which may make its producers redundant in turn. Executing steps are kept: "
      "they still predict effects until they time out.",
      std::string(knowledge_sources::kRedundantAction),
      EventKind::kStepAdded | EventKind::kStepRemoved | EventKind::kRangeAdded |
          EventKind::kRangeRemoved | EventKind::kStepStateChanged | EventKind::kStepExpanded,
      {},
      {"excise"},
      /*may_report_dead_ends=*/false,
      /*fixes_may_keep_flaw=*/false,
      knowledge_sources::DetectionScope::kAnchors};
}

knowledge_sources::KnowledgeSourceFactory excise_redundant_factory() {
  return [](const OptionValues&) {
    // The step's own record (an expansion gives its children a parent: they
    // are among the steps it changed) and the ranges it produces.
    return common::make_step_excision(excise_redundant_info(), &redundant, /*backtrackable=*/true,
                                      "redundant action",
                                      [](const bb::Plan& plan, const bb::PlanChanges& changes,
                                         knowledge_sources::AnchorSet& anchors) {
                                        anchors.add(changes.changed_steps().ids());
                                        for (const std::span<const bb::RangeId> ranges :
                                             {changes.added_ranges(), changes.removed_ranges()})
                                          for (bb::RangeId r : ranges)
                                            anchors.add(plan.range(r).producer);
                                      });
  };
}

}  // namespace ipem::plugins::excise_redundant

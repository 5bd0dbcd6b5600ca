#include "plugins/excise_redundant/excise_redundant.h"

#include <algorithm>
#include <sstream>

#include "blackboard/plan_names.h"
#include "plugins/common/flaw_classes.h"
#include "plugins/common/method_preconditions.h"

namespace ipem::plugins::excise_redundant {
namespace {

namespace bb = ipem::blackboard;
using knowledge_sources::Fix;
using knowledge_sources::Flaw;
using knowledge_sources::KnowledgeSource;
using knowledge_sources::KnowledgeSourceInfo;
using knowledge_sources::OptionValues;
using knowledge_sources::StepRange;

constexpr double kExciseCost = 0;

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
         !common::is_synthetic_action(plan.domain(), plan.schema(step));
}

class ExciseRedundant final : public KnowledgeSource {
 public:
  ExciseRedundant() : info_(excise_redundant_info()) {}

  const KnowledgeSourceInfo& info() const override { return info_; }

  void detect(const bb::Plan& plan, StepRange steps, std::vector<Flaw>& out) const override {
    const auto last = std::min<bb::StepId>(steps.last, static_cast<bb::StepId>(plan.step_count()));
    for (bb::StepId step = steps.first; step < last; ++step)
      if (redundant(plan, step)) out.push_back(Flaw{0, {step, 0, 0, 0}});
  }

  std::vector<Fix> fixes(const bb::Plan& plan, const Flaw& flaw) const override {
    if (!redundant(plan, flaw.key[0])) return {};
    return {Fix{kExcise, {flaw.key[0]}, true, kExciseCost}};
  }

  bool apply(bb::Plan& plan, const Flaw& flaw, const Fix& fix) const override {
    const bb::StepId step = flaw.key[0];
    if (fix.kind != kExcise || fix.data[0] != step || !redundant(plan, step)) return false;
    return plan.remove_step(step);
  }

  std::string describe(const bb::Plan& plan, const Flaw& flaw) const override {
    std::ostringstream out;
    out << "redundant action ";
    if (flaw.key[0] < plan.step_count()) {
      out << bb::PlanNamer(plan).labelled_step(flaw.key[0]);
    } else {
      out << "s" << flaw.key[0];
    }
    return out.str();
  }

 private:
  KnowledgeSourceInfo info_;
};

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
      std::string(common::kRedundantAction),
      EventKind::kStepAdded | EventKind::kStepRemoved | EventKind::kRangeAdded |
          EventKind::kRangeRemoved | EventKind::kStepStateChanged | EventKind::kStepExpanded,
      {},
      {"excise"}};
}

knowledge_sources::KnowledgeSourceFactory excise_redundant_factory() {
  return [](const OptionValues&) { return std::make_unique<ExciseRedundant>(); };
}

}  // namespace ipem::plugins::excise_redundant

#include "plugins/excise_timed_out/excise_timed_out.h"

#include <sstream>

#include "blackboard/plan_names.h"
#include "plugins/common/flaw_classes.h"

namespace ipem::plugins::excise_timed_out {
namespace {

namespace bb = ipem::blackboard;
using knowledge_sources::Fix;
using knowledge_sources::Flaw;
using knowledge_sources::KnowledgeSource;
using knowledge_sources::KnowledgeSourceInfo;
using knowledge_sources::OptionValues;
using knowledge_sources::StepRange;

constexpr double kExciseCost = 0;

bool timed_out(const bb::Plan& plan, bb::StepId step) {
  return plan.alive(step) && plan.state(step) == bb::StepState::kTimedOut;
}

class ExciseTimedOut final : public KnowledgeSource {
 public:
  ExciseTimedOut() : info_(excise_timed_out_info()) {}

  const KnowledgeSourceInfo& info() const override { return info_; }

  void detect(const bb::Plan& plan, StepRange steps, std::vector<Flaw>& out) const override {
    const auto last = std::min<bb::StepId>(steps.last, static_cast<bb::StepId>(plan.step_count()));
    for (bb::StepId step = steps.first; step < last; ++step)
      if (timed_out(plan, step)) out.push_back(Flaw{0, {step, 0, 0, 0}});
  }

  std::vector<Fix> fixes(const bb::Plan& plan, const Flaw& flaw) const override {
    if (!timed_out(plan, flaw.key[0])) return {};
    return {Fix{kExcise, {flaw.key[0]}, false, kExciseCost}};
  }

  bool apply(bb::Plan& plan, const Flaw& flaw, const Fix& fix) const override {
    const bb::StepId step = flaw.key[0];
    if (fix.kind != kExcise || fix.data[0] != step || !timed_out(plan, step)) return false;
    return plan.remove_step(step);
  }

  std::string describe(const bb::Plan& plan, const Flaw& flaw) const override {
    std::ostringstream out;
    out << "timed-out action ";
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

KnowledgeSourceInfo excise_timed_out_info() {
  using bb::EventKind;
  return KnowledgeSourceInfo{
      "excise-timed-out",
      "1.0",
      "Finds the executed steps that have timed out, from which no further effect is expected "
      "(paper 3.3.3), and excises each with every range it produces or consumes; what it "
      "achieved is in the current world description by then. The excision is a commitment "
      "that is never backtracked over.",
      std::string(common::kTimedOutAction),
      EventKind::kStepStateChanged | EventKind::kStepRemoved,
      {},
      {"excise"}};
}

knowledge_sources::KnowledgeSourceFactory excise_timed_out_factory() {
  return [](const OptionValues&) { return std::make_unique<ExciseTimedOut>(); };
}

}  // namespace ipem::plugins::excise_timed_out

#include "count_unexecuted.h"

#include <sstream>

namespace ipem::knowledge_sources::test_plugins {
namespace {

namespace bb = ipem::blackboard;

constexpr std::uint32_t kExecute = 0;  // fix kinds, as declared in the info
constexpr std::uint32_t kTimeOut = 1;

class CountUnexecuted final : public KnowledgeSource {
 public:
  explicit CountUnexecuted(const OptionValues& options)
      : info_(count_unexecuted_info()),
        cost_(options.get_double("cost")),
        offer_time_out_(options.get_bool("offer-time-out")),
        label_(options.get_string("label")) {}

  const KnowledgeSourceInfo& info() const override { return info_; }

  void detect(const bb::Plan& plan, StepRange steps, std::vector<Flaw>& out) const override {
    const auto last = std::min<bb::StepId>(steps.last, static_cast<bb::StepId>(plan.step_count()));
    for (bb::StepId step = steps.first; step < last; ++step)
      if (unexecuted(plan, step)) out.push_back(Flaw{0, {step, 0, 0, 0}});
  }

  std::vector<Fix> fixes(const bb::Plan& plan, const Flaw& flaw) const override {
    const bb::StepId step = flaw.key[0];
    if (!unexecuted(plan, step)) return {};
    // Executing is a commitment (paper 3.3.2): not backtrackable.
    std::vector<Fix> out{Fix{kExecute, {step}, false, cost_}};
    if (offer_time_out_) out.push_back(Fix{kTimeOut, {step}, false, cost_ + 1});
    return out;
  }

  bool apply(bb::Plan& plan, const Flaw& flaw, const Fix& fix) const override {
    const bb::StepId step = fix.data[0];
    if (step != flaw.key[0] || !unexecuted(plan, step)) return false;
    return plan.set_step_state(
        step, fix.kind == kTimeOut ? bb::StepState::kTimedOut : bb::StepState::kExecuting);
  }

  std::string describe(const bb::Plan& plan, const Flaw& flaw) const override {
    const bb::StepId step = flaw.key[0];
    std::ostringstream out;
    out << label_ << " step s" << step;
    if (step < plan.step_count()) out << " " << plan.step_name(step);
    return out.str();
  }

 private:
  static bool unexecuted(const bb::Plan& plan, bb::StepId step) {
    return plan.alive(step) && plan.kind(step) == bb::StepKind::kPrimitive &&
           plan.state(step) == bb::StepState::kUnexecuted;
  }

  KnowledgeSourceInfo info_;
  double cost_;
  bool offer_time_out_;
  std::string label_;
};

}  // namespace

KnowledgeSourceInfo count_unexecuted_info() {
  using bb::EventKind;
  return KnowledgeSourceInfo{
      "count-unexecuted",
      "1.0",
      "Reports every live primitive step that has not started executing and fixes it by "
      "marking the step executing (or timed out). A test knowledge source.",
      "unexecuted-step",
      EventKind::kStepAdded | EventKind::kStepRemoved | EventKind::kStepStateChanged,
      {double_option("cost", 1, "The cost of the execute fix; time-out costs one more.", 0.0),
       bool_option("offer-time-out", true, "Also offer marking the step timed out."),
       string_option("label", "unexecuted", "The word describe() opens with.")},
      {"execute", "time-out"}};
}

KnowledgeSourceFactory count_unexecuted_factory() {
  return [](const OptionValues& options) { return std::make_unique<CountUnexecuted>(options); };
}

}  // namespace ipem::knowledge_sources::test_plugins

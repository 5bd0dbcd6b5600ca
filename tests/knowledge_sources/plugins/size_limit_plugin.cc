// `ipem-test-size-limit`: a knowledge source that cuts off every plan with
// more than `max-steps` primitive steps, and can fail while doing so. Unlike
// `throwing`, its flaw appears only on some plans and its fix only prunes,
// so a run that skips its failing calls (--on-plugin-failure skip-fix) can
// still find a small plan: the end-to-end tests of `ipem plan` compare such
// a run with one where the same knowledge source does not throw.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "knowledge_sources/plugin_api.h"

namespace {

namespace ks = ipem::knowledge_sources;
namespace bb = ipem::blackboard;

ks::KnowledgeSourceInfo size_limit_info() {
  return ks::KnowledgeSourceInfo{
      "size-limit",
      "1.0",
      "Finds plans with more than max-steps primitive steps (one flaw, anchored at the first "
      "step past the limit) and refuses them: the one fix never applies. Throws from the "
      "chosen call instead when asked to. A test knowledge source.",
      "oversized-plan",
      bb::EventKind::kStepAdded | bb::EventKind::kStepRemoved | bb::EventKind::kStepExpanded,
      {ks::int_option("max-steps", 3, "The most primitive steps a plan may have.", 0),
       ks::enum_option("throw-in", {"none", "fixes", "apply"}, "none",
                       "The call that throws a std::runtime_error.")},
      {"refuse"}};
}

class SizeLimit final : public ks::KnowledgeSource {
 public:
  explicit SizeLimit(const ks::OptionValues& options)
      : info_(size_limit_info()),
        max_steps_(static_cast<std::size_t>(options.get_int("max-steps"))),
        throw_in_(options.get_string("throw-in")) {}

  const ks::KnowledgeSourceInfo& info() const override { return info_; }

  void detect(const bb::Plan& plan, ks::StepRange steps,
              std::vector<ks::Flaw>& out) const override {
    // Every block sees the whole plan, so exactly one of them holds the
    // anchor, whatever the number of threads.
    const std::vector<bb::StepId> primitive = primitive_steps(plan);
    if (primitive.size() <= max_steps_) return;
    const bb::StepId anchor = primitive[max_steps_];
    if (anchor >= steps.first && anchor < steps.last) out.push_back(ks::Flaw{0, {anchor, 0, 0, 0}});
  }

  std::vector<ks::Fix> fixes(const bb::Plan& /*plan*/, const ks::Flaw& flaw) const override {
    maybe_throw("fixes");
    return {ks::Fix{0, {flaw.key[0]}, true, 1.0}};
  }

  bool apply(bb::Plan& /*plan*/, const ks::Flaw& /*flaw*/, const ks::Fix& /*fix*/) const override {
    maybe_throw("apply");
    return false;
  }

  std::string describe(const bb::Plan& plan, const ks::Flaw& flaw) const override {
    return "plan with more than " + std::to_string(max_steps_) + " primitive steps (" +
           plan.step_name(flaw.key[0]) + ")";
  }

 private:
  static std::vector<bb::StepId> primitive_steps(const bb::Plan& plan) {
    std::vector<bb::StepId> out;
    for (bb::StepId s : plan.live_steps())
      if (plan.kind(s) == bb::StepKind::kPrimitive) out.push_back(s);
    return out;
  }

  void maybe_throw(const std::string& call) const {
    if (call == throw_in_) throw std::runtime_error("deliberate failure in " + call);
  }

  ks::KnowledgeSourceInfo info_;
  std::size_t max_steps_;
  std::string throw_in_;
};

void register_size_limit(ks::Registrar& registrar) {
  registrar.add_knowledge_source(size_limit_info(), [](const ks::OptionValues& options) {
    return std::make_unique<SizeLimit>(options);
  });
}

}  // namespace

IPEM_PLUGIN("ipem-test-size-limit", "1.0", &register_size_limit)

// `ipem-test-throwing`: a knowledge source that misbehaves on request, to
// test the guard. It finds one flaw per live primitive step; its apply
// changes the plan (a step state and a new step) before it throws or
// returns, so that only an exact undo leaves the plan as it was.

#include <limits>
#include <stdexcept>
#include <string>

#include "knowledge_sources/plugin_api.h"

namespace {

namespace ks = ipem::knowledge_sources;
namespace bb = ipem::blackboard;

ks::KnowledgeSourceInfo throwing_info() {
  return ks::KnowledgeSourceInfo{
      "throwing",
      "1.0",
      "Finds one flaw per live primitive step and misbehaves as its options say: throws from "
      "the chosen call, returns false from apply, or offers fixes the host must refuse. A "
      "test knowledge source.",
      "test-misbehaviour",
      bb::EventKind::kStepAdded | bb::EventKind::kStepRemoved,
      {ks::enum_option("throw-in", {"none", "detect", "fixes", "apply", "describe"}, "none",
                       "The call that throws."),
       ks::enum_option("exception", {"std", "other"}, "std",
                       "Throw a std::runtime_error, or an int (not a std::exception)."),
       ks::bool_option("apply-result", true, "What apply returns when it does not throw."),
       ks::enum_option("bad-fix", {"none", "kind", "cost"}, "none",
                       "Offer a fix with an undeclared kind or a non-finite cost.")},
      {"touch"}};
}

class Throwing final : public ks::KnowledgeSource {
 public:
  explicit Throwing(const ks::OptionValues& options)
      : info_(throwing_info()),
        throw_in_(options.get_string("throw-in")),
        foreign_(options.get_string("exception") == "other"),
        apply_result_(options.get_bool("apply-result")),
        bad_fix_(options.get_string("bad-fix")) {}

  const ks::KnowledgeSourceInfo& info() const override { return info_; }

  void detect(const bb::Plan& plan, ks::StepRange steps,
              std::vector<ks::Flaw>& out) const override {
    for (bb::StepId s = steps.first; s < steps.last && s < plan.step_count(); ++s) {
      if (!plan.alive(s) || plan.kind(s) != bb::StepKind::kPrimitive) continue;
      out.push_back(ks::Flaw{0, {s, 0, 0, 0}});
      // After a flaw was appended, so the guard must cut it off again.
      maybe_throw("detect", s);
    }
  }

  std::vector<ks::Fix> fixes(const bb::Plan& /*plan*/, const ks::Flaw& flaw) const override {
    maybe_throw("fixes", flaw.key[0]);
    ks::Fix fix{0, {flaw.key[0]}, true, 1.0};
    if (bad_fix_ == "kind") fix.kind = 7;
    if (bad_fix_ == "cost") fix.cost = std::numeric_limits<double>::quiet_NaN();
    return {fix};
  }

  bool apply(bb::Plan& plan, const ks::Flaw& flaw, const ks::Fix& /*fix*/) const override {
    const bb::StepId step = flaw.key[0];
    plan.set_step_state(step, bb::StepState::kExecuting);
    plan.add_primitive_step(plan.schema(step));
    maybe_throw("apply", step);
    return apply_result_;
  }

  std::string describe(const bb::Plan& plan, const ks::Flaw& flaw) const override {
    maybe_throw("describe", flaw.key[0]);
    return "primitive step " + plan.step_name(flaw.key[0]);
  }

 private:
  void maybe_throw(const std::string& call, bb::StepId step) const {
    if (call != throw_in_) return;
    if (foreign_) throw static_cast<int>(step);
    throw std::runtime_error("deliberate failure in " + call + " at s" + std::to_string(step));
  }

  ks::KnowledgeSourceInfo info_;
  std::string throw_in_;
  bool foreign_;
  bool apply_result_;
  std::string bad_fix_;
};

void register_throwing(ks::Registrar& registrar) {
  registrar.add_knowledge_source(throwing_info(), [](const ks::OptionValues& options) {
    return std::make_unique<Throwing>(options);
  });
}

}  // namespace

IPEM_PLUGIN("ipem-test-throwing", "1.0", &register_throwing)

#include "twin_steps.h"

#include <algorithm>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace twin_steps {
namespace {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;

class TwinSteps final : public ks::KnowledgeSource {
 public:
  explicit TwinSteps(const ks::OptionValues& options)
      : info_(twin_steps_info()),
        same_action_only_(options.get_string("match") == "same-action"),
        cost_(options.get_double("cost")) {}

  const ks::KnowledgeSourceInfo& info() const override { return info_; }

  // Anchored at the lower step id, so each pair is found exactly once and in
  // the same order whatever block of steps a thread gets.
  void detect(const bb::Plan& plan, ks::StepRange steps,
              std::vector<ks::Flaw>& out) const override {
    const auto count = static_cast<bb::StepId>(plan.step_count());
    const bb::StepId last = std::min(steps.last, count);
    for (bb::StepId first = steps.first; first < last; ++first) {
      if (!candidate(plan, first)) continue;
      for (bb::StepId second = first + 1; second < count; ++second)
        if (unordered_twins(plan, first, second)) out.push_back(ks::Flaw{0, {first, second, 0, 0}});
    }
  }

  std::vector<ks::Fix> fixes(const bb::Plan& plan, const ks::Flaw& flaw) const override {
    const bb::StepId first = flaw.key[0], second = flaw.key[1];
    if (!unordered_twins(plan, first, second)) return {};
    std::vector<ks::Fix> out;
    if (plan.possibly_before(first, second))
      out.push_back(ks::Fix{kFirstBeforeSecond, {first, second}, true, cost_});
    if (plan.possibly_before(second, first))
      out.push_back(ks::Fix{kSecondBeforeFirst, {second, first}, true, cost_});
    return out;
  }

  bool apply(bb::Plan& plan, const ks::Flaw& flaw, const ks::Fix& fix) const override {
    const bb::StepId first = flaw.key[0], second = flaw.key[1];
    const bb::StepId before = fix.data[0], after = fix.data[1];
    const bool matches = (fix.kind == kFirstBeforeSecond && before == first && after == second) ||
                         (fix.kind == kSecondBeforeFirst && before == second && after == first);
    if (!matches || !unordered_twins(plan, first, second)) return false;
    return plan.add_order(before, after);
  }

  std::string describe(const bb::Plan& plan, const ks::Flaw& flaw) const override {
    std::ostringstream out;
    out << "unordered twin steps";
    for (std::size_t i = 0; i < 2; ++i) {
      const bb::StepId step = flaw.key[i];
      out << (i == 0 ? " s" : " and s") << step;
      if (step < plan.step_count()) out << " " << plan.step_name(step);
    }
    return out.str();
  }

 private:
  // A live primitive step that has not started: executing steps are the
  // world's business, not the planner's.
  static bool candidate(const bb::Plan& plan, bb::StepId step) {
    return plan.alive(step) && plan.kind(step) == bb::StepKind::kPrimitive &&
           plan.state(step) == bb::StepState::kUnexecuted;
  }

  bool unordered_twins(const bb::Plan& plan, bb::StepId first, bb::StepId second) const {
    if (first >= second || !candidate(plan, first) || !candidate(plan, second)) return false;
    if (plan.schema(first) != plan.schema(second)) return false;
    if (plan.necessarily_before(first, second) || plan.necessarily_before(second, first))
      return false;
    if (same_action_only_) return true;
    const auto a = plan.args(first), b = plan.args(second);
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!plan.bindings().necessarily_codesignate(a[i], b[i])) return false;
    return true;
  }

  ks::KnowledgeSourceInfo info_;
  bool same_action_only_;
  double cost_;
};

}  // namespace

ks::KnowledgeSourceInfo twin_steps_info() {
  using bb::EventKind;
  return ks::KnowledgeSourceInfo{
      "twin-steps",
      "1.0",
      "Finds two unexecuted primitive steps of the same action with necessarily equal "
      "arguments that the plan leaves unordered (the same action twice, in parallel) and "
      "orders them, one way or the other. A template knowledge source "
      "(examples/templates/knowledge-source).",
      "unordered-twin-steps",
      // What can make or unmake twins: steps coming and going or starting,
      // orders, and bindings (a withdrawal can split two arguments again).
      EventKind::kStepAdded | EventKind::kStepRemoved | EventKind::kStepStateChanged |
          EventKind::kStepExpanded | EventKind::kOrderAdded | EventKind::kOrderRemoved |
          EventKind::kBindingAdded | EventKind::kBindingsWithdrawn,
      {ks::enum_option("match", {"identical", "same-action"}, "identical",
                       "Which steps are twins: 'identical', the same action with necessarily "
                       "codesignating arguments; 'same-action', the same action whatever its "
                       "arguments (orders far more pairs)."),
       ks::double_option("cost", 1, "The cost of each ordering fix.", 0.0)},
      {"first-before-second", "second-before-first"}};
}

ks::KnowledgeSourceFactory twin_steps_factory() {
  return [](const ks::OptionValues& options) { return std::make_unique<TwinSteps>(options); };
}

}  // namespace twin_steps

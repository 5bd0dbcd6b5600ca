#include "plugins/common/step_excision.h"

#include <algorithm>
#include <utility>

#include "blackboard/plan_names.h"

namespace ipem::plugins::common {
namespace {

namespace bb = ipem::blackboard;
using knowledge_sources::Fix;
using knowledge_sources::Flaw;
using knowledge_sources::KnowledgeSourceInfo;
using knowledge_sources::StepRange;

constexpr std::uint32_t kExcise = 0;  // the only fix kind
constexpr double kExciseCost = 0;

class StepExcision final : public knowledge_sources::KnowledgeSource {
 public:
  StepExcision(KnowledgeSourceInfo info, StepTest is_flaw, bool backtrackable, std::string label,
               StepAnchors anchors)
      : info_(std::move(info)),
        is_flaw_(std::move(is_flaw)),
        backtrackable_(backtrackable),
        label_(std::move(label)),
        anchors_(std::move(anchors)) {}

  const KnowledgeSourceInfo& info() const override { return info_; }

  void detect(const bb::Plan& plan, StepRange steps, std::vector<Flaw>& out) const override {
    const auto last = std::min<bb::StepId>(steps.last, static_cast<bb::StepId>(plan.step_count()));
    for (bb::StepId step = steps.first; step < last; ++step)
      if (is_flaw_(plan, step)) out.push_back(Flaw{0, {step, 0, 0, 0}});
  }

  void affected_anchors(const bb::Plan& plan, const bb::PlanChanges& changes,
                        std::span<const Flaw> /*cached*/,
                        knowledge_sources::AnchorSet& anchors) const override {
    if (anchors_)
      anchors_(plan, changes, anchors);
    else
      anchors.add_whole_plan();
  }

  std::vector<Fix> fixes(const bb::Plan& plan, const Flaw& flaw) const override {
    if (!holds(plan, flaw.key[0])) return {};
    return {Fix{kExcise, {flaw.key[0]}, backtrackable_, kExciseCost}};
  }

  bool apply(bb::Plan& plan, const Flaw& flaw, const Fix& fix) const override {
    const bb::StepId step = flaw.key[0];
    if (fix.kind != kExcise || fix.data[0] != step || !holds(plan, step)) return false;
    return plan.remove_step(step);
  }

  std::string describe(const bb::Plan& plan, const Flaw& flaw) const override {
    if (flaw.key[0] < plan.step_count())
      return label_ + " " + bb::PlanNamer(plan).labelled_step(flaw.key[0]);
    return label_ + " s" + std::to_string(flaw.key[0]);
  }

 private:
  bool holds(const bb::Plan& plan, bb::StepId step) const {
    return step < plan.step_count() && is_flaw_(plan, step);
  }

  KnowledgeSourceInfo info_;
  StepTest is_flaw_;
  bool backtrackable_;
  std::string label_;
  StepAnchors anchors_;
};

}  // namespace

std::unique_ptr<knowledge_sources::KnowledgeSource> make_step_excision(KnowledgeSourceInfo info,
                                                                       StepTest is_flaw,
                                                                       bool backtrackable,
                                                                       std::string label,
                                                                       StepAnchors anchors) {
  return std::make_unique<StepExcision>(std::move(info), std::move(is_flaw), backtrackable,
                                        std::move(label), std::move(anchors));
}

}  // namespace ipem::plugins::common

// `ipem-conformance-broken`: knowledge sources and strategies each breaking
// one conformance check on purpose, for tests/conformance. Never installed,
// never in the build's plugin folder.

#include <atomic>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "knowledge_sources/plugin_api.h"

namespace {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;

// How each broken knowledge source misbehaves.
enum class Fault {
  kMutatingDetect,    // detect adds a step to the plan
  kNondeterministic,  // detect numbers its flaws with a counter
  kNoFix,             // fixes() is empty, and no dead ends are declared
  kIllFormed,         // apply withdraws a live range's bindings
  kKeepsFlaw,         // apply changes nothing and says it applied
  kNotUndoable,       // apply takes back an event from before its mark
  kThrows,            // detect, fixes or apply throw, by plan and flaw
  kSlowDetect,        // detect sleeps on large plans
};

ks::KnowledgeSourceInfo info_of(const std::string& name, const std::string& description) {
  return ks::KnowledgeSourceInfo{
      name, "0.1",  description, "broken-" + name, bb::event_mask(bb::EventKind::kStepAdded),
      {},   {"fix"}};
}

class Broken final : public ks::KnowledgeSource {
 public:
  Broken(ks::KnowledgeSourceInfo info, Fault fault) : info_(std::move(info)), fault_(fault) {}
  const ks::KnowledgeSourceInfo& info() const override { return info_; }

  // One flaw per live step (so END gives one on every plan), key {step};
  // kIllFormed: one per live range consumed, key {consumer, range}.
  void detect(const bb::Plan& plan, ks::StepRange steps,
              std::vector<ks::Flaw>& out) const override {
    if (fault_ == Fault::kMutatingDetect) const_cast<bb::Plan&>(plan).add_primitive_step(0);
    if (fault_ == Fault::kThrows && plan.live_steps().size() % 2 == 0)
      throw std::runtime_error("detect fails on plans with an even number of steps");
    if (fault_ == Fault::kSlowDetect && plan.step_count() >= 500)
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
    for (bb::StepId step = steps.first; step < steps.last && step < plan.step_count(); ++step) {
      if (!plan.alive(step)) continue;
      if (fault_ == Fault::kIllFormed) {
        for (bb::RangeId range : plan.ranges_consumed_by(step))
          if (plan.range_alive(range)) out.push_back(ks::Flaw{0, {step, range, 0, 0}});
        continue;
      }
      const std::uint32_t tag = fault_ == Fault::kNondeterministic ? counter_++ : 0;
      out.push_back(ks::Flaw{0, {step, tag, 0, 0}});
    }
  }

  std::vector<ks::Fix> fixes(const bb::Plan&, const ks::Flaw& flaw) const override {
    if (fault_ == Fault::kNoFix) return {};
    if (fault_ == Fault::kThrows && flaw.key[0] % 2 == 1)
      throw std::runtime_error("fixes fails on odd steps");
    return {ks::Fix{0, {flaw.key[0], flaw.key[1], 0, 0, 0, 0}, true, 0}};
  }

  bool apply(bb::Plan& plan, const ks::Flaw& flaw, const ks::Fix&) const override {
    switch (fault_) {
      case Fault::kIllFormed:
        return plan.withdraw(bb::range_owner(flaw.key[1]));
      case Fault::kKeepsFlaw:
        return true;
      case Fault::kNotUndoable:
        if (plan.mark() == 0) return false;
        plan.undo_to(plan.mark() - 1);
        return true;
      case Fault::kThrows:
        throw std::logic_error("apply fails always");
      default:
        // A harmless, undoable change that removes the flaw: the step is
        // gone (BEGIN and END cannot go, so their flaws have no such fix).
        return plan.remove_step(flaw.key[0]);
    }
  }

  std::string describe(const bb::Plan& plan, const ks::Flaw& flaw) const override {
    return "broken flaw at " + plan.step_name(flaw.key[0]);
  }

 private:
  ks::KnowledgeSourceInfo info_;
  Fault fault_;
  mutable std::atomic<std::uint32_t> counter_{0};
};

void add_source(ks::Registrar& registrar, const std::string& name, Fault fault,
                const std::string& description, bool keeps_flaw = false) {
  ks::KnowledgeSourceInfo info = info_of(name, description);
  info.fixes_may_keep_flaw = keeps_flaw;
  registrar.add_knowledge_source(info, [info, fault](const ks::OptionValues&) {
    return std::make_unique<Broken>(info, fault);
  });
}

// How each broken strategy misbehaves.
enum class Misrule {
  kNotStrictWeak,  // prefer is <= on the flaw: reflexive, not asymmetric
  kUnknownThrows,  // throws on a flaw class it does not know
};

class BrokenStrategy final : public ks::Strategy {
 public:
  explicit BrokenStrategy(Misrule rule) : rule_(rule) {}
  ks::SearchSettings search_settings() const override { return {}; }
  bool ready(const bb::Plan&, const ks::AgendaEntry& task) const override {
    check(task);
    return true;
  }
  bool prefer(const bb::Plan&, const ks::AgendaEntry& a, const ks::AgendaEntry& b) const override {
    check(a);
    check(b);
    if (rule_ == Misrule::kNotStrictWeak) return a.flaw() <= b.flaw();
    return a.flaw() < b.flaw();
  }

 private:
  void check(const ks::AgendaEntry& task) const {
    if (rule_ != Misrule::kUnknownThrows) return;
    static const std::vector<std::string> known = {
        "unsupported-range",        "unextended-range",  "timed-out-action", "unresolved-conflict",
        "unsupported-precondition", "unexpanded-action", "redundant-action", "unexecuted-action"};
    for (const std::string& name : known)
      if (task.flaw_class() == name) return;
    throw std::out_of_range("unknown flaw class '" + std::string(task.flaw_class()) + "'");
  }
  Misrule rule_;
};

void add_strategy(ks::Registrar& registrar, const std::string& name, Misrule rule,
                  const std::string& description) {
  registrar.add_strategy(
      ks::StrategyInfo{name, "0.1", description, {}},
      [rule](const ks::OptionValues&) { return std::make_unique<BrokenStrategy>(rule); });
}

void register_broken(ks::Registrar& registrar) {
  add_source(registrar, "mutating-detect", Fault::kMutatingDetect, "detect adds a step.");
  add_source(registrar, "nondeterministic", Fault::kNondeterministic,
             "detect numbers its flaws with a counter.");
  add_source(registrar, "no-fix", Fault::kNoFix, "Flaws without fixes, undeclared.");
  add_source(registrar, "ill-formed-fix", Fault::kIllFormed,
             "Its fix withdraws a live range's bindings.", /*keeps_flaw=*/true);
  add_source(registrar, "keeps-flaw", Fault::kKeepsFlaw, "Its fix changes nothing.");
  add_source(registrar, "not-undoable", Fault::kNotUndoable,
             "Its fix takes back an event from before its mark.");
  add_source(registrar, "throwing", Fault::kThrows, "detect, fixes and apply throw.");
  add_source(registrar, "slow-detect", Fault::kSlowDetect, "detect sleeps on large plans.");
  add_strategy(registrar, "not-strict-weak", Misrule::kNotStrictWeak, "prefer is <=.");
  add_strategy(registrar, "unknown-class-throws", Misrule::kUnknownThrows,
               "Throws on flaw classes it does not know.");
}

}  // namespace

IPEM_PLUGIN("ipem-conformance-broken", "0.1", &register_broken)

// `ipem-conformance-broken`: knowledge sources and strategies each breaking
// one conformance check on purpose, for tests/conformance. Never installed,
// never in the build's plugin folder.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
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
  kMutatingDetect,     // detect adds a step to the plan
  kNondeterministic,   // detect numbers its flaws with a counter
  kNoFix,              // fixes() is empty, and no dead ends are declared
  kIllFormed,          // apply withdraws a live range's bindings
  kKeepsFlaw,          // apply changes nothing and says it applied
  kNotUndoable,        // apply takes back an event from before its mark
  kThrows,             // detect, fixes or apply throw, by plan and flaw
  kSlowDetect,         // detect sleeps on large plans
  kNone,               // conformant; its factory refuses strict=true, a legal value
  kCostZeroKeepsFlaw,  // with cost=0 (legal, not the default) apply changes nothing
  kMissingTrigger,     // one flaw per range, but RangeRemoved is not in its triggers
  kIgnoresRange,       // detect reports every step's flaws whatever steps it is given
  kWrongAnchors,       // anchored, one flaw per range, but names only the steps changed
};

// What makes or unmakes the flaw of a live step (or of a range): steps
// coming and going (an expanded compound goes too), ranges.
constexpr bb::EventMask kStepAndRangeEvents =
    bb::EventKind::kStepAdded | bb::EventKind::kStepRemoved | bb::EventKind::kStepExpanded |
    bb::EventKind::kRangeAdded | bb::EventKind::kRangeRemoved;

ks::KnowledgeSourceInfo info_of(const std::string& name, const std::string& description) {
  return ks::KnowledgeSourceInfo{name, "0.1",  description, "broken-" + name, kStepAndRangeEvents,
                                 {},   {"fix"}};
}

class Broken final : public ks::KnowledgeSource {
 public:
  Broken(ks::KnowledgeSourceInfo info, Fault fault, std::int64_t cost = 1)
      : info_(std::move(info)), fault_(fault), cost_(cost) {}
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
    const bool ignore_range = fault_ == Fault::kIgnoresRange;
    for (bb::StepId step = ignore_range ? 0 : steps.first;
         step < (ignore_range ? plan.step_count() : steps.last) && step < plan.step_count();
         ++step) {
      if (!plan.alive(step)) continue;
      if (fault_ == Fault::kIllFormed || fault_ == Fault::kMissingTrigger ||
          fault_ == Fault::kWrongAnchors) {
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
    return {ks::Fix{0, {flaw.key[0], flaw.key[1], 0, 0, 0, 0}, true, static_cast<double>(cost_)}};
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
      case Fault::kCostZeroKeepsFlaw:
        if (cost_ == 0) return true;
        return plan.remove_step(flaw.key[0]);
      default:
        // A harmless, undoable change that removes the flaw: the step is
        // gone (BEGIN and END cannot go, so their flaws have no such fix).
        return plan.remove_step(flaw.key[0]);
    }
  }

  std::string describe(const bb::Plan& plan, const ks::Flaw& flaw) const override {
    return "broken flaw at " + plan.step_name(flaw.key[0]);
  }

  // kWrongAnchors: the steps changed themselves, but not the consumers of
  // the ranges added or removed.
  void affected_anchors(const bb::Plan& plan, const bb::PlanChanges& changes,
                        std::span<const ks::Flaw> cached, ks::AnchorSet& anchors) const override {
    if (fault_ != Fault::kWrongAnchors) {
      ks::KnowledgeSource::affected_anchors(plan, changes, cached, anchors);
      return;
    }
    anchors.add(changes.changed_steps().ids());
  }

 private:
  ks::KnowledgeSourceInfo info_;
  Fault fault_;
  std::int64_t cost_;
  mutable std::atomic<std::uint32_t> counter_{0};
};

void add_source(ks::Registrar& registrar, const std::string& name, Fault fault,
                const std::string& description, bool keeps_flaw = false) {
  ks::KnowledgeSourceInfo info = info_of(name, description);
  info.fixes_may_keep_flaw = keeps_flaw;
  if (fault == Fault::kMissingTrigger)
    info.triggers &= ~bb::event_mask(bb::EventKind::kRangeRemoved);
  if (fault == Fault::kWrongAnchors) info.detection = ks::DetectionScope::kAnchors;
  registrar.add_knowledge_source(info, [info, fault](const ks::OptionValues&) {
    return std::make_unique<Broken>(info, fault);
  });
}

// Conformant with its defaults; misbehaving with one legal setting.
void add_option_sources(ks::Registrar& registrar) {
  ks::KnowledgeSourceInfo refused = info_of("option-refused", "Its factory refuses strict=true.");
  refused.options = {ks::bool_option("strict", false, "Refused by the factory when set.")};
  registrar.add_knowledge_source(refused, [refused](const ks::OptionValues& options) {
    if (options.get_bool("strict"))
      throw std::invalid_argument("refuses strict=true, a value it declares legal");
    return std::make_unique<Broken>(refused, Fault::kNone);
  });
  ks::KnowledgeSourceInfo cost =
      info_of("option-keeps-flaw", "With cost=0 its fix changes nothing.");
  cost.options = {ks::int_option("cost", 1, "The cost of its fix.", 0, 10)};
  registrar.add_knowledge_source(cost, [cost](const ks::OptionValues& options) {
    return std::make_unique<Broken>(cost, Fault::kCostZeroKeepsFlaw, options.get_int("cost"));
  });
}

// How each broken strategy misbehaves.
enum class Misrule {
  kNotStrictWeak,  // prefer is <= on the flaw: reflexive, not asymmetric
  kUnknownThrows,  // throws on a flaw class it does not know
  // Within a run a strict weak order, answering twice the same; but every
  // other run (a global counter, advanced by begin_run) the reverse one.
  kRunCounter,
  // Asks for a knowledge source setting that no value of the option allows.
  kImpossibleSettings,
  // begin_run sleeps well past the deadline it is given.
  kIgnoresDeadline,
  // Best-first whose estimate drops every plan of more than four steps as a
  // dead end (an inadmissible pruning rule): it reports a task that needs
  // more steps as having no plan.
  kGivesUpEarly,
};

std::atomic<std::uint32_t> runs_begun{0};

class BrokenStrategy final : public ks::Strategy {
 public:
  explicit BrokenStrategy(Misrule rule) : rule_(rule) {}
  ks::SearchSettings search_settings() const override {
    ks::SearchSettings settings;
    if (rule_ == Misrule::kImpossibleSettings)
      settings.knowledge_source_settings = {"reduce.prune-unreachable=maybe"};
    return settings;
  }
  void begin_run(std::optional<std::chrono::steady_clock::time_point> deadline) const override {
    reversed_ = runs_begun++ % 2 == 1;
    // Once (the first run with a deadline), past three times its budget.
    static std::atomic<bool> slept{false};
    if (rule_ == Misrule::kIgnoresDeadline && deadline && !slept.exchange(true))
      std::this_thread::sleep_until(*deadline + 2 * (*deadline - std::chrono::steady_clock::now()) +
                                    std::chrono::milliseconds(300));
  }
  bool ready(const bb::Plan&, const ks::AgendaEntry& task) const override {
    check(task);
    return true;
  }
  bool prefer(const bb::Plan&, const ks::AgendaEntry& a, const ks::AgendaEntry& b) const override {
    check(a);
    check(b);
    if (rule_ == Misrule::kNotStrictWeak) return a.flaw() <= b.flaw();
    if (rule_ == Misrule::kRunCounter && reversed_) return b.flaw() < a.flaw();
    return a.flaw() < b.flaw();
  }
  double evaluate(const bb::Plan& plan,
                  std::span<const ks::AgendaEntry* const> agenda) const override {
    if (rule_ == Misrule::kGivesUpEarly && plan.live_steps().size() > 4 + 2) return ks::kDeadEnd;
    return ks::Strategy::evaluate(plan, agenda);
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
  mutable bool reversed_ = false;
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
  add_source(registrar, "missing-trigger", Fault::kMissingTrigger,
             "One flaw per range; RangeRemoved is left out of its triggers.");
  add_source(registrar, "ignores-range", Fault::kIgnoresRange,
             "detect reports every step, whatever steps it is given.");
  add_source(registrar, "wrong-anchors", Fault::kWrongAnchors,
             "Anchored, one flaw per range; affected_anchors names only the steps changed.");
  add_strategy(registrar, "not-strict-weak", Misrule::kNotStrictWeak, "prefer is <=.");
  add_strategy(registrar, "unknown-class-throws", Misrule::kUnknownThrows,
               "Throws on flaw classes it does not know.");
  add_option_sources(registrar);
  add_strategy(registrar, "run-counter", Misrule::kRunCounter,
               "Reverses its order on every other run.");
  add_strategy(registrar, "impossible-settings", Misrule::kImpossibleSettings,
               "Asks for reduce.prune-unreachable=maybe.");
  add_strategy(registrar, "ignores-deadline", Misrule::kIgnoresDeadline,
               "begin_run sleeps past its deadline.");
  add_strategy(registrar, "gives-up-early", Misrule::kGivesUpEarly,
               "Drops every plan of more than four steps as a dead end.");
}

}  // namespace

IPEM_PLUGIN("ipem-conformance-broken", "0.1", &register_broken)

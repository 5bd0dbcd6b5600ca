// The checks of a knowledge source (checks.h): metadata, detect (const,
// deterministic, the same for any thread count), fixes (present, keeping
// the plan well-formed, removing their flaw, undone exactly), no escaping
// exception, and the detect budget on a large plan.

#include <algorithm>
#include <chrono>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "blackboard/well_formed.h"
#include "conformance/checks.h"
#include "knowledge_sources/guard.h"
#include "scheduler/flaw_detector.h"

namespace ipem::conformance {
namespace {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;

ks::StepRange all_steps(const bb::Plan& plan) {
  return {0, static_cast<bb::StepId>(plan.step_count())};
}

std::string flaw_text(const ks::GuardedKnowledgeSource& source, const bb::Plan& plan,
                      const ks::Flaw& flaw) {
  return "'" + source.describe(plan, flaw) + "'";
}

std::string fix_text(const ks::KnowledgeSourceInfo& info, const ks::Fix& fix, std::size_t i) {
  const std::string kind =
      fix.kind < info.fix_kinds.size() ? info.fix_kinds[fix.kind] : std::to_string(fix.kind);
  return "fix " + std::to_string(i) + " (" + kind + ")";
}

std::vector<ks::Flaw> sorted(std::vector<ks::Flaw> flaws) {
  std::sort(flaws.begin(), flaws.end());
  return flaws;
}

// `n` indices spread over [0, size).
std::vector<std::size_t> spread(std::size_t size, std::size_t n) {
  std::vector<std::size_t> out;
  n = std::min(n, size);
  for (std::size_t k = 0; k < n; ++k) out.push_back(k * size / n);
  return out;
}

void check_metadata(const ks::KnowledgeSourceEntry& entry, CheckBuilder& check) {
  const ks::KnowledgeSourceInfo& info = entry.info;
  if (info.name.empty()) check.fail("the name is empty");
  if (info.version.empty()) check.fail("the version is empty");
  if (info.description.empty()) check.fail("the description is empty");
  if (info.flaw_class.empty()) check.fail("the flaw class is empty");
  if (info.fix_kinds.empty()) check.fail("there are no fix kinds");
  for (const std::string& kind : info.fix_kinds)
    if (kind.empty()) check.fail("a fix kind is empty");
  for (const ks::OptionSpec& spec : info.options) {
    if (const std::optional<std::string> problem = ks::check_option_spec(spec))
      check.fail("option '" + spec.name + "': " + *problem);
    if (spec.help.empty()) check.fail("option '" + spec.name + "' has no help text");
  }
  try {
    ks::OptionValues::parse(info.name, info.options, {});
  } catch (const std::exception& e) {
    check.fail(std::string("the options do not parse with their defaults: ") + e.what());
  }
}

class SourceChecker {
 public:
  SourceChecker(const ks::GuardedKnowledgeSource& source, const SampleSet& samples,
                const CheckOptions& options)
      : source_(source), info_(source.info()), samples_(samples), options_(options) {}

  void run(ComponentReport& report) {
    std::size_t flaws = 0;
    std::size_t with_flaws = 0;
    for (std::size_t s = 0; s < samples_.samples().size(); ++s) {
      const std::size_t found = check_sample(s);
      flaws += found;
      with_flaws += found > 0 ? 1 : 0;
    }
    const std::string looked = std::to_string(flaws) + " flaws on " + std::to_string(with_flaws) +
                               " of " + std::to_string(samples_.samples().size()) + " plans";
    detect_const_.set_detail(looked);
    deterministic_.set_detail("two calls compared on every plan");
    std::string counts;
    for (int t : options_.threads) counts += (counts.empty() ? "" : ", ") + std::to_string(t);
    threads_.set_detail("FlawDetector with " + counts + " threads, and one call over all steps");
    has_fixes_.set_detail(
        with_flaws == 0
            ? "no flaw on any plan: nothing to check"
            : std::to_string(checked_flaws_) + " flaws checked, " + std::to_string(dead_ends_) +
                  " without fix" +
                  (info_.may_report_dead_ends ? " (declared: may_report_dead_ends)" : ""));
    const std::string applied = std::to_string(applied_) + " fixes applied, " +
                                std::to_string(not_applicable_) + " refused by apply";
    well_formed_.set_detail(applied);
    removes_.set_detail(info_.fixes_may_keep_flaw ? "skipped: declared fixes_may_keep_flaw"
                                                  : applied);
    undo_.set_detail(std::to_string(applied_ + not_applicable_) + " undos compared by dump()");
    exceptions_.set_detail("detect, fixes, apply and describe through the host's guard");
    report.checks.push_back(detect_const_.take());
    report.checks.push_back(deterministic_.take());
    report.checks.push_back(threads_.take());
    report.checks.push_back(has_fixes_.take());
    report.checks.push_back(well_formed_.take());
    report.checks.push_back(removes_.take());
    report.checks.push_back(undo_.take());
    report.checks.push_back(exceptions_.take());
  }

 private:
  // Returns the number of flaws found on sample `s`.
  std::size_t check_sample(std::size_t s) {
    const std::string& label = samples_.samples()[s].label;
    const std::string on = "on '" + label + "': ";
    bb::Plan plan = samples_.build(s);
    const std::string before = plan.dump();
    const std::size_t mark = plan.mark();

    std::vector<ks::Flaw> first;
    if (const auto failure = source_.detect(plan, all_steps(plan), first)) {
      exceptions_.fail(on + failure->message());
      return 0;
    }
    if (plan.mark() != mark || plan.dump() != before) {
      detect_const_.fail(on + "detect changed the plan (" + std::to_string(plan.mark() - mark) +
                         " events added; dump differs: " + (plan.dump() != before ? "yes" : "no") +
                         ")");
      return first.size();  // the plan is spoilt for the other checks
    }
    std::vector<ks::Flaw> second;
    if (const auto failure = source_.detect(plan, all_steps(plan), second)) {
      exceptions_.fail(on + failure->message());
    } else if (second != first) {
      deterministic_.fail(on + "two detect calls on the same plan gave " +
                          std::to_string(first.size()) + " and " + std::to_string(second.size()) +
                          " flaws" + (first.size() == second.size() ? ", not the same ones" : ""));
    }
    check_threads(plan, first, on);
    for (std::size_t i : spread(first.size(), options_.max_flaws_per_sample))
      if (!check_fixes(plan, first, first[i], before, on)) {
        plan = samples_.build(s);  // an undo left it changed
      }
    return first.size();
  }

  void check_threads(const bb::Plan& plan, const std::vector<ks::Flaw>& whole,
                     const std::string& on) {
    const ks::GuardedKnowledgeSource* list[] = {&source_};
    std::optional<std::vector<ks::Flaw>> reference;
    for (int threads : options_.threads) {
      scheduler::FlawDetector detector(threads);
      scheduler::DetectionResult result = detector.detect(plan, list);
      for (const ks::PluginFailure& failure : result.failures)
        exceptions_.fail(on + failure.message() + " (" + std::to_string(threads) + " threads)");
      if (!result.failures.empty()) return;
      if (!reference) {
        reference = result.flaws;
        if (sorted(result.flaws) != sorted(whole))
          threads_.fail(on + "detect over blocks of 32 step ids and one call over all steps gave " +
                        "different flaws (" + std::to_string(result.flaws.size()) + " and " +
                        std::to_string(whole.size()) + "): each flaw must be anchored at one step");
      } else if (result.flaws != *reference) {
        threads_.fail(on + "FlawDetector with " + std::to_string(threads) + " and with " +
                      std::to_string(options_.threads.front()) + " threads gave different flaws (" +
                      std::to_string(result.flaws.size()) + " and " +
                      std::to_string(reference->size()) + ")");
      }
    }
  }

  // False when the plan could not be restored (the caller rebuilds it).
  bool check_fixes(bb::Plan& plan, const std::vector<ks::Flaw>& flaws, const ks::Flaw& flaw,
                   const std::string& before, const std::string& on) {
    ++checked_flaws_;
    const std::string flaw_name = flaw_text(source_, plan, flaw);
    ks::FixesOutcome outcome = source_.fixes(plan, flaw);
    if (outcome.failure) {
      exceptions_.fail(on + outcome.failure->message());
      return true;
    }
    if (outcome.fixes.empty()) {
      ++dead_ends_;
      if (!info_.may_report_dead_ends)
        has_fixes_.fail(on + "flaw " + flaw_name +
                        " has no fix (set may_report_dead_ends if that is on purpose)");
      return true;
    }
    const std::size_t count = std::min(outcome.fixes.size(), options_.max_fixes_per_flaw);
    for (std::size_t i = 0; i < count; ++i) {
      const ks::Fix& fix = outcome.fixes[i];
      const std::string what = on + fix_text(info_, fix, i) + " of flaw " + flaw_name;
      const std::size_t mark = plan.mark();
      ks::ApplyOutcome applied;
      try {
        applied = source_.apply(plan, flaw, fix);
      } catch (const std::out_of_range&) {
        // The guard could not undo a refused apply to its mark: the log is
        // shorter than the mark, which the check below reports.
        applied.status = ks::ApplyStatus::kNotApplicable;
      }
      if (plan.mark() < mark) {
        // Only undo can shorten the log: apply took back events that were
        // there before it, which no mark of the host's can restore.
        undo_.fail(what + ": apply undid events from before its mark, so it cannot be undone");
        return false;
      }
      if (applied.status != ks::ApplyStatus::kApplied) {
        if (applied.failure)
          exceptions_.fail(on + applied.failure->message());
        else
          ++not_applicable_;
      } else {
        ++applied_;
        const std::vector<std::string> defects = bb::check_well_formed(plan);
        if (!defects.empty())
          well_formed_.fail(what + " leaves the plan ill-formed: " + defects.front());
        std::vector<ks::Flaw> after;
        if (const auto failure = source_.detect(plan, all_steps(plan), after)) {
          exceptions_.fail(on + failure->message() + " (after " + fix_text(info_, fix, i) + ")");
        } else if (!info_.fixes_may_keep_flaw &&
                   std::find(after.begin(), after.end(), flaw) != after.end()) {
          removes_.fail(what +
                        " leaves that flaw in the plan (set fixes_may_keep_flaw if on purpose)");
        }
        plan.undo_to(mark);
      }
      if (plan.mark() != mark || plan.dump() != before) {
        undo_.fail(what + ": undoing it to its mark does not restore the plan");
        return false;
      }
      std::vector<ks::Flaw> again;
      if (!source_.detect(plan, all_steps(plan), again) && again != flaws)
        undo_.fail(what + ": after undoing it detect finds other flaws than before");
    }
    return true;
  }

  const ks::GuardedKnowledgeSource& source_;
  const ks::KnowledgeSourceInfo& info_;
  const SampleSet& samples_;
  const CheckOptions& options_;
  CheckBuilder detect_const_{"detect-const"};
  CheckBuilder deterministic_{"detect-deterministic"};
  CheckBuilder threads_{"detect-threads"};
  CheckBuilder has_fixes_{"flaws-have-fixes"};
  CheckBuilder well_formed_{"fixes-keep-well-formed"};
  CheckBuilder removes_{"fixes-remove-flaw"};
  CheckBuilder undo_{"undo-restores-plan"};
  CheckBuilder exceptions_{"no-exceptions"};
  std::size_t checked_flaws_ = 0;
  std::size_t dead_ends_ = 0;
  std::size_t applied_ = 0;
  std::size_t not_applicable_ = 0;
};

CheckResult check_budget(const ks::GuardedKnowledgeSource& source, const SampleSet& samples,
                         const CheckOptions& options) {
  CheckBuilder check("detect-budget");
  if (!options.detect_budget) {
    check.set_detail("skipped: " + options.budget_skipped);
    return check.take();
  }
  if (samples.samples().empty()) {
    check.set_detail("skipped: no sample task");
    return check.take();
  }
  bb::Plan plan = samples.large_plan(0, options.large_plan_steps);
  const auto started = std::chrono::steady_clock::now();
  std::vector<ks::Flaw> flaws;
  const std::optional<ks::PluginFailure> failure = source.detect(plan, all_steps(plan), flaws);
  const std::chrono::duration<double> took = std::chrono::steady_clock::now() - started;
  const std::string plan_text = "a plan of " + std::to_string(plan.live_steps().size()) + " steps";
  const auto ms = [](std::chrono::duration<double> d) {
    return std::to_string(static_cast<long long>(d.count() * 1000)) + " ms";
  };
  if (failure) check.fail("on " + plan_text + ": " + failure->message());
  if (took > *options.detect_budget)
    check.fail("detect on " + plan_text + " took " + ms(took) + ", over the budget of " +
               ms(*options.detect_budget));
  check.set_detail(ms(took) + " on " + plan_text + " (budget " + ms(*options.detect_budget) + ", " +
                   std::to_string(flaws.size()) + " flaws)");
  return check.take();
}

}  // namespace

ComponentReport check_knowledge_source(const ks::Registry& registry, std::uint32_t index,
                                       const SampleSet& samples, const CheckOptions& options) {
  const ks::KnowledgeSourceEntry& entry = registry.knowledge_sources()[index];
  ComponentReport report{"knowledge source", entry.info.name, {}};
  CheckBuilder metadata("metadata");
  check_metadata(entry, metadata);
  std::shared_ptr<const ks::KnowledgeSource> instance;
  try {
    instance = registry.create_knowledge_source(index);
  } catch (const std::exception& e) {
    metadata.fail(std::string("the factory fails with the default options: ") + e.what());
  }
  if (instance && instance->info() != entry.info)
    metadata.fail("info() of the instance differs from the info registered");
  metadata.set_detail("name, version, description, flaw class, fix kinds, options and defaults");
  report.checks.push_back(metadata.take());
  if (!instance) return report;  // nothing else can run
  const ks::GuardedKnowledgeSource source(instance, registry.plugin_of(entry).name, index);
  SourceChecker(source, samples, options).run(report);
  report.checks.push_back(check_budget(source, samples, options));
  return report;
}

}  // namespace ipem::conformance

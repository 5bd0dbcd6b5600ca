// The checks of a knowledge source (checks.h): metadata, detect (const,
// deterministic, the same for any thread count and any split of the steps
// into blocks), fixes (present, keeping the plan well-formed, removing
// their flaw, undone exactly), no escaping exception, triggers and anchors
// complete (trigger_checks.h), all of these again with each other legal
// option setting, and the detect budget on a large plan.

#include <algorithm>
#include <chrono>
#include <exception>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "blackboard/well_formed.h"
#include "conformance/checks.h"
#include "conformance/trigger_checks.h"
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

// The check lines the sample checks fill: shared by the run with the
// defaults and the runs with each other option setting, so that the report
// has one line per check whatever the number of settings.
struct SampleChecks {
  CheckBuilder detect_const{"detect-const"};
  CheckBuilder deterministic{"detect-deterministic"};
  CheckBuilder threads{"detect-threads"};
  CheckBuilder has_fixes{"flaws-have-fixes"};
  CheckBuilder well_formed{"fixes-keep-well-formed"};
  CheckBuilder removes{"fixes-remove-flaw"};
  CheckBuilder undo{"undo-restores-plan"};
  CheckBuilder exceptions{"no-exceptions"};
  CheckBuilder triggers{"triggers-complete"};
  CheckBuilder anchors{"anchors-complete"};
};

// What one configuration of a source was checked on.
struct Tally {
  std::size_t flaws = 0;
  std::size_t with_flaws = 0;
  std::size_t checked_flaws = 0;
  std::size_t dead_ends = 0;
  std::size_t applied = 0;
  std::size_t not_applicable = 0;
  TriggerTally triggers;

  Tally& operator+=(const Tally& other) {
    flaws += other.flaws;
    with_flaws += other.with_flaws;
    checked_flaws += other.checked_flaws;
    dead_ends += other.dead_ends;
    applied += other.applied;
    not_applicable += other.not_applicable;
    triggers += other.triggers;
    return *this;
  }
};

// Runs the sample checks of one configured source: the defaults (setting
// empty) or one other option setting, whose failures then open with
// "with SETTING, ".
class SourceChecker {
 public:
  SourceChecker(const ks::GuardedKnowledgeSource& source, const SampleSet& samples,
                const CheckOptions& options, SampleChecks& checks, std::string setting,
                std::size_t max_flaws, std::size_t max_fixes, std::size_t max_changes)
      : source_(source),
        info_(source.info()),
        samples_(samples),
        options_(options),
        checks_(checks),
        setting_(std::move(setting)),
        max_flaws_(max_flaws),
        max_fixes_(max_fixes),
        max_changes_(max_changes) {}

  Tally run() {
    for (std::size_t s = 0; s < samples_.samples().size(); ++s) {
      const std::size_t found = check_sample(s);
      tally_.flaws += found;
      tally_.with_flaws += found > 0 ? 1 : 0;
    }
    return tally_;
  }

 private:
  // Returns the number of flaws found on sample `s`.
  std::size_t check_sample(std::size_t s) {
    const std::string& label = samples_.samples()[s].label;
    const std::string on =
        (setting_.empty() ? std::string() : "with " + setting_ + ", ") + "on '" + label + "': ";
    bb::Plan plan = samples_.build(s);
    const std::string before = plan.dump();
    const std::size_t mark = plan.mark();

    std::vector<ks::Flaw> first;
    if (const auto failure = source_.detect(plan, all_steps(plan), first)) {
      checks_.exceptions.fail(on + failure->message());
      return 0;
    }
    if (plan.mark() != mark || plan.dump() != before) {
      checks_.detect_const.fail(
          on + "detect changed the plan (" + std::to_string(plan.mark() - mark) +
          " events added; dump differs: " + (plan.dump() != before ? "yes" : "no") + ")");
      return first.size();  // the plan is spoilt for the other checks
    }
    std::vector<ks::Flaw> second;
    if (const auto failure = source_.detect(plan, all_steps(plan), second)) {
      checks_.exceptions.fail(on + failure->message());
    } else if (second != first) {
      checks_.deterministic.fail(on + "two detect calls on the same plan gave " +
                                 std::to_string(first.size()) + " and " +
                                 std::to_string(second.size()) + " flaws" +
                                 (first.size() == second.size() ? ", not the same ones" : ""));
    }
    check_threads(plan, first, on);
    for (std::size_t i : spread(first.size(), max_flaws_))
      if (!check_fixes(plan, first, first[i], before, on)) {
        plan = samples_.build(s);  // an undo left it changed
      }
    check_triggers(source_, samples_, plan, on, max_changes_, checks_.triggers, checks_.anchors,
                   tally_.triggers);
    return first.size();
  }

  // FlawDetector with every thread count and block size: the same flaws as
  // one call over all steps (each flaw reported by the one block holding
  // its anchor), and the same list for every thread count; for a source
  // that declares anchored detection, exactly that call's list, each
  // block's flaws anchored at its steps (key[0]).
  void check_threads(const bb::Plan& plan, const std::vector<ks::Flaw>& whole,
                     const std::string& on) {
    const ks::GuardedKnowledgeSource* list[] = {&source_};
    const bool anchored = info_.detection == ks::DetectionScope::kAnchors;
    for (std::size_t block : options_.block_sizes) {
      std::optional<std::vector<ks::Flaw>> reference;
      const std::string blocks =
          "detect over blocks of " + std::to_string(block) + " step id" + (block == 1 ? "" : "s");
      for (int threads : options_.threads) {
        scheduler::FlawDetector detector(threads, block);
        const std::vector<scheduler::DetectionJob> jobs = detector.block_jobs(plan, list);
        std::vector<scheduler::DetectionJobResult> results = detector.run(plan, jobs);
        std::vector<ks::Flaw> flaws;
        for (std::size_t j = 0; j < results.size(); ++j) {
          if (results[j].failure) {
            checks_.exceptions.fail(on + results[j].failure->message() + " (" +
                                    std::to_string(threads) + " threads)");
            return;
          }
          for (const ks::Flaw& flaw : results[j].flaws) {
            if (anchored &&
                (flaw.key[0] < jobs[j].steps.first || flaw.key[0] >= jobs[j].steps.last)) {
              checks_.threads.fail(
                  on + blocks + ": the block [" + std::to_string(jobs[j].steps.first) + ", " +
                  std::to_string(jobs[j].steps.last) + ") reported a flaw anchored at s" +
                  std::to_string(flaw.key[0]) +
                  ", but the source declares anchored detection (key[0] in its block)");
              return;
            }
            flaws.push_back(flaw);
          }
        }
        if (!reference) {
          reference = flaws;
          if (sorted(flaws) != sorted(whole)) {
            checks_.threads.fail(
                on + blocks + " and one call over all steps gave different flaws (" +
                std::to_string(flaws.size()) + " and " + std::to_string(whole.size()) +
                "): each flaw must be reported once, by the block holding its "
                "anchor step, whatever the blocks");
            return;
          }
          if (anchored && flaws != whole) {
            checks_.threads.fail(on + blocks +
                                 " gave the flaws of one call over all steps in another order, but "
                                 "the source declares anchored detection (ascending key[0])");
            return;
          }
        } else if (flaws != *reference) {
          checks_.threads.fail(on + blocks + ": FlawDetector with " + std::to_string(threads) +
                               " and with " + std::to_string(options_.threads.front()) +
                               " threads gave different flaws (" + std::to_string(flaws.size()) +
                               " and " + std::to_string(reference->size()) + ")");
          return;
        }
      }
    }
  }

  // False when the plan could not be restored (the caller rebuilds it).
  bool check_fixes(bb::Plan& plan, const std::vector<ks::Flaw>& flaws, const ks::Flaw& flaw,
                   const std::string& before, const std::string& on) {
    ++tally_.checked_flaws;
    const std::string flaw_name = flaw_text(source_, plan, flaw);
    ks::FixesOutcome outcome = source_.fixes(plan, flaw);
    if (outcome.failure) {
      checks_.exceptions.fail(on + outcome.failure->message());
      return true;
    }
    if (outcome.fixes.empty()) {
      ++tally_.dead_ends;
      if (!info_.may_report_dead_ends)
        checks_.has_fixes.fail(on + "flaw " + flaw_name +
                               " has no fix (set may_report_dead_ends if that is on purpose)");
      return true;
    }
    const std::size_t count = std::min(outcome.fixes.size(), max_fixes_);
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
        checks_.undo.fail(what +
                          ": apply undid events from before its mark, so it cannot be undone");
        return false;
      }
      if (applied.status != ks::ApplyStatus::kApplied) {
        if (applied.failure)
          checks_.exceptions.fail(on + applied.failure->message());
        else
          ++tally_.not_applicable;
      } else {
        ++tally_.applied;
        const std::vector<std::string> defects = bb::check_well_formed(plan);
        if (!defects.empty())
          checks_.well_formed.fail(what + " leaves the plan ill-formed: " + defects.front());
        std::vector<ks::Flaw> after;
        if (const auto failure = source_.detect(plan, all_steps(plan), after)) {
          checks_.exceptions.fail(on + failure->message() + " (after " + fix_text(info_, fix, i) +
                                  ")");
        } else if (!info_.fixes_may_keep_flaw &&
                   std::find(after.begin(), after.end(), flaw) != after.end()) {
          checks_.removes.fail(
              what + " leaves that flaw in the plan (set fixes_may_keep_flaw if on purpose)");
        }
        plan.undo_to(mark);
      }
      if (plan.mark() != mark || plan.dump() != before) {
        checks_.undo.fail(what + ": undoing it to its mark does not restore the plan");
        return false;
      }
      std::vector<ks::Flaw> again;
      if (!source_.detect(plan, all_steps(plan), again) && again != flaws)
        checks_.undo.fail(what + ": after undoing it detect finds other flaws than before");
    }
    return true;
  }

  const ks::GuardedKnowledgeSource& source_;
  const ks::KnowledgeSourceInfo& info_;
  const SampleSet& samples_;
  const CheckOptions& options_;
  SampleChecks& checks_;
  std::string setting_;
  std::size_t max_flaws_;
  std::size_t max_fixes_;
  std::size_t max_changes_;
  Tally tally_;
};

// The details of the sample checks: what the defaults were checked on, and
// how many other option settings (`variants`) were checked the same way.
void finish_sample_checks(SampleChecks& checks, const ks::KnowledgeSourceInfo& info,
                          const CheckOptions& options, const SampleSet& samples,
                          const Tally& defaults, std::size_t settings, const Tally& variants,
                          ComponentReport& report) {
  const std::string plans = std::to_string(samples.samples().size());
  const std::string other =
      std::to_string(settings) + " other option setting" + (settings == 1 ? "" : "s");
  // "; with 2 other option settings (up to 4 flaws per plan): 40 more".
  const auto also = [&](std::optional<std::size_t> more, const char* what = "") {
    if (settings == 0) return std::string();
    if (!more) return "; the same with " + other;
    return "; with " + other + " (up to " + std::to_string(options.max_flaws_per_variant) +
           " flaws per plan): " + std::to_string(*more) + " more" + what;
  };
  checks.detect_const.set_detail(std::to_string(defaults.flaws) + " flaws on " +
                                 std::to_string(defaults.with_flaws) + " of " + plans + " plans" +
                                 also(variants.flaws));
  checks.deterministic.set_detail("two calls compared on every plan" + also(std::nullopt));
  std::string counts;
  for (int t : options.threads) counts += (counts.empty() ? "" : ", ") + std::to_string(t);
  std::string sizes;
  for (std::size_t b : options.block_sizes)
    sizes += (sizes.empty() ? "" : ", ") + std::to_string(b);
  checks.threads.set_detail("FlawDetector with " + counts + " threads and blocks of " + sizes +
                            " steps, and one call over all steps" +
                            (info.detection == ks::DetectionScope::kAnchors
                                 ? " (anchored: the same order, key[0] in the block)"
                                 : "") +
                            also(std::nullopt));
  const TriggerTally& t = defaults.triggers;
  checks.triggers.set_detail(
      std::to_string(t.changes) + " changes of the plans, " + std::to_string(t.events) +
      " events, " + std::to_string(t.outside) + " of them outside the triggers (" +
      (info.triggers == bb::kNoEvents ? std::string("none")
                                      : bb::describe_event_mask(info.triggers)) +
      ")" + also(variants.triggers.changes, " changes"));
  checks.anchors.set_detail(
      info.detection == ks::DetectionScope::kAnchors
          ? std::to_string(t.stretches) + " stretches of events after " +
                std::to_string(t.changes) +
                " changes, the anchors named against the flaws that changed" +
                also(variants.triggers.stretches, " stretches")
          : "skipped: detected over the whole plan after any trigger (detection whole-plan)");
  checks.has_fixes.set_detail(
      defaults.with_flaws + variants.with_flaws == 0
          ? "no flaw on any plan: nothing to check" + also(std::nullopt)
          : std::to_string(defaults.checked_flaws) + " flaws checked, " +
                std::to_string(defaults.dead_ends) + " without fix" +
                (info.may_report_dead_ends ? " (declared: may_report_dead_ends)" : "") +
                also(variants.checked_flaws));
  const std::string applied = std::to_string(defaults.applied) + " fixes applied, " +
                              std::to_string(defaults.not_applicable) + " refused by apply" +
                              also(variants.applied, " applied");
  checks.well_formed.set_detail(applied);
  checks.removes.set_detail(info.fixes_may_keep_flaw ? "skipped: declared fixes_may_keep_flaw"
                                                     : applied);
  checks.undo.set_detail(std::to_string(defaults.applied + defaults.not_applicable) +
                         " undos compared by dump()" +
                         also(variants.applied + variants.not_applicable));
  checks.exceptions.set_detail("detect, fixes, apply and describe through the host's guard" +
                               also(std::nullopt));
  for (CheckBuilder* check : {&checks.detect_const, &checks.deterministic, &checks.threads,
                              &checks.has_fixes, &checks.well_formed, &checks.removes, &checks.undo,
                              &checks.exceptions, &checks.triggers, &checks.anchors})
    report.checks.push_back(check->take());
}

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
  const std::string plugin = registry.plugin_of(entry).name;
  const ks::GuardedKnowledgeSource source(instance, plugin, index);
  SampleChecks checks;
  const Tally defaults =
      SourceChecker(source, samples, options, checks, "", options.max_flaws_per_sample,
                    options.max_fixes_per_flaw, options.max_changes_per_sample)
          .run();

  // Each other legal setting, one option at a time, the rest defaults.
  CheckBuilder accepted("options-accepted");
  std::vector<std::string> tried;
  std::size_t refused = 0;
  Tally variants;
  for (const ks::OptionSpec& spec : entry.info.options) {
    if (ks::check_option_spec(spec)) continue;  // metadata says why
    for (const std::string& setting : option_settings(spec)) {
      std::shared_ptr<const ks::KnowledgeSource> variant;
      try {
        variant = registry.create_knowledge_source(index, std::span(&setting, 1));
      } catch (const std::exception& e) {
        ++refused;
        accepted.fail("the factory fails with " + setting + ", a legal value: " + e.what());
        continue;
      }
      if (variant->info() != entry.info) {
        accepted.fail("with " + setting +
                      ", info() of the instance differs from the info registered");
        continue;
      }
      tried.push_back(setting);
      const ks::GuardedKnowledgeSource guarded(variant, plugin, index);
      variants +=
          SourceChecker(guarded, samples, options, checks, setting, options.max_flaws_per_variant,
                        options.max_fixes_per_variant, options.max_changes_per_variant)
              .run();
    }
  }
  std::string listed;
  for (std::size_t i = 0; i < tried.size() && i < 6; ++i)
    listed += (listed.empty() ? "" : ", ") + tried[i];
  if (tried.size() > 6) listed += ", ...";
  if (entry.info.options.empty())
    accepted.set_detail("no options declared");
  else if (tried.empty() && refused == 0)
    accepted.set_detail("only string options: checked with their defaults");
  else
    accepted.set_detail(std::to_string(tried.size() + refused) + " other setting" +
                        (tried.size() + refused == 1 ? "" : "s") + ", one option at a time" +
                        (refused ? ", " + std::to_string(refused) + " refused" : "") +
                        (listed.empty() ? "" : ": " + listed));
  report.checks.push_back(accepted.take());
  finish_sample_checks(checks, entry.info, options, samples, defaults, tried.size(), variants,
                       report);
  report.checks.push_back(check_budget(source, samples, options));
  return report;
}

}  // namespace ipem::conformance

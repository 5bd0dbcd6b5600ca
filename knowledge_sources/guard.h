#pragma once
// Every call the host makes into a knowledge source goes through a guard: an
// exception escaping a plugin (std::exception or anything else) becomes a
// PluginFailure naming plugin, call and flaw instead of unwinding through the
// scheduler, and a failed or refused apply leaves the plan exactly as before.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "knowledge_sources/knowledge_source.h"
#include "knowledge_sources/registry.h"

namespace ipem::knowledge_sources {

// What the scheduler does after a PluginFailure (its --on-plugin-failure
// option): drop the failing fix or task and go on, or stop the run.
enum class OnPluginFailure : std::uint8_t { kSkipFix, kStop };

// "skip-fix", "stop".
std::string_view to_string(OnPluginFailure policy);
std::optional<OnPluginFailure> parse_on_plugin_failure(std::string_view text);

struct PluginFailure {
  std::string plugin;            // the plugin's name
  std::string knowledge_source;  // the component's name
  std::string call;              // "detect", "fixes" or "apply"
  std::string flaw;              // describe() of the flaw; empty for detect
  std::string what;              // the exception's what(), or what the host found wrong

  // "plugin 'p', knowledge source 'k', apply on <flaw>: <what>".
  std::string message() const;
};

enum class ApplyStatus : std::uint8_t {
  kApplied,        // the fix changed the plan
  kNotApplicable,  // apply returned false; the plan is as before
  kFailed,         // apply threw; the plan is as before, `failure` says why
};

struct ApplyOutcome {
  ApplyStatus status = ApplyStatus::kApplied;
  std::optional<PluginFailure> failure;
};

struct FixesOutcome {
  std::vector<Fix> fixes;
  std::optional<PluginFailure> failure;  // set: `fixes` is empty
};

// One configured knowledge source behind the guard. Const calls are as
// thread-safe as the knowledge source itself.
class GuardedKnowledgeSource {
 public:
  // `source_index` is the source's registry index, written into each flaw.
  GuardedKnowledgeSource(std::shared_ptr<const KnowledgeSource> source, std::string plugin,
                         std::uint32_t source_index);

  const KnowledgeSourceInfo& info() const { return source_->info(); }
  std::uint32_t source_index() const { return source_index_; }
  const std::string& plugin() const { return plugin_; }

  // Appends the flaws of `steps` with their source set. On failure `out` is
  // cut back to what it held before the call.
  std::optional<PluginFailure> detect(const blackboard::Plan& plan, StepRange steps,
                                      std::vector<Flaw>& out) const;
  // A fix with an undeclared kind or a non-finite cost is reported as a
  // failure of the knowledge source.
  FixesOutcome fixes(const blackboard::Plan& plan, const Flaw& flaw) const;
  // Takes plan.mark() first and undoes to it when apply throws or returns
  // false. Throws std::invalid_argument (a host bug) for a flaw of another
  // source.
  ApplyOutcome apply(blackboard::Plan& plan, const Flaw& flaw, const Fix& fix) const;
  // describe(), or a note saying how it failed; never throws.
  std::string describe(const blackboard::Plan& plan, const Flaw& flaw) const;
  // affected_anchors(); on a failure `anchors` asks for the whole plan.
  std::optional<PluginFailure> affected_anchors(const blackboard::Plan& plan,
                                                const blackboard::PlanChanges& changes,
                                                std::span<const Flaw> cached,
                                                AnchorSet& anchors) const;

 private:
  PluginFailure failure(std::string_view call, std::string flaw, std::string what) const;

  std::shared_ptr<const KnowledgeSource> source_;
  std::string plugin_;
  std::uint32_t source_index_;
};

// Creates knowledge source `index` of `registry` with `settings` and guards
// it. Throws as Registry::create_knowledge_source.
GuardedKnowledgeSource make_guarded_knowledge_source(const Registry& registry, std::uint32_t index,
                                                     std::span<const std::string> settings = {});

// Every knowledge source of `registry`, in registry order, each created
// with its own share of `settings`: those written "SOURCE.option=value" for
// its name, the prefix removed (SearchSettings::knowledge_source_settings,
// what a strategy requires). What a program that links the plugins
// statically assembles; `ipem` also merges the user's --ks-option.
std::vector<GuardedKnowledgeSource> make_guarded_knowledge_sources(
    const Registry& registry, std::span<const std::string> settings = {});

}  // namespace ipem::knowledge_sources

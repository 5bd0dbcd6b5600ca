#include "knowledge_sources/guard.h"

#include <cmath>
#include <exception>
#include <stdexcept>
#include <utility>

namespace ipem::knowledge_sources {
namespace {

constexpr std::string_view kForeignException = "an exception not derived from std::exception";

// The message of the exception being handled; called only inside a catch.
std::string current_exception_message() {
  try {
    throw;
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return std::string(kForeignException);
  }
}

}  // namespace

std::string_view to_string(OnPluginFailure policy) {
  switch (policy) {
    case OnPluginFailure::kSkipFix:
      return "skip-fix";
    case OnPluginFailure::kStop:
      return "stop";
  }
  return "?";
}

std::optional<OnPluginFailure> parse_on_plugin_failure(std::string_view text) {
  if (text == "skip-fix") return OnPluginFailure::kSkipFix;
  if (text == "stop") return OnPluginFailure::kStop;
  return std::nullopt;
}

std::string PluginFailure::message() const {
  std::string text =
      "plugin '" + plugin + "', knowledge source '" + knowledge_source + "', " + call;
  if (!flaw.empty()) text += " on " + flaw;
  return text + ": " + what;
}

GuardedKnowledgeSource::GuardedKnowledgeSource(std::shared_ptr<const KnowledgeSource> source,
                                               std::string plugin, std::uint32_t source_index)
    : source_(std::move(source)), plugin_(std::move(plugin)), source_index_(source_index) {
  if (!source_) throw std::invalid_argument("GuardedKnowledgeSource needs a knowledge source");
}

PluginFailure GuardedKnowledgeSource::failure(std::string_view call, std::string flaw,
                                              std::string what) const {
  return PluginFailure{plugin_, source_->info().name, std::string(call), std::move(flaw),
                       std::move(what)};
}

std::string GuardedKnowledgeSource::describe(const blackboard::Plan& plan, const Flaw& flaw) const {
  try {
    return source_->describe(plan, flaw);
  } catch (...) {
    return "(describe failed: " + current_exception_message() + ")";
  }
}

std::optional<PluginFailure> GuardedKnowledgeSource::detect(const blackboard::Plan& plan,
                                                            StepRange steps,
                                                            std::vector<Flaw>& out) const {
  const std::size_t before = out.size();
  try {
    source_->detect(plan, steps, out);
  } catch (...) {
    std::string what = current_exception_message();
    out.resize(before);
    return failure("detect", {}, std::move(what));
  }
  for (std::size_t i = before; i < out.size(); ++i) out[i].source = source_index_;
  return std::nullopt;
}

std::optional<PluginFailure> GuardedKnowledgeSource::affected_anchors(
    const blackboard::Plan& plan, const blackboard::PlanChanges& changes,
    std::span<const Flaw> cached, AnchorSet& anchors) const {
  try {
    source_->affected_anchors(plan, changes, cached, anchors);
  } catch (...) {
    std::string what = current_exception_message();
    anchors.add_whole_plan();
    return failure("affected_anchors", {}, std::move(what));
  }
  return std::nullopt;
}

FixesOutcome GuardedKnowledgeSource::fixes(const blackboard::Plan& plan, const Flaw& flaw) const {
  FixesOutcome outcome;
  try {
    outcome.fixes = source_->fixes(plan, flaw);
  } catch (...) {
    std::string what = current_exception_message();
    return {{}, failure("fixes", describe(plan, flaw), std::move(what))};
  }
  const std::size_t kinds = source_->info().fix_kinds.size();
  for (std::size_t i = 0; i < outcome.fixes.size(); ++i) {
    const Fix& fix = outcome.fixes[i];
    std::string problem;
    if (fix.kind >= kinds) {
      problem = "fix " + std::to_string(i) + " has kind " + std::to_string(fix.kind) +
                ", but the knowledge source declares " + std::to_string(kinds) +
                (kinds == 1 ? " fix kind" : " fix kinds");
    } else if (!std::isfinite(fix.cost)) {
      problem = "fix " + std::to_string(i) + " has a cost that is not a finite number";
    }
    if (!problem.empty()) return {{}, failure("fixes", describe(plan, flaw), std::move(problem))};
  }
  return outcome;
}

ApplyOutcome GuardedKnowledgeSource::apply(blackboard::Plan& plan, const Flaw& flaw,
                                           const Fix& fix) const {
  if (flaw.source != source_index_)
    throw std::invalid_argument("flaw of source " + std::to_string(flaw.source) +
                                " given to knowledge source '" + source_->info().name +
                                "' (source " + std::to_string(source_index_) + ")");
  const std::size_t mark = plan.mark();
  bool applied = false;
  try {
    applied = source_->apply(plan, flaw, fix);
  } catch (...) {
    std::string what = current_exception_message();
    plan.undo_to(mark);
    // Described on the restored plan, which is the one the flaw was found in.
    return {ApplyStatus::kFailed, failure("apply", describe(plan, flaw), std::move(what))};
  }
  if (!applied) {
    plan.undo_to(mark);
    return {ApplyStatus::kNotApplicable, std::nullopt};
  }
  return {ApplyStatus::kApplied, std::nullopt};
}

std::vector<GuardedKnowledgeSource> make_guarded_knowledge_sources(
    const Registry& registry, std::span<const std::string> settings) {
  std::vector<GuardedKnowledgeSource> sources;
  for (std::uint32_t index = 0; index < registry.knowledge_sources().size(); ++index) {
    const std::string prefix = registry.knowledge_sources()[index].info.name + ".";
    std::vector<std::string> own;
    for (const std::string& setting : settings)
      if (setting.starts_with(prefix)) own.push_back(setting.substr(prefix.size()));
    sources.push_back(make_guarded_knowledge_source(registry, index, own));
  }
  return sources;
}

GuardedKnowledgeSource make_guarded_knowledge_source(const Registry& registry, std::uint32_t index,
                                                     std::span<const std::string> settings) {
  std::shared_ptr<const KnowledgeSource> source = registry.create_knowledge_source(index, settings);
  return GuardedKnowledgeSource(
      std::move(source), registry.plugin_of(registry.knowledge_sources()[index]).name, index);
}

}  // namespace ipem::knowledge_sources

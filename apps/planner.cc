#include "apps/planner.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <map>
#include <utility>
#include <variant>

#include "blackboard/method_preconditions.h"
#include "knowledge_sources/flaw_classes.h"
#include "solution/extract.h"
#include "solution/validator.h"

namespace ipem::apps {

namespace ks = ipem::knowledge_sources;

namespace {

struct SourceSetting {
  std::string source;
  std::string option;  // "name=value"
};

// "linearize.codesignation=possible" -> {"linearize", "codesignation=possible"}.
SourceSetting split_source_setting(const std::string& setting) {
  const std::size_t equals = setting.find('=');
  const std::size_t dot = setting.find('.');
  if (dot == std::string::npos || dot == 0 || (equals != std::string::npos && dot > equals))
    throw SetupError("knowledge source setting '" + setting +
                     "' is not of the form SOURCE.OPTION=VALUE");
  return {setting.substr(0, dot), setting.substr(dot + 1)};
}

std::string option_name(const std::string& option) { return option.substr(0, option.find('=')); }

// "a, b, c".
std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ", ") + item;
  return out;
}

std::string names_of(const ks::Registry& registry, bool strategies) {
  std::vector<std::string> names;
  if (strategies) {
    for (const ks::StrategyEntry& entry : registry.strategies()) names.push_back(entry.info.name);
  } else {
    for (const ks::KnowledgeSourceEntry& entry : registry.knowledge_sources())
      names.push_back(entry.info.name);
  }
  return names.empty() ? "none" : join(names);
}

// The sources to run: those named, or every one found (for planning, all
// but the executing ones).
std::vector<std::uint32_t> chosen_sources(const ks::Registry& registry, const PlannerConfig& config,
                                          Purpose purpose) {
  std::vector<std::uint32_t> chosen;
  if (config.knowledge_sources.empty()) {
    for (std::uint32_t i = 0; i < registry.knowledge_sources().size(); ++i)
      if (purpose == Purpose::kExecution ||
          !knowledge_sources::is_execution_class(registry.knowledge_sources()[i].info.flaw_class))
        chosen.push_back(i);
  } else {
    for (const std::string& name : config.knowledge_sources) {
      const auto index = registry.find_knowledge_source(name);
      if (!index)
        throw SetupError("unknown knowledge source '" + name +
                         "' (found: " + names_of(registry, false) + ")");
      if (std::find(chosen.begin(), chosen.end(), *index) == chosen.end()) chosen.push_back(*index);
    }
  }
  if (chosen.empty()) throw SetupError("no knowledge source was found on the plugin search path");
  return chosen;
}

using SourceSettings = std::map<std::string, std::map<std::string, std::string>>;

// The settings among `given` ("source.option=value") of the options in
// `agreeing` ("source.option").
std::vector<std::string> settings_of(const std::vector<std::string>& given,
                                     const std::vector<std::string>& agreeing) {
  std::vector<std::string> out;
  for (const std::string& setting : given)
    for (const std::string& option : agreeing)
      if (setting.starts_with(option) && setting.size() > option.size() &&
          setting[option.size()] == '=')
        out.push_back(setting);
  return out;
}

// Options that declare the same agreement (OptionSpec::agreement, e.g.
// execute's and linearize's conflict reading, plugins/common/threats.h)
// take one value: the user's --ks-option for one of them sets them all,
// else the strategy's does; two different values from the same side are
// refused, naming both.
void agree(SourceSettings& settings, const ks::Registry& registry,
           const std::vector<std::string>& required_settings,
           const std::vector<std::string>& user_settings) {
  for (const std::string& agreement : registry.agreements()) {
    const std::vector<std::string> agreeing = registry.agreeing_settings(agreement);
    const std::vector<std::string> from_user = settings_of(user_settings, agreeing);
    const std::vector<std::string> chosen =
        from_user.empty() ? settings_of(required_settings, agreeing) : from_user;
    if (chosen.empty()) continue;
    const auto value_of = [](const std::string& setting) {
      return setting.substr(setting.find('=') + 1);
    };
    for (const std::string& setting : chosen)
      if (value_of(setting) != value_of(chosen.front()))
        throw SetupError((from_user.empty() ? "the strategy's settings '" : "--ks-option '") +
                         chosen.front() + "' and '" + setting +
                         "' disagree: options that agree on '" + agreement + "' (" +
                         join(agreeing) +
                         ") take one value in a run; give them one value, or set only one of "
                         "them and the others follow");
    for (const std::string& option : agreeing) {
      const SourceSetting s = split_source_setting(option + "=");
      settings[s.source][option_name(s.option)] =
          option_name(s.option) + "=" + value_of(chosen.front());
    }
  }
}

std::vector<ks::GuardedKnowledgeSource> configure_sources(
    const ks::Registry& registry, const PlannerConfig& config,
    const std::vector<std::string>& required_settings, Purpose purpose) {
  // Per source, option name -> "name=value"; the user's settings replace the
  // strategy's (OptionValues refuses an option given twice).
  SourceSettings settings;
  for (const std::string& setting : required_settings) {
    SourceSetting s = split_source_setting(setting);
    settings[s.source][option_name(s.option)] = s.option;
  }
  for (const std::string& setting : config.source_settings) {
    SourceSetting s = split_source_setting(setting);
    if (!registry.find_knowledge_source(s.source))
      throw SetupError("--ks-option '" + setting + "': unknown knowledge source '" + s.source +
                       "' (found: " + names_of(registry, false) + ")");
    settings[s.source][option_name(s.option)] = s.option;
  }

  agree(settings, registry, required_settings, config.source_settings);

  std::vector<ks::GuardedKnowledgeSource> sources;
  for (std::uint32_t index : chosen_sources(registry, config, purpose)) {
    const ks::KnowledgeSourceEntry& entry = registry.knowledge_sources()[index];
    std::vector<std::string> own;
    if (auto it = settings.find(entry.info.name); it != settings.end())
      for (const auto& [name, option] : it->second) own.push_back(option);
    try {
      sources.push_back(ks::make_guarded_knowledge_source(registry, index, own));
    } catch (const std::exception& e) {
      throw SetupError(e.what());
    }
    if (auto logger = spdlog::get("ipem")) {
      std::string options;
      for (const std::string& option : own) options += (options.empty() ? "" : ", ") + option;
      logger->debug("knowledge source {} with {}", entry.info.name,
                    options.empty() ? std::string("its defaults") : options);
    }
  }
  return sources;
}

}  // namespace

Assembly assemble(blackboard::PlanningTask& task, const PlannerConfig& config, Purpose purpose) {
  if (config.threads < 1) throw SetupError("--threads must be at least 1");
  Assembly assembly;
  assembly.registry = std::make_unique<ks::Registry>();
  ks::Registry& registry = *assembly.registry;
  ks::PluginLoader loader(registry);
  std::string refused;
  for (const ks::LoadResult& result : loader.load(ks::plugin_search_path(config.plugin_dirs)))
    if (const auto* error = std::get_if<ks::LoadError>(&result))
      refused += (refused.empty() ? "" : "\n") + error->message();
  if (!refused.empty()) throw SetupError("a plugin was refused:\n" + refused);

  const std::optional<std::uint32_t> strategy_index = registry.find_strategy(config.strategy);
  if (!strategy_index)
    throw SetupError("unknown strategy '" + config.strategy +
                     "' (found: " + names_of(registry, true) + ")");
  const ks::StrategyEntry& strategy_entry = registry.strategies()[*strategy_index];
  std::shared_ptr<ks::Strategy> strategy;
  try {
    strategy = registry.create_strategy(*strategy_index, config.strategy_settings);
  } catch (const std::exception& e) {
    throw SetupError(e.what());
  }
  ks::SearchSettings settings;
  try {
    settings = strategy->search_settings();
  } catch (const std::exception& e) {
    throw SetupError(registry.describe(strategy_entry) + ", search_settings: " + e.what());
  }
  assembly.strategy = scheduler::StrategyHandle{strategy, strategy_entry.info.name,
                                                registry.plugin_of(strategy_entry).name};
  blackboard::prepare_hierarchical_task(task);
  assembly.sources =
      configure_sources(registry, config, settings.knowledge_source_settings, purpose);
  return assembly;
}

Planner::Planner(blackboard::PlanningTask& task, const PlannerConfig& config)
    : task_(&task), assembly_(assemble(task, config, Purpose::kPlanning)) {
  try {
    plan_ = std::make_unique<blackboard::Plan>(task);
  } catch (const std::invalid_argument& e) {
    throw SetupError(std::string("the problem cannot be planned for: ") + e.what());
  }

  scheduler::SchedulerOptions options;
  options.threads = config.threads;
  options.on_plugin_failure = config.on_plugin_failure;
  options.accept_solution = [this](const blackboard::Plan& plan, std::string& reason) {
    try {
      solution::SolutionPlan extracted = solution::extract_solution(plan);
      const solution::Verdict verdict = solution::validate(*task_, extracted);
      if (!verdict.valid) {
        reason = last_rejection_ = verdict.str();
        return false;
      }
      solution_ = std::move(extracted);
      return true;
    } catch (const solution::ExtractionError& e) {
      reason = last_rejection_ = e.what();
      return false;
    }
  };
  scheduler_ = std::make_unique<scheduler::Scheduler>(*plan_, std::move(assembly_.sources),
                                                      assembly_.strategy, std::move(options));
}

}  // namespace ipem::apps

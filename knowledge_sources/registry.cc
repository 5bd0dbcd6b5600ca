#include "knowledge_sources/registry.h"

#include <algorithm>
#include <exception>
#include <utility>

namespace ipem::knowledge_sources {
namespace {

std::string in_quotes(std::string_view text) { return "'" + std::string(text) + "'"; }

bool valid_component_name(std::string_view name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
           c == '_' || c == '.';
  });
}

// What a plugin's register callback hands over, kept apart until the whole
// plugin has been checked so that a refused plugin adds nothing.
class StagingRegistrar final : public Registrar {
 public:
  void add_knowledge_source(KnowledgeSourceInfo info, KnowledgeSourceFactory factory) override {
    knowledge_sources.emplace_back(std::move(info), std::move(factory));
  }
  void add_strategy(StrategyInfo info, StrategyFactory factory) override {
    strategies.emplace_back(std::move(info), std::move(factory));
  }

  std::vector<std::pair<KnowledgeSourceInfo, KnowledgeSourceFactory>> knowledge_sources;
  std::vector<std::pair<StrategyInfo, StrategyFactory>> strategies;
};

// The checks both kinds share: name, options. `kind` is "knowledge source"
// or "strategy".
void check_component(std::string_view kind, const std::string& name,
                     const std::vector<OptionSpec>& options, bool has_factory) {
  if (!valid_component_name(name))
    throw RegistrationError(std::string(kind) + " name " + in_quotes(name) +
                            " must be non-empty letters, digits, '-', '_' and '.'");
  const std::string what = std::string(kind) + " " + in_quotes(name);
  if (!has_factory) throw RegistrationError(what + " has no factory");
  for (std::size_t i = 0; i < options.size(); ++i) {
    if (auto problem = check_option_spec(options[i]))
      throw RegistrationError(what + ": " + *problem);
    for (std::size_t j = 0; j < i; ++j)
      if (options[j].name == options[i].name)
        throw RegistrationError(what + ": option " + in_quotes(options[i].name) +
                                " is declared twice");
  }
}

void check_knowledge_source(const KnowledgeSourceInfo& info, bool has_factory) {
  check_component("knowledge source", info.name, info.options, has_factory);
  const std::string what = "knowledge source " + in_quotes(info.name);
  if (info.flaw_class.empty()) throw RegistrationError(what + " has no flaw class");
  if (info.fix_kinds.empty()) throw RegistrationError(what + " declares no fix kinds");
  if ((info.triggers & ~blackboard::kAllEvents) != 0)
    throw RegistrationError(what + " has triggers outside the known event kinds");
  if (info.detection != DetectionScope::kWholePlan && info.detection != DetectionScope::kAnchors)
    throw RegistrationError(what + " declares an unknown detection scope");
}

// How refusals name a plugin: "plugin 'a' (/x/a.so)", so both files show.
std::string holder(const PluginRecord& plugin) {
  return "plugin " + in_quotes(plugin.name) + " (" + plugin.origin + ")";
}

template <typename Entry>
std::optional<std::uint32_t> find_by_name(const std::vector<Entry>& entries,
                                          std::string_view name) {
  for (std::size_t i = 0; i < entries.size(); ++i)
    if (entries[i].info.name == name) return static_cast<std::uint32_t>(i);
  return std::nullopt;
}

// Calls a factory, turning whatever goes wrong into PluginCallError, and ties
// the instance to its library so the code of its destructor stays mapped.
template <typename Product, typename Factory>
std::shared_ptr<Product> make_instance(const Factory& factory, const OptionValues& values,
                                       const LibraryHandle& library, const std::string& owner) {
  std::unique_ptr<Product> made;
  try {
    made = factory(values);
  } catch (const std::exception& e) {
    throw PluginCallError(owner + ": factory failed: " + e.what());
  } catch (...) {
    throw PluginCallError(owner + ": factory failed: an exception not derived from std::exception");
  }
  if (!made) throw PluginCallError(owner + ": factory returned no instance");
  return std::shared_ptr<Product>(made.release(), [library](Product* p) { delete p; });
}

}  // namespace

Registry::~Registry() {
  // The entries first: their factories are code of the libraries.
  knowledge_sources_.clear();
  strategies_.clear();
  plugins_.clear();
}

void Registry::register_static(const PluginInfo& info) {
  register_plugin(info, nullptr, std::string(kStaticOrigin));
}

void Registry::register_library(const PluginInfo& info, LibraryHandle library,
                                const std::filesystem::path& path) {
  register_plugin(info, std::move(library), path.string());
}

void Registry::register_plugin(const PluginInfo& info, LibraryHandle library, std::string origin) {
  // The version first: another version's PluginInfo may differ past it.
  if (info.api_version != kPluginApiVersion)
    throw RegistrationError("built for plugin API version " + std::to_string(info.api_version) +
                            ", but this ipem implements version " +
                            std::to_string(kPluginApiVersion));
  if (info.name == nullptr || *info.name == '\0')
    throw RegistrationError("the plugin has no name (PluginInfo::name is null or empty)");
  const std::string name = info.name;
  if (info.version == nullptr)
    throw RegistrationError("plugin " + in_quotes(name) +
                            " has no version (PluginInfo::version is null)");
  if (info.register_plugin == nullptr)
    throw RegistrationError("plugin " + in_quotes(name) +
                            " has no register callback (PluginInfo::register_plugin is null)");
  for (const PluginRecord& p : plugins_)
    if (p.name == name)
      throw RegistrationError("plugin " + in_quotes(name) + " is already loaded from " + p.origin);

  StagingRegistrar staged;
  try {
    info.register_plugin(staged);
  } catch (const std::exception& e) {
    throw RegistrationError("plugin " + in_quotes(name) + ": register callback threw: " + e.what());
  } catch (...) {
    throw RegistrationError("plugin " + in_quotes(name) +
                            ": register callback threw an exception not derived from "
                            "std::exception");
  }
  if (staged.knowledge_sources.empty() && staged.strategies.empty())
    throw RegistrationError("plugin " + in_quotes(name) +
                            " registered no knowledge source and no strategy");

  const PluginRecord record{library, name, info.version, origin};
  const std::string newcomer = holder(record);
  for (std::size_t i = 0; i < staged.knowledge_sources.size(); ++i) {
    const auto& [ks, factory] = staged.knowledge_sources[i];
    check_knowledge_source(ks, static_cast<bool>(factory));
    const std::string what = "knowledge source " + in_quotes(ks.name) + " of " + newcomer;
    if (auto at = find_by_name(knowledge_sources_, ks.name))
      throw RegistrationError(what + " is already registered by " +
                              holder(plugins_[knowledge_sources_[*at].plugin]));
    for (std::size_t j = 0; j < i; ++j)
      if (staged.knowledge_sources[j].first.name == ks.name)
        throw RegistrationError(what + " is registered twice");
    check_agreements(ks, what, i, staged.knowledge_sources);
  }
  for (std::size_t i = 0; i < staged.strategies.size(); ++i) {
    const auto& [strategy, factory] = staged.strategies[i];
    check_component("strategy", strategy.name, strategy.options, static_cast<bool>(factory));
    const std::string what = "strategy " + in_quotes(strategy.name) + " of " + newcomer;
    if (auto at = find_by_name(strategies_, strategy.name))
      throw RegistrationError(what + " is already registered by " +
                              holder(plugins_[strategies_[*at].plugin]));
    for (std::size_t j = 0; j < i; ++j)
      if (staged.strategies[j].first.name == strategy.name)
        throw RegistrationError(what + " is registered twice");
  }

  const auto plugin = static_cast<std::uint32_t>(plugins_.size());
  plugins_.push_back(record);
  for (auto& [ks, factory] : staged.knowledge_sources)
    knowledge_sources_.push_back({library, std::move(ks), std::move(factory), plugin});
  for (auto& [strategy, factory] : staged.strategies)
    strategies_.push_back({library, std::move(strategy), std::move(factory), plugin});
}

void Registry::check_agreements(
    const KnowledgeSourceInfo& source, const std::string& what, std::size_t staged_index,
    const std::vector<std::pair<KnowledgeSourceInfo, KnowledgeSourceFactory>>& staged) const {
  // Options that must take one value must accept the same values.
  const auto compare = [&](const OptionSpec& mine, const KnowledgeSourceInfo& other_source,
                           const OptionSpec& other) {
    if (other.agreement != mine.agreement) return;
    if (other.type != mine.type || other.choices != mine.choices)
      throw RegistrationError(what + ": option " + in_quotes(mine.name) + " agrees on " +
                              in_quotes(mine.agreement) + " with " +
                              in_quotes(other_source.name + "." + other.name) +
                              ", but its type or choices differ");
  };
  for (const OptionSpec& mine : source.options) {
    if (mine.agreement.empty()) continue;
    for (const KnowledgeSourceEntry& entry : knowledge_sources_)
      for (const OptionSpec& other : entry.info.options) compare(mine, entry.info, other);
    for (std::size_t j = 0; j < staged_index; ++j)
      for (const OptionSpec& other : staged[j].first.options) compare(mine, staged[j].first, other);
  }
}

std::vector<std::string> Registry::agreements() const {
  std::vector<std::string> out;
  for (const KnowledgeSourceEntry& entry : knowledge_sources_)
    for (const OptionSpec& option : entry.info.options)
      if (!option.agreement.empty() &&
          std::find(out.begin(), out.end(), option.agreement) == out.end())
        out.push_back(option.agreement);
  return out;
}

std::vector<std::string> Registry::agreeing_settings(std::string_view agreement) const {
  std::vector<std::string> out;
  for (const KnowledgeSourceEntry& entry : knowledge_sources_)
    for (const OptionSpec& option : entry.info.options)
      if (!agreement.empty() && option.agreement == agreement)
        out.push_back(entry.info.name + "." + option.name);
  return out;
}

std::optional<std::uint32_t> Registry::find_knowledge_source(std::string_view name) const {
  return find_by_name(knowledge_sources_, name);
}

std::optional<std::uint32_t> Registry::find_strategy(std::string_view name) const {
  return find_by_name(strategies_, name);
}

std::string Registry::describe(const KnowledgeSourceEntry& entry) const {
  return "knowledge source " + in_quotes(entry.info.name) + " (plugin " +
         in_quotes(plugin_of(entry).name) + ")";
}

std::string Registry::describe(const StrategyEntry& entry) const {
  return "strategy " + in_quotes(entry.info.name) + " (plugin " + in_quotes(plugin_of(entry).name) +
         ")";
}

std::shared_ptr<KnowledgeSource> Registry::create_knowledge_source(
    std::uint32_t index, std::span<const std::string> settings) const {
  const KnowledgeSourceEntry& entry = knowledge_sources_.at(index);
  const std::string owner = describe(entry);
  const OptionValues values = OptionValues::parse(owner, entry.info.options, settings);
  auto instance = make_instance<KnowledgeSource>(entry.factory, values, entry.library, owner);
  // The scheduler trusts info() for fix kinds and triggers; it must be the
  // registered one.
  if (instance->info().name != entry.info.name)
    throw PluginCallError(owner + ": factory made a knowledge source named " +
                          in_quotes(instance->info().name));
  return instance;
}

std::shared_ptr<Strategy> Registry::create_strategy(std::uint32_t index,
                                                    std::span<const std::string> settings) const {
  const StrategyEntry& entry = strategies_.at(index);
  const std::string owner = describe(entry);
  const OptionValues values = OptionValues::parse(owner, entry.info.options, settings);
  return make_instance<Strategy>(entry.factory, values, entry.library, owner);
}

}  // namespace ipem::knowledge_sources

#pragma once
// The host's registry of plugins: for every knowledge source and strategy
// its info, factory, origin and the shared library it came from. A plugin's
// registration is all or nothing, so a refused plugin leaves no trace; and
// the library of a plugin stays loaded while anything it produced (an
// instance, a factory, a copied info) is still alive.

#include <boost/dll/shared_library.hpp>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "knowledge_sources/plugin_api.h"

namespace ipem::knowledge_sources {

// A plugin the registry refused; the message is the reason alone (the
// loader pairs it with the file).
class RegistrationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A factory that threw or returned nothing, or made an instance whose info
// names another component.
class PluginCallError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Shared ownership of a loaded library; null for static plugins.
using LibraryHandle = std::shared_ptr<const boost::dll::shared_library>;

inline constexpr std::string_view kStaticOrigin = "static";

struct PluginRecord {
  LibraryHandle library;  // first member: destroyed last
  std::string name;
  std::string version;
  std::string origin;  // the file's path, or kStaticOrigin
};

struct KnowledgeSourceEntry {
  LibraryHandle library;  // first member: outlives the factory below
  KnowledgeSourceInfo info;
  KnowledgeSourceFactory factory;
  std::uint32_t plugin = 0;  // index into Registry::plugins()
};

struct StrategyEntry {
  LibraryHandle library;
  StrategyInfo info;
  StrategyFactory factory;
  std::uint32_t plugin = 0;
};

class Registry {
 public:
  Registry() = default;
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;
  ~Registry();

  // Registers a plugin linked into the executable (unit tests, built-ins),
  // e.g. register_static(IPEM_STATIC_PLUGIN_INFO(my_plugin)()). Throws
  // RegistrationError with the reason when the plugin is refused.
  void register_static(const PluginInfo& info);
  // Registers a plugin from `library`, loaded from `path`; used by
  // PluginLoader. Throws RegistrationError; nothing is kept then.
  void register_library(const PluginInfo& info, LibraryHandle library,
                        const std::filesystem::path& path);

  std::span<const PluginRecord> plugins() const { return plugins_; }
  // Flaw::source is an index into this list.
  std::span<const KnowledgeSourceEntry> knowledge_sources() const { return knowledge_sources_; }
  std::span<const StrategyEntry> strategies() const { return strategies_; }
  std::optional<std::uint32_t> find_knowledge_source(std::string_view name) const;
  std::optional<std::uint32_t> find_strategy(std::string_view name) const;
  const PluginRecord& plugin_of(const KnowledgeSourceEntry& entry) const {
    return plugins_[entry.plugin];
  }
  const PluginRecord& plugin_of(const StrategyEntry& entry) const { return plugins_[entry.plugin]; }

  // Parses `settings` ("name=value") against the component's options and
  // calls its factory. The instance keeps its library loaded, so it may
  // outlive the registry. Throws OptionError for bad settings and
  // PluginCallError when the factory fails.
  std::shared_ptr<KnowledgeSource> create_knowledge_source(
      std::uint32_t index, std::span<const std::string> settings = {}) const;
  std::shared_ptr<Strategy> create_strategy(std::uint32_t index,
                                            std::span<const std::string> settings = {}) const;

  // The agreements (OptionSpec::agreement) the knowledge sources' options
  // declare, each once, in registration order; and the options of one, as
  // "source.option", in registration order. A host sets them alike.
  std::vector<std::string> agreements() const;
  std::vector<std::string> agreeing_settings(std::string_view agreement) const;

  // "knowledge source 'x' (plugin 'y')": how messages name a component.
  std::string describe(const KnowledgeSourceEntry& entry) const;
  std::string describe(const StrategyEntry& entry) const;

 private:
  void register_plugin(const PluginInfo& info, LibraryHandle library, std::string origin);
  // Refuses `source` (staged as staged[staged_index]) when an option agrees
  // with one, registered or staged before it, of another type or choices.
  void check_agreements(
      const KnowledgeSourceInfo& source, const std::string& what, std::size_t staged_index,
      const std::vector<std::pair<KnowledgeSourceInfo, KnowledgeSourceFactory>>& staged) const;

  // Declared first so it is destroyed last: the entries below hold
  // std::functions and strings whose code lives in these libraries.
  std::vector<PluginRecord> plugins_;
  std::vector<KnowledgeSourceEntry> knowledge_sources_;
  std::vector<StrategyEntry> strategies_;
};

}  // namespace ipem::knowledge_sources

#pragma once
// Finds and loads plugin libraries into a Registry. Each file gives either a
// loaded plugin or a LoadError naming the exact reason; a bad file never
// crashes the host and never keeps the other files from loading (LLVM's
// PassPlugin::Load, file by file).

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <unordered_set>
#include <variant>
#include <vector>

#include "knowledge_sources/registry.h"

namespace ipem::knowledge_sources {

// The C symbol every plugin exports (IPEM_PLUGIN writes it).
inline constexpr const char* kEntryPointName = "ipem_plugin_info";
// The environment variable listing extra plugin folders, ':'-separated.
inline constexpr const char* kPluginPathVariable = "IPEM_PLUGIN_PATH";

struct LoadedPlugin {
  std::filesystem::path path;
  std::string name;
  std::string version;
};

struct LoadError {
  std::filesystem::path path;
  std::string reason;
  // "PATH: REASON", as `ipem plugins` prints it.
  std::string message() const { return path.string() + ": " + reason; }
};

using LoadResult = std::variant<LoadedPlugin, LoadError>;

// One place to look: a folder whose module files are all loaded, or a
// single file. Folders of the build and install trees and of
// IPEM_PLUGIN_PATH may be absent; a --plugins entry must exist.
struct SearchEntry {
  enum class Origin { kBuild, kInstall, kEnvironment, kCommandLine };
  std::filesystem::path path;
  Origin origin = Origin::kCommandLine;
};

// "build", "install", "IPEM_PLUGIN_PATH", "--plugins".
std::string_view to_string(SearchEntry::Origin origin);

// The platform's module suffix, ".so" on Linux; the same one ipem_add_plugin
// gives its modules.
std::string_view plugin_suffix();

// The folder this build writes its plugins to (a compile definition).
std::filesystem::path build_plugin_dir();
// <exe dir>/../lib/ipem/plugins for the running executable.
std::filesystem::path install_plugin_dir();
// A ':'-separated list split into folders; empty parts are skipped.
std::vector<std::filesystem::path> split_plugin_path(std::string_view value);

// The search path in order: the build folder (left out when the running
// executable is installed: its install folder exists and is another
// folder), the install folder, every
// folder of `environment` (IPEM_PLUGIN_PATH's value, null when unset), then
// each `command_line` entry. A folder listed twice is kept the first time.
std::vector<SearchEntry> plugin_search_path(std::span<const std::filesystem::path> command_line,
                                            const char* environment);
// The same with the process's IPEM_PLUGIN_PATH.
std::vector<SearchEntry> plugin_search_path(std::span<const std::filesystem::path> command_line);

class PluginLoader {
 public:
  explicit PluginLoader(Registry& registry) : registry_(registry) {}

  // Loads every module file of every entry, in order, a folder's files by
  // name. A file already loaded by this loader (under any path) is skipped.
  std::vector<LoadResult> load(std::span<const SearchEntry> search_path);
  // Loads one file, whatever its suffix. Opened with RTLD_NOW | RTLD_LOCAL,
  // so that a missing symbol shows now and two plugins' symbols never mix.
  LoadResult load_file(const std::filesystem::path& file);

 private:
  void load_folder(const SearchEntry& entry, std::vector<LoadResult>& results);

  Registry& registry_;
  std::unordered_set<std::string> loaded_files_;  // canonical paths
};

}  // namespace ipem::knowledge_sources

#include "knowledge_sources/loader.h"

#include <dlfcn.h>

#include <boost/dll/runtime_symbol_info.hpp>

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <memory>
#include <system_error>

#ifndef IPEM_BUILD_PLUGIN_DIR
#error "IPEM_BUILD_PLUGIN_DIR must name the build tree's plugin folder"
#endif
#ifndef IPEM_PLUGIN_SUFFIX
#error "IPEM_PLUGIN_SUFFIX must be the module suffix ipem_add_plugin uses"
#endif

namespace ipem::knowledge_sources {
namespace {

namespace fs = std::filesystem;

// The key under which a file counts as loaded: its canonical path, so that
// the build and install folders or a symlink do not load one file twice.
std::string file_key(const fs::path& path) {
  std::error_code error;
  fs::path canonical = fs::weakly_canonical(path, error);
  return (error ? fs::absolute(path) : canonical).lexically_normal().string();
}

// dlopen's own message: Boost.DLL's error code only says "bad file
// descriptor", while dlerror() still holds the reason after a failed load.
std::string dlopen_message(const std::error_code& error) {
  const char* message = ::dlerror();
  return message != nullptr ? std::string(message) : error.message();
}

}  // namespace

std::string_view to_string(SearchEntry::Origin origin) {
  switch (origin) {
    case SearchEntry::Origin::kBuild:
      return "build";
    case SearchEntry::Origin::kInstall:
      return "install";
    case SearchEntry::Origin::kEnvironment:
      return kPluginPathVariable;
    case SearchEntry::Origin::kCommandLine:
      return "--plugins";
  }
  return "?";
}

std::string_view plugin_suffix() { return IPEM_PLUGIN_SUFFIX; }

fs::path build_plugin_dir() { return fs::path(IPEM_BUILD_PLUGIN_DIR).lexically_normal(); }

fs::path install_plugin_dir() {
  std::error_code error;
  const fs::path exe = boost::dll::program_location(error);
  if (error) return {};
  return (exe.parent_path() / ".." / "lib" / "ipem" / "plugins").lexically_normal();
}

std::vector<fs::path> split_plugin_path(std::string_view value) {
  std::vector<fs::path> dirs;
  while (true) {
    const std::size_t colon = value.find(':');
    const std::string_view part = value.substr(0, colon);
    if (!part.empty()) dirs.emplace_back(part);
    if (colon == std::string_view::npos) break;
    value.remove_prefix(colon + 1);
  }
  return dirs;
}

std::vector<SearchEntry> plugin_search_path(std::span<const fs::path> command_line,
                                            const char* environment) {
  std::vector<SearchEntry> entries;
  std::unordered_set<std::string> seen;
  auto add = [&](const fs::path& path, SearchEntry::Origin origin) {
    if (path.empty()) return;
    if (seen.insert(file_key(path)).second) entries.push_back({path, origin});
  };
  // An installed ipem (its install folder exists and is not the build
  // folder) leaves the build tree it was made in alone: the same plugins
  // there would clash by name with the installed copies.
  const fs::path install = install_plugin_dir();
  std::error_code error;
  const bool installed = !install.empty() && fs::is_directory(install, error) &&
                         file_key(install) != file_key(build_plugin_dir());
  if (!installed) add(build_plugin_dir(), SearchEntry::Origin::kBuild);
  add(install, SearchEntry::Origin::kInstall);
  if (environment != nullptr)
    for (const fs::path& dir : split_plugin_path(environment))
      add(dir, SearchEntry::Origin::kEnvironment);
  for (const fs::path& path : command_line) add(path, SearchEntry::Origin::kCommandLine);
  return entries;
}

std::vector<SearchEntry> plugin_search_path(std::span<const fs::path> command_line) {
  return plugin_search_path(command_line, std::getenv(kPluginPathVariable));
}

std::vector<LoadResult> PluginLoader::load(std::span<const SearchEntry> search_path) {
  std::vector<LoadResult> results;
  for (const SearchEntry& entry : search_path) {
    std::error_code error;
    const fs::file_status status = fs::status(entry.path, error);
    if (!fs::exists(status)) {
      // Default folders need not exist; a folder the user named must.
      if (entry.origin == SearchEntry::Origin::kCommandLine)
        results.push_back(LoadError{entry.path, "no such file or directory"});
      continue;
    }
    if (fs::is_directory(status)) {
      load_folder(entry, results);
    } else if (!loaded_files_.contains(file_key(entry.path))) {
      results.push_back(load_file(entry.path));
    }
  }
  return results;
}

void PluginLoader::load_folder(const SearchEntry& entry, std::vector<LoadResult>& results) {
  std::vector<fs::path> files;
  std::error_code error;
  for (fs::directory_iterator it(entry.path, error), end; !error && it != end;
       it.increment(error)) {
    std::error_code status_error;
    if (it->path().extension() == plugin_suffix() && it->is_regular_file(status_error))
      files.push_back(it->path());
  }
  if (error) {
    results.push_back(LoadError{entry.path, "cannot read the folder: " + error.message()});
    return;
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& file : files)
    if (!loaded_files_.contains(file_key(file))) results.push_back(load_file(file));
}

LoadResult PluginLoader::load_file(const fs::path& file) {
  const fs::path path = fs::absolute(file).lexically_normal();
  loaded_files_.insert(file_key(path));

  auto library = std::make_shared<boost::dll::shared_library>();
  std::error_code error;
  ::dlerror();  // clear a stale message
  library->load(path, boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local, error);
  if (error || !library->is_loaded())
    return LoadError{path, "cannot be loaded as a shared library: " + dlopen_message(error)};
  if (!library->has(kEntryPointName))
    return LoadError{path, std::string("does not export the entry point '") + kEntryPointName +
                               "' (see IPEM_PLUGIN in knowledge_sources/plugin_api.h)"};

  PluginInfo info;
  try {
    info = library->get<PluginInfo()>(kEntryPointName)();
  } catch (const std::exception& e) {
    return LoadError{path, std::string("the entry point threw: ") + e.what()};
  } catch (...) {
    return LoadError{path, "the entry point threw an exception not derived from std::exception"};
  }
  try {
    registry_.register_library(info, library, path);
  } catch (const RegistrationError& e) {
    return LoadError{path, e.what()};
  }
  return LoadedPlugin{path, info.name, info.version};
}

}  // namespace ipem::knowledge_sources

#include "knowledge_sources/loader.h"

#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "knowledge_sources/guard.h"
#include "knowledge_sources/plugin_api.h"
#include "tests/knowledge_sources/test_support.h"

namespace ipem::knowledge_sources {
namespace {

namespace fs = std::filesystem;
using testing::LampPlan;
using testing::plugin_file;
using testing::plugin_folder;

std::vector<SearchEntry> folders(std::initializer_list<const char*> names) {
  std::vector<SearchEntry> entries;
  for (const char* name : names)
    entries.push_back({plugin_folder(name), SearchEntry::Origin::kCommandLine});
  return entries;
}

// Each result as "OK name version" or "ERROR reason", keyed by file name.
std::vector<std::pair<std::string, std::string>> summary(const std::vector<LoadResult>& results) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const LoadResult& r : results) {
    if (const auto* ok = std::get_if<LoadedPlugin>(&r)) {
      out.emplace_back(ok->path.filename().string(), "OK " + ok->name + " " + ok->version);
    } else {
      const auto& error = std::get<LoadError>(r);
      out.emplace_back(error.path.filename().string(), "ERROR " + error.reason);
    }
  }
  return out;
}

fs::path absolute_file(const std::string& folder, const std::string& stem) {
  return fs::absolute(plugin_file(folder, stem)).lexically_normal();
}

TEST(PluginLoader, GoodPluginLoadsWithItsMetadata) {
  Registry registry;
  PluginLoader loader(registry);
  const auto results = loader.load(folders({"good"}));
  ASSERT_EQ(results.size(), 1u);
  const auto* loaded = std::get_if<LoadedPlugin>(&results[0]);
  ASSERT_NE(loaded, nullptr) << std::get<LoadError>(results[0]).message();
  EXPECT_EQ(loaded->name, "ipem-test-good");
  EXPECT_EQ(loaded->version, "1.2.0");
  EXPECT_EQ(loaded->path, absolute_file("good", "test_good"));

  ASSERT_EQ(registry.plugins().size(), 1u);
  EXPECT_EQ(registry.plugins()[0].origin, absolute_file("good", "test_good").string());
  EXPECT_NE(registry.plugins()[0].library, nullptr);
  ASSERT_EQ(registry.knowledge_sources().size(), 1u);
  EXPECT_EQ(registry.knowledge_sources()[0].info.name, "count-unexecuted");
  EXPECT_EQ(registry.knowledge_sources()[0].info.fix_kinds,
            (std::vector<std::string>{"execute", "time-out"}));
  ASSERT_EQ(registry.strategies().size(), 1u);
  EXPECT_EQ(registry.strategies()[0].info.name, "fewest-fixes");
}

TEST(PluginLoader, StaticAndDynamicBuildsGiveTheSameInfo) {
  Registry dynamic_registry;
  PluginLoader loader(dynamic_registry);
  loader.load(folders({"good"}));
  Registry static_registry;
  static_registry.register_static(IPEM_STATIC_PLUGIN_INFO(test_good)());

  ASSERT_EQ(dynamic_registry.plugins().size(), 1u);
  EXPECT_EQ(dynamic_registry.plugins()[0].name, static_registry.plugins()[0].name);
  EXPECT_EQ(dynamic_registry.plugins()[0].version, static_registry.plugins()[0].version);
  ASSERT_EQ(dynamic_registry.knowledge_sources().size(),
            static_registry.knowledge_sources().size());
  EXPECT_EQ(dynamic_registry.knowledge_sources()[0].info,
            static_registry.knowledge_sources()[0].info);
  ASSERT_EQ(dynamic_registry.strategies().size(), static_registry.strategies().size());
  EXPECT_EQ(dynamic_registry.strategies()[0].info, static_registry.strategies()[0].info);

  // And the two instances behave the same on one plan.
  LampPlan lamps;
  std::vector<Flaw> from_module, from_archive;
  dynamic_registry.create_knowledge_source(0)->detect(lamps.plan(), {0, 10}, from_module);
  static_registry.create_knowledge_source(0)->detect(lamps.plan(), {0, 10}, from_archive);
  EXPECT_EQ(from_module, from_archive);
  EXPECT_EQ(from_module.size(), 3u);
}

TEST(PluginLoader, EveryRefusalHasItsReason) {
  Registry registry;
  PluginLoader loader(registry);
  const auto results = loader.load(folders({"bad"}));
  const std::string text_file = absolute_file("bad", "not-a-plugin").string();
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"no_entry.so",
       "ERROR does not export the entry point 'ipem_plugin_info' (see IPEM_PLUGIN in "
       "knowledge_sources/plugin_api.h)"},
      {"not-a-plugin.so",
       "ERROR cannot be loaded as a shared library: " + text_file + ": invalid ELF header"},
      {"null_name.so", "ERROR the plugin has no name (PluginInfo::name is null or empty)"},
      {"null_register.so",
       "ERROR plugin 'ipem-test-null-register' has no register callback "
       "(PluginInfo::register_plugin is null)"},
      {"register_throws.so",
       "ERROR plugin 'ipem-test-register-throws': register callback threw: no configuration "
       "found"},
      {"registers_nothing.so",
       "ERROR plugin 'ipem-test-empty' registered no knowledge source and no strategy"},
      {"wrong_version.so",
       "ERROR built for plugin API version 99, but this ipem implements version " +
           std::to_string(kPluginApiVersion)},
  };
  EXPECT_EQ(summary(results), expected);
  EXPECT_TRUE(registry.plugins().empty());
  EXPECT_TRUE(registry.strategies().empty());  // nothing of register_throws is kept

  const auto& error = std::get<LoadError>(results[6]);
  EXPECT_EQ(error.message(), absolute_file("bad", "wrong_version").string() +
                                 ": built for plugin API version 99, but this ipem implements "
                                 "version " +
                                 std::to_string(kPluginApiVersion));
}

TEST(PluginLoader, BadFilesDoNotStopTheOthers) {
  Registry registry;
  PluginLoader loader(registry);
  const auto results = loader.load(folders({"bad", "good", "throwing"}));
  std::size_t loaded = 0, refused = 0;
  for (const LoadResult& r : results)
    (std::holds_alternative<LoadedPlugin>(r) ? loaded : refused)++;
  EXPECT_EQ(loaded, 2u);
  EXPECT_EQ(refused, 7u);
  EXPECT_EQ(registry.find_knowledge_source("count-unexecuted"), 0u);
  EXPECT_EQ(registry.find_knowledge_source("throwing"), 1u);
}

TEST(PluginLoader, DuplicatePluginNameNamesTheFirstFile) {
  for (bool first_a : {true, false}) {
    Registry registry;
    PluginLoader loader(registry);
    const auto results = first_a ? loader.load(folders({"duplicate_a", "duplicate_b"}))
                                 : loader.load(folders({"duplicate_b", "duplicate_a"}));
    ASSERT_EQ(results.size(), 2u);
    const fs::path winner = first_a ? absolute_file("duplicate_a", "duplicate_first")
                                    : absolute_file("duplicate_b", "duplicate_second");
    ASSERT_TRUE(std::holds_alternative<LoadedPlugin>(results[0]));
    EXPECT_EQ(std::get<LoadedPlugin>(results[0]).path, winner);
    ASSERT_TRUE(std::holds_alternative<LoadError>(results[1]));
    EXPECT_EQ(std::get<LoadError>(results[1]).reason,
              "plugin 'ipem-test-duplicate' is already loaded from " + winner.string());
    ASSERT_EQ(registry.strategies().size(), 1u);
    EXPECT_EQ(registry.strategies()[0].info.name, first_a ? "oldest-first" : "newest-first");
  }
}

TEST(PluginLoader, DuplicateComponentNameNamesBothFiles) {
  Registry registry;
  PluginLoader loader(registry);
  const auto results = loader.load(folders({"good", "clash"}));
  ASSERT_EQ(results.size(), 2u);
  ASSERT_TRUE(std::holds_alternative<LoadError>(results[1]));
  EXPECT_EQ(std::get<LoadError>(results[1]).reason,
            "knowledge source 'count-unexecuted' of plugin 'ipem-test-clash' (" +
                absolute_file("clash", "test_clash").string() +
                ") is already registered by plugin 'ipem-test-good' (" +
                absolute_file("good", "test_good").string() + ")");
  EXPECT_EQ(registry.plugins().size(), 1u);
}

TEST(PluginLoader, EntriesMayBeFilesAndAreLoadedOnce) {
  Registry registry;
  PluginLoader loader(registry);
  const std::vector<SearchEntry> entries = {
      {plugin_file("good", "test_good"), SearchEntry::Origin::kCommandLine},
      {plugin_folder("good"), SearchEntry::Origin::kEnvironment},
      {plugin_folder("good") / ".." / "good" / "test_good.so", SearchEntry::Origin::kCommandLine}};
  const auto results = loader.load(entries);
  ASSERT_EQ(results.size(), 1u);
  EXPECT_TRUE(std::holds_alternative<LoadedPlugin>(results[0]));
  // A later load() with the same loader skips it too.
  EXPECT_TRUE(loader.load(folders({"good"})).empty());
}

TEST(PluginLoader, MissingFoldersOnlyMatterOnTheCommandLine) {
  Registry registry;
  PluginLoader loader(registry);
  const fs::path missing = plugin_folder("no-such-folder");
  const std::vector<SearchEntry> entries = {{missing, SearchEntry::Origin::kBuild},
                                            {missing, SearchEntry::Origin::kInstall},
                                            {missing, SearchEntry::Origin::kEnvironment},
                                            {missing, SearchEntry::Origin::kCommandLine}};
  const auto results = loader.load(entries);
  ASSERT_EQ(results.size(), 1u);
  ASSERT_TRUE(std::holds_alternative<LoadError>(results[0]));
  EXPECT_EQ(std::get<LoadError>(results[0]).message(),
            missing.string() + ": no such file or directory");
}

TEST(PluginSearchPath, SplitsThePathVariable) {
  EXPECT_EQ(split_plugin_path(""), std::vector<fs::path>{});
  EXPECT_EQ(split_plugin_path("/a"), (std::vector<fs::path>{"/a"}));
  EXPECT_EQ(split_plugin_path("/a::b/c:"), (std::vector<fs::path>{"/a", "b/c"}));
}

TEST(PluginSearchPath, BuildInstallEnvironmentThenCommandLine) {
  const std::vector<fs::path> command_line = {"/cli/one", "/cli/two", "/env/one"};
  const auto entries = plugin_search_path(command_line, "/env/one:/env/two");
  ASSERT_GE(entries.size(), 5u);
  EXPECT_EQ(entries[0].path, build_plugin_dir());
  EXPECT_EQ(entries[0].origin, SearchEntry::Origin::kBuild);
  std::size_t next = 1;
  if (entries[1].origin == SearchEntry::Origin::kInstall) {
    EXPECT_EQ(entries[1].path, install_plugin_dir());
    next = 2;
  }
  ASSERT_EQ(entries.size(), next + 4);  // "/env/one" from the command line is a repeat
  EXPECT_EQ(entries[next].path, "/env/one");
  EXPECT_EQ(entries[next].origin, SearchEntry::Origin::kEnvironment);
  EXPECT_EQ(entries[next + 1].path, "/env/two");
  EXPECT_EQ(entries[next + 2].path, "/cli/one");
  EXPECT_EQ(entries[next + 2].origin, SearchEntry::Origin::kCommandLine);
  EXPECT_EQ(entries[next + 3].path, "/cli/two");
  EXPECT_EQ(build_plugin_dir().filename(), "plugins");
  EXPECT_EQ(install_plugin_dir().parent_path().filename(), "ipem");
  EXPECT_EQ(to_string(SearchEntry::Origin::kEnvironment), "IPEM_PLUGIN_PATH");
}

TEST(PluginSearchPath, ReadsIpemPluginPathAndItsOrderDecidesDuplicates) {
  const std::string a = plugin_folder("duplicate_a").string();
  ASSERT_EQ(setenv("IPEM_PLUGIN_PATH", a.c_str(), 1), 0);
  const std::vector<fs::path> command_line = {plugin_folder("duplicate_b")};
  const auto entries = plugin_search_path(command_line);
  unsetenv("IPEM_PLUGIN_PATH");

  Registry registry;
  PluginLoader loader(registry);
  const auto results = summary(loader.load(entries));
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"duplicate_first.so", "OK ipem-test-duplicate 1.0"},
      {"duplicate_second.so", "ERROR plugin 'ipem-test-duplicate' is already loaded from " +
                                  absolute_file("duplicate_a", "duplicate_first").string()}};
  // The build folder may hold real plugins; only ours are compared.
  std::vector<std::pair<std::string, std::string>> ours;
  for (const auto& r : results)
    if (r.first.rfind("duplicate_", 0) == 0) ours.push_back(r);
  EXPECT_EQ(ours, expected);
}

TEST(PluginLoader, InstancesOutliveTheRegistry) {
  std::shared_ptr<KnowledgeSource> source;
  {
    Registry registry;
    PluginLoader loader(registry);
    loader.load(folders({"good"}));
    source = registry.create_knowledge_source(0, std::vector<std::string>{"label=pending"});
  }
  // The library is still mapped: calls and the destructor run its code.
  LampPlan lamps;
  std::vector<Flaw> flaws;
  source->detect(lamps.plan(), {0, 5}, flaws);
  ASSERT_EQ(flaws.size(), 3u);
  EXPECT_EQ(source->describe(lamps.plan(), flaws[0]).rfind("pending step s2 ", 0), 0u);
  EXPECT_TRUE(source->apply(lamps.plan(), flaws[0], source->fixes(lamps.plan(), flaws[0])[0]));
  source.reset();
}

// Whether the module at `path` is mapped, without loading it.
bool module_loaded(const fs::path& path) {
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_NOLOAD);
  if (handle == nullptr) return false;
  ::dlclose(handle);  // RTLD_NOLOAD still took a reference
  return true;
}

TEST(PluginLoader, TheLibraryUnloadsWithItsLastObject) {
  const fs::path file = absolute_file("good", "test_good");
  ASSERT_FALSE(module_loaded(file));
  std::shared_ptr<Strategy> strategy;
  {
    Registry registry;
    PluginLoader loader(registry);
    loader.load(folders({"good"}));
    EXPECT_TRUE(module_loaded(file));
    strategy = registry.create_strategy(0);
  }
  EXPECT_TRUE(module_loaded(file));  // the strategy's code is still needed
  strategy.reset();
  EXPECT_FALSE(module_loaded(file));

  // A refused file is not kept either.
  Registry registry;
  PluginLoader loader(registry);
  loader.load(folders({"bad"}));
  EXPECT_FALSE(module_loaded(absolute_file("bad", "wrong_version")));
}

TEST(PluginLoader, ExceptionsFromALoadedModuleAreGuarded) {
  Registry registry;
  PluginLoader loader(registry);
  loader.load(folders({"throwing"}));
  ASSERT_EQ(registry.knowledge_sources().size(), 1u);
  LampPlan lamps;
  const std::string before = lamps.plan().dump();
  for (const char* kind : {"exception=std", "exception=other"}) {
    const std::vector<std::string> settings = {"throw-in=apply", kind};
    const GuardedKnowledgeSource guarded = make_guarded_knowledge_source(registry, 0, settings);
    const ApplyOutcome outcome = guarded.apply(lamps.plan(), Flaw{0, {2}}, Fix{});
    EXPECT_EQ(outcome.status, ApplyStatus::kFailed);
    ASSERT_TRUE(outcome.failure);
    EXPECT_EQ(outcome.failure->plugin, "ipem-test-throwing");
    EXPECT_EQ(outcome.failure->what, std::string(kind) == "exception=std"
                                         ? "deliberate failure in apply at s2"
                                         : "an exception not derived from std::exception");
    EXPECT_EQ(lamps.plan().dump(), before);
  }
}

}  // namespace
}  // namespace ipem::knowledge_sources

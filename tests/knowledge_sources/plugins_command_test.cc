// `ipem plugins` through the built binary: listing, errors, exit codes.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/knowledge_sources/test_support.h"

namespace ipem::knowledge_sources {
namespace {

namespace fs = std::filesystem;
using testing::plugin_file;
using testing::plugin_folder;

struct CommandRun {
  int status = -1;
  std::string out;
  std::string err;
};

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string quote(const std::string& text) { return "'" + text + "'"; }

// Runs `ipem plugins ARGS` with IPEM_PLUGIN_PATH set to `plugin_path`.
CommandRun run_plugins(const std::string& args, const std::string& plugin_path = "") {
  // ctest runs tests in parallel: every run gets files of its own.
  static int runs = 0;
  const std::string stem =
      "ipem_plugins_" + std::to_string(::getpid()) + "_" + std::to_string(++runs);
  const fs::path dir = ::testing::TempDir();
  const fs::path out = dir / (stem + "_out.txt");
  const fs::path err = dir / (stem + "_err.txt");
  const std::string command = "IPEM_PLUGIN_PATH=" + quote(plugin_path) + " " + quote(IPEM_BINARY) +
                              " plugins " + args + " >" + quote(out.string()) + " 2>" +
                              quote(err.string());
  const int raw = std::system(command.c_str());
  CommandRun run;
  run.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  run.out = slurp(out);
  run.err = slurp(err);
  fs::remove(out);
  fs::remove(err);
  return run;
}

std::string folder_arg(const char* name) {
  return "--plugins " + quote(plugin_folder(name).string());
}

std::string absolute_file(const std::string& folder, const std::string& stem) {
  return fs::absolute(plugin_file(folder, stem)).lexically_normal().string();
}

TEST(PluginsCommand, ListsTheGoodPluginFromItsMetadata) {
  const CommandRun run = run_plugins(folder_arg("good"));
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const std::string expected_ks =
      "\ncount-unexecuted 1.0 (knowledge source)\n"
      "  Reports every live primitive step that has not started executing and fixes it\n"
      "  by marking the step executing (or timed out). A test knowledge source.\n"
      "  plugin:      ipem-test-good 1.2.0\n"
      "  file:        " +
      absolute_file("good", "test_good") +
      "\n"
      "  flaw class:  unexecuted-step\n"
      "  triggers:    StepAdded,StepRemoved,StepStateChanged\n"
      "  fix kinds:   execute, time-out\n"
      "  options:\n"
      "    cost (double >= 0, default 1)\n"
      "        The cost of the execute fix; time-out costs one more.\n"
      "    offer-time-out (bool, default true)\n"
      "        Also offer marking the step timed out.\n"
      "    label (string, default unexecuted)\n"
      "        The word describe() opens with.\n";
  EXPECT_NE(run.out.find(expected_ks), std::string::npos) << run.out;
  const std::string expected_strategy =
      "\nfewest-fixes 1.0 (strategy)\n"
      "  Fixes the flaw with the fewest fixes first, breaking ties by flaw class and\n"
      "  then by flaw. Fixes are tried cheapest first. A test strategy.\n"
      "  plugin:      ipem-test-good 1.2.0\n"
      "  file:        " +
      absolute_file("good", "test_good") +
      "\n"
      "  options:\n"
      "    order (enum {fewest, most}, default fewest)\n"
      "        Whether the fewest or the most fixes come first.\n";
  EXPECT_NE(run.out.find(expected_strategy), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("  --plugins         " + plugin_folder("good").string() + "\n"),
            std::string::npos)
      << run.out;
  EXPECT_EQ(run.out.rfind("search path:\n  build ", 0), 0u) << run.out;
}

TEST(PluginsCommand, RefusedFilesGoToStderrWithStatusTwo) {
  const CommandRun run = run_plugins(folder_arg("bad") + " " + folder_arg("good"));
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.out.find("count-unexecuted 1.0 (knowledge source)"), std::string::npos);
  EXPECT_NE(run.out.find(", 7 refused\n"), std::string::npos) << run.out;
  for (const std::string& line :
       {absolute_file("bad", "wrong_version") +
            ": built for plugin API version 99, but this ipem implements version 1\n",
        absolute_file("bad", "no_entry") +
            ": does not export the entry point 'ipem_plugin_info' (see IPEM_PLUGIN in "
            "knowledge_sources/plugin_api.h)\n",
        absolute_file("bad", "not-a-plugin") + ": cannot be loaded as a shared library: " +
            absolute_file("bad", "not-a-plugin") + ": invalid ELF header\n",
        absolute_file("bad", "null_name") +
            ": the plugin has no name (PluginInfo::name is null or empty)\n",
        absolute_file("bad", "null_register") +
            ": plugin 'ipem-test-null-register' has no register callback "
            "(PluginInfo::register_plugin is null)\n"})
    EXPECT_NE(run.err.find(line), std::string::npos) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 7);
}

TEST(PluginsCommand, IpemPluginPathComesBeforePluginsOption) {
  const CommandRun run =
      run_plugins(folder_arg("duplicate_b"), plugin_folder("duplicate_a").string());
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.out.find("oldest-first 1.0 (strategy)"), std::string::npos) << run.out;
  EXPECT_EQ(run.out.find("newest-first"), std::string::npos) << run.out;
  EXPECT_EQ(run.err, absolute_file("duplicate_b", "duplicate_second") +
                         ": plugin 'ipem-test-duplicate' is already loaded from " +
                         absolute_file("duplicate_a", "duplicate_first") + "\n");
  EXPECT_NE(run.out.find("  IPEM_PLUGIN_PATH  " + plugin_folder("duplicate_a").string()),
            std::string::npos)
      << run.out;
}

TEST(PluginsCommand, MissingFolderAndBadUsage) {
  const CommandRun missing = run_plugins("--plugins=" + quote(plugin_folder("nowhere").string()));
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(missing.err, plugin_folder("nowhere").string() + ": no such file or directory\n");
  EXPECT_NE(missing.out.find(plugin_folder("nowhere").string() + " (absent)"), std::string::npos);

  const CommandRun no_dir = run_plugins("--plugins");
  EXPECT_EQ(no_dir.status, 2);
  EXPECT_NE(no_dir.err.find("--plugins needs a DIR"), std::string::npos) << no_dir.err;
  const CommandRun unknown = run_plugins("--frobnicate");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.err.find("unknown option '--frobnicate'"), std::string::npos) << unknown.err;

  const CommandRun help = run_plugins("--help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("Usage: ipem plugins [--plugins DIR]..."), std::string::npos);
}

}  // namespace
}  // namespace ipem::knowledge_sources

// `ipem plugins` through the built binary: listing, errors, exit codes.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "tests/support/run_ipem.h"

#include "knowledge_sources/plugin_api.h"
#include "tests/knowledge_sources/test_support.h"

namespace ipem::knowledge_sources {
namespace {

namespace fs = std::filesystem;
using testing::plugin_file;
using testing::plugin_folder;

using test_support::CommandRun;

// Runs `ipem plugins ARGS` with IPEM_PLUGIN_PATH set to `plugin_path`.
CommandRun run_plugins(const std::vector<std::string>& args, const std::string& plugin_path = "") {
  std::vector<std::string> command{"plugins"};
  command.insert(command.end(), args.begin(), args.end());
  return test_support::run_ipem(command, {{"IPEM_PLUGIN_PATH", plugin_path}});
}

std::vector<std::string> folder_args(const char* name) {
  return {"--plugins", plugin_folder(name).string()};
}

std::string absolute_file(const std::string& folder, const std::string& stem) {
  return fs::absolute(plugin_file(folder, stem)).lexically_normal().string();
}

TEST(PluginsCommand, ListsTheGoodPluginFromItsMetadata) {
  const CommandRun run = run_plugins(folder_args("good"));
  EXPECT_EQ(run.exit_code, 0) << run.err;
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
      "  detection:   whole-plan\n"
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

// A source's declarations (KnowledgeSourceInfo::may_report_dead_ends,
// fixes_may_keep_flaw) are listed when it makes any; the good test plugin
// above makes none, and shows no such line.
TEST(PluginsCommand, ListsWhatABuiltInSourceDeclares) {
  const CommandRun run = run_plugins({});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  const std::size_t reduce = run.out.find("\nreduce ");
  ASSERT_NE(reduce, std::string::npos) << run.out;
  const std::size_t declares = run.out.find("  declares:    may report dead ends", reduce);
  EXPECT_LT(declares, run.out.find("\n\n", reduce)) << run.out;
  const std::size_t execute = run.out.find("\nexecute ");
  ASSERT_NE(execute, std::string::npos) << run.out;
  EXPECT_GT(run.out.find("  declares:", execute), run.out.find("\n\n", execute)) << run.out;
}

// linearize's and execute's conflict readings declare their agreement, and
// the listing says so under each; retract-range's does not agree.
TEST(PluginsCommand, ListsTheAgreementsOfOptions) {
  const CommandRun run = run_plugins({});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  for (const char* source : {"\nlinearize ", "\nexecute ", "\nretract-range "}) {
    const std::size_t at = run.out.find(source);
    ASSERT_NE(at, std::string::npos) << run.out;
    const std::size_t end = run.out.find("\n\n", at);
    const std::size_t agrees = run.out.find("Agrees on 'conflict-reading'", at);
    if (std::string(source) == "\nretract-range ")
      EXPECT_GT(agrees, end) << run.out;
    else
      EXPECT_LT(agrees, end) << source << run.out;
  }
}

TEST(PluginsCommand, RefusedFilesGoToStderrWithStatusTwo) {
  const CommandRun run = run_plugins(
      {"--plugins", plugin_folder("bad").string(), "--plugins", plugin_folder("good").string()});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.out.find("count-unexecuted 1.0 (knowledge source)"), std::string::npos);
  EXPECT_NE(run.out.find(", 7 refused\n"), std::string::npos) << run.out;
  for (const std::string& line :
       {absolute_file("bad", "wrong_version") +
            ": built for plugin API version 99, but this ipem implements version " +
            std::to_string(ipem::knowledge_sources::kPluginApiVersion) + "\n",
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
      run_plugins(folder_args("duplicate_b"), plugin_folder("duplicate_a").string());
  EXPECT_EQ(run.exit_code, 2);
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
  const CommandRun missing = run_plugins({"--plugins=" + plugin_folder("nowhere").string()});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.err, plugin_folder("nowhere").string() + ": no such file or directory\n");
  EXPECT_NE(missing.out.find(plugin_folder("nowhere").string() + " (absent)"), std::string::npos);

  const CommandRun no_dir = run_plugins({"--plugins"});
  EXPECT_EQ(no_dir.exit_code, 2);
  EXPECT_NE(no_dir.err.find("--plugins needs a DIR"), std::string::npos) << no_dir.err;
  const CommandRun unknown = run_plugins({"--frobnicate"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("unknown option '--frobnicate'"), std::string::npos) << unknown.err;

  const CommandRun help = run_plugins({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("Usage: ipem plugins [--plugins DIR]..."), std::string::npos);
}

}  // namespace
}  // namespace ipem::knowledge_sources

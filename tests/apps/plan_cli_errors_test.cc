// End-to-end tests of `ipem plan` on bad input (exit 2, a message naming
// the file or the option) and on plugins that fail: a throwing call stops
// the run with exit 2 and a message naming plugin and call, or with
// --on-plugin-failure skip-fix is skipped and the run goes on.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/apps/plan_cli_support.h"

namespace ipem::plan_cli_test {
namespace {

const std::string kUsage =
    "Usage: ipem plan DOMAIN PROBLEM [-o FILE] [--strategy NAME] [options]\n"
    "Run 'ipem plan --help' for more.\n";

std::string blocks_domain() { return example("blocks/domain.pddl"); }
std::string sussman() { return example("blocks/sussman.pddl"); }

// `ipem plan` on the Sussman anomaly with `extra` options.
Result plan_sussman(std::vector<std::string> extra) {
  std::vector<std::string> args{"plan", blocks_domain(), sussman()};
  args.insert(args.end(), extra.begin(), extra.end());
  return ipem(args);
}

// Bad input is refused before any search: exit 2, no plan, no statistics.
void expect_refused(const Result& r) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(statistic(r.err, "status").has_value()) << r.err;
}

TEST(PlanCliErrors, MissingFilesAreNamed) {
  const std::string missing = example("blocks/no-such-file.pddl");
  Result r = ipem({"plan", missing, sussman()});
  expect_refused(r);
  EXPECT_EQ(r.err, missing + ": error: cannot read file: No such file or directory\n");
  r = ipem({"plan", blocks_domain(), missing});
  expect_refused(r);
  EXPECT_EQ(r.err, missing + ": error: cannot read file: No such file or directory\n");
}

TEST(PlanCliErrors, MalformedDomainsAreReportedWithTheirPosition) {
  const std::string undefined = example("errors/undefined_predicate.pddl");
  Result r = ipem({"plan", undefined, sussman()});
  expect_refused(r);
  EXPECT_EQ(r.err, undefined + ":9:19: error: undefined predicate 'onn'\n");

  const std::string paren = example("errors/extra_paren.pddl");
  r = ipem({"plan", paren, sussman()});
  expect_refused(r);
  EXPECT_TRUE(r.err.starts_with(paren + ":6:62: error: unbalanced parentheses")) << r.err;

  const std::string mismatch = example("errors/wrong_domain.pddl");
  r = ipem({"plan", "--strict", blocks_domain(), mismatch});
  expect_refused(r);
  EXPECT_EQ(r.err, mismatch +
                       ":4:12: error: problem is for domain 'logistics', but the domain is "
                       "'blocks' (refused under --strict)\n");
}

TEST(PlanCliErrors, UnknownStrategyListsTheFoundOnes) {
  const Result r = plan_sussman({"--strategy", "annealing"});
  expect_refused(r);
  EXPECT_EQ(r.err, "ipem plan: unknown strategy 'annealing' (found: best-first, ipem)\n");
}

TEST(PlanCliErrors, BadStrategyOptionsNameTheOption) {
  Result r = plan_sussman({"--strategy-option", "colour=red"});
  expect_refused(r);
  EXPECT_TRUE(
      r.err.starts_with("ipem plan: strategy 'best-first' (plugin "
                        "'ipem-strategy-best-first'): unknown option 'colour' (options: "))
      << r.err;
  EXPECT_NE(r.err.find("weight"), std::string::npos) << r.err;  // the options are listed

  r = plan_sussman({"--strategy-option", "weight=heavy"});
  expect_refused(r);
  EXPECT_TRUE(r.err.ends_with("option 'weight': expected a number, got 'heavy'\n")) << r.err;

  r = plan_sussman({"--strategy", "ipem", "--strategy-option", "initial-step-bound=-1"});
  expect_refused(r);
  EXPECT_TRUE(r.err.starts_with("ipem plan: strategy 'ipem' (plugin ")) << r.err;
  EXPECT_NE(r.err.find("'initial-step-bound'"), std::string::npos) << r.err;

  r = plan_sussman({"--strategy-option", "weight"});
  expect_refused(r);
  EXPECT_TRUE(r.err.ends_with("setting 'weight' is not of the form name=value\n")) << r.err;
}

TEST(PlanCliErrors, BadKnowledgeSourceOptionsNameTheSetting) {
  Result r = plan_sussman({"--ks-option", "prune-unreachable=false"});
  expect_refused(r);
  EXPECT_EQ(r.err,
            "ipem plan: knowledge source setting 'prune-unreachable=false' is not of the form "
            "SOURCE.OPTION=VALUE\n");

  r = plan_sussman({"--ks-option", "oracle.depth=3"});
  expect_refused(r);
  EXPECT_EQ(r.err,
            "ipem plan: --ks-option 'oracle.depth=3': unknown knowledge source 'oracle' (found: "
            "excise-range, excise-redundant, excise-timed-out, execute, expand, extend-range, "
            "linearize, reduce, retract-range)\n");

  r = plan_sussman({"--ks-option", "reduce.depth=3"});
  expect_refused(r);
  EXPECT_TRUE(
      r.err.starts_with("ipem plan: knowledge source 'reduce' (plugin 'ipem-reduce'): "
                        "unknown option 'depth' (options: "))
      << r.err;

  r = plan_sussman({"--ks-option", "reduce.prune-unreachable=maybe"});
  expect_refused(r);
  EXPECT_TRUE(r.err.ends_with("option 'prune-unreachable': expected true or false, got 'maybe'\n"))
      << r.err;

  r = plan_sussman({"--knowledge-sources", "reduce,oracle"});
  expect_refused(r);
  EXPECT_EQ(r.err,
            "ipem plan: unknown knowledge source 'oracle' (found: excise-range, excise-redundant, "
            "excise-timed-out, execute, expand, extend-range, linearize, reduce, retract-range)\n");
}

TEST(PlanCliErrors, UsageErrorsShowTheUsage) {
  Result r = plan_sussman({"--bogus"});
  expect_refused(r);
  EXPECT_EQ(r.err, "ipem: plan: unknown option '--bogus'\n" + kUsage);

  r = ipem({"plan"});
  expect_refused(r);
  EXPECT_EQ(r.err, "ipem: plan: expected DOMAIN and PROBLEM, found 0 file arguments\n" + kUsage);
  r = ipem({"plan", blocks_domain()});
  expect_refused(r);
  EXPECT_EQ(r.err, "ipem: plan: expected DOMAIN and PROBLEM, found 1 file argument\n" + kUsage);
  r = ipem({"plan", blocks_domain(), sussman(), sussman()});
  expect_refused(r);
  EXPECT_EQ(r.err, "ipem: plan: expected DOMAIN and PROBLEM, found 3 file arguments\n" + kUsage);

  r = plan_sussman({"--strategy"});
  expect_refused(r);
  EXPECT_EQ(r.err, "ipem: plan: --strategy needs a value\n" + kUsage);

  r = plan_sussman({"--on-plugin-failure", "ignore"});
  expect_refused(r);
  EXPECT_EQ(r.err,
            "ipem: plan: --on-plugin-failure takes 'skip-fix' or 'stop', not 'ignore'\n" + kUsage);
}

TEST(PlanCliErrors, NumbersOutOfRangeAreRefused) {
  const std::string threads = "ipem: plan: --threads needs a whole number from 1 to 2147483647";
  for (const std::string& value : std::vector<std::string>{"0", "-1", "1.5", "1e10", "two"}) {
    const Result r = plan_sussman({"--threads", value});
    expect_refused(r);
    EXPECT_EQ(r.err, threads + ", not '" + value + "'\n" + kUsage);
  }
  for (const std::string& value : std::vector<std::string>{"-1", "2.5", "1e30"}) {
    const Result r = plan_sussman({"--step-limit", value});
    expect_refused(r);
    EXPECT_TRUE(r.err.starts_with("ipem: plan: --step-limit needs a whole number from 0 to "))
        << r.err;
    EXPECT_NE(r.err.find("not '" + value + "'"), std::string::npos) << r.err;
  }
  Result r = plan_sussman({"--time-limit", "-1"});
  expect_refused(r);
  EXPECT_EQ(r.err, "ipem: plan: --time-limit needs a number of at least 0, not '-1'\n" + kUsage);
  r = plan_sussman({"--memory-limit", "1e300"});
  expect_refused(r);
  EXPECT_TRUE(r.err.starts_with("ipem: plan: --memory-limit needs a number from 1 to ")) << r.err;
}

TEST(PlanCliErrors, AnOutputFileThatCannotBeWrittenIsNamed) {
  const std::string file =
      (std::filesystem::path(::testing::TempDir()) / "no-such-folder" / "plan.txt").string();
  ASSERT_FALSE(std::filesystem::exists(std::filesystem::path(file).parent_path()));
  const Result r = plan_sussman({"-o", file});
  expect_refused(r);
  EXPECT_EQ(r.err, "ipem plan: cannot write " + file + "\n");
}

TEST(PlanCliErrors, AFileInAPluginFolderThatIsNotAPluginIsNamed) {
  const std::filesystem::path dir = temp_path("plugins");
  std::filesystem::create_directories(dir);
  const std::string junk = (dir / "junk.so").string();
  std::ofstream(junk) << "not a shared library\n";
  const Result r = plan_sussman({"--plugins", dir.string()});
  expect_refused(r);
  EXPECT_TRUE(r.err.starts_with("ipem plan: a plugin was refused:\n" + junk +
                                ": cannot be loaded as a shared library"))
      << r.err;

  const std::string missing = (dir / "absent").string();
  const Result absent = plan_sussman({"--plugins", missing});
  expect_refused(absent);
  EXPECT_EQ(absent.err,
            "ipem plan: a plugin was refused:\n" + missing + ": no such file or directory\n");
  std::filesystem::remove_all(dir);
}

// ---- failing plugins ----

const std::vector<std::string>& strategies() {
  static const std::vector<std::string> names{"best-first", "ipem"};
  return names;
}

// The Sussman anomaly with reduce, linearize and the knowledge source
// `source` of the test plugin `module`.
Result plan_with(const std::string& module, const std::string& source, const std::string& strategy,
                 std::vector<std::string> extra) {
  std::vector<std::string> args{"--plugins",           module,
                                "--knowledge-sources", "reduce,linearize," + source,
                                "--strategy",          strategy};
  args.insert(args.end(), extra.begin(), extra.end());
  return plan_sussman(args);
}

// `ipem-test-throwing` finds a flaw at every primitive step; with
// throw-in=detect its detect throws as soon as the plan has one.
TEST(PlanCliPluginFailure, AThrowingDetectStopsTheRunAndIsNamed) {
  for (const std::string& strategy : strategies()) {
    SCOPED_TRACE(strategy);
    Result r = plan_with(IPEM_THROWING_PLUGIN, "throwing", strategy,
                         {"--ks-option", "throwing.throw-in=detect"});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.out, "");
    const std::string failure =
        "plugin 'ipem-test-throwing', knowledge source 'throwing', detect: deliberate failure in "
        "detect at s2";
    EXPECT_EQ(statistic(r.err, "status"), "stopped (" + failure + ")");
    EXPECT_TRUE(r.err.ends_with("ipem plan: stopped: " + failure + "\n")) << r.err;

    // An exception that is not a std::exception is caught all the same.
    r = plan_with(
        IPEM_THROWING_PLUGIN, "throwing", strategy,
        {"--ks-option", "throwing.throw-in=detect", "--ks-option", "throwing.exception=other"});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_TRUE(
        r.err.ends_with("ipem plan: stopped: plugin 'ipem-test-throwing', knowledge "
                        "source 'throwing', detect: an exception not derived from "
                        "std::exception\n"))
        << r.err;
  }
}

TEST(PlanCliPluginFailure, SkippingAThrowingDetectPlansAsWithoutIt) {
  for (const std::string& strategy : strategies()) {
    SCOPED_TRACE(strategy);
    const Result plain = plan_sussman({"--strategy", strategy});
    ASSERT_EQ(plain.exit_code, 0) << plain.err;
    // The folder of the module this time, rather than its file.
    const std::string folder = std::filesystem::path(IPEM_THROWING_PLUGIN).parent_path().string();
    const Result r =
        plan_with(folder, "throwing", strategy,
                  {"--ks-option", "throwing.throw-in=detect", "--on-plugin-failure", "skip-fix"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    // Each failed detect loses only the throwing source's flaws, so the
    // search is the plain one.
    EXPECT_EQ(r.out, plain.out);
    const long long skipped = count_statistic(r.err, "plugin failures skipped");
    EXPECT_GT(skipped, 0) << r.err;
    EXPECT_EQ(occurrences(r.err,
                          "ipem: [warning] plugin 'ipem-test-throwing', knowledge source "
                          "'throwing', detect: deliberate failure in detect at s2 "
                          "(skipped)\n"),
              static_cast<std::size_t>(skipped))
        << r.err;
    std::vector<std::string> expected = search_statistics(plain.err);
    std::vector<std::string> got = search_statistics(r.err);
    std::erase(got, "plugin failures skipped: " + std::to_string(skipped));
    EXPECT_EQ(got, expected);
  }
}

// `ipem-test-size-limit` refuses plans of more than max-steps primitive
// steps; its fixes or apply throw instead when told to. The Sussman anomaly
// needs 3 steps.
TEST(PlanCliPluginFailure, AThrowingFixStopsTheRunAndIsNamed) {
  for (const std::string& strategy : strategies()) {
    for (const std::string& call : std::vector<std::string>{"fixes", "apply"}) {
      SCOPED_TRACE(strategy + ", " + call);
      const Result r = plan_with(
          IPEM_SIZE_LIMIT_PLUGIN, "size-limit", strategy,
          {"--ks-option", "size-limit.max-steps=2", "--ks-option", "size-limit.throw-in=" + call});
      EXPECT_EQ(r.exit_code, 2) << r.err;
      EXPECT_EQ(r.out, "");
      EXPECT_TRUE(statistic(r.err, "status").value_or("").starts_with("stopped (")) << r.err;
      const std::vector<std::string> lines = lines_of(r.err);
      ASSERT_FALSE(lines.empty());
      EXPECT_TRUE(lines.back().starts_with(
          "ipem plan: stopped: plugin 'ipem-test-size-limit', knowledge source 'size-limit', " +
          call + " on plan with more than 2 primitive steps ("))
          << r.err;
      EXPECT_TRUE(lines.back().ends_with("): deliberate failure in " + call)) << r.err;
    }
  }
}

// Skipping the failing fix is the same as the fix not applying: the run
// with a throwing size limit finds what the one with a quiet limit finds.
TEST(PlanCliPluginFailure, SkippingAThrowingFixPrunesLikeTheQuietLimit) {
  const Result unlimited = plan_sussman({"--strategy", "ipem"});
  ASSERT_EQ(unlimited.exit_code, 0) << unlimited.err;
  // The paper's regime takes a 4-step plan, so a limit of 3 has work to do.
  ASSERT_EQ(action_count(unlimited.out), 4u) << unlimited.out;

  const std::vector<std::string> limit{"--ks-option", "size-limit.max-steps=3"};
  auto limited = [&](const std::string& throw_in, std::vector<std::string> extra) {
    extra.insert(extra.begin(), limit.begin(), limit.end());
    extra.insert(extra.end(), {"--ks-option", "size-limit.throw-in=" + throw_in});
    return plan_with(IPEM_SIZE_LIMIT_PLUGIN, "size-limit", "ipem", extra);
  };
  const Result quiet = limited("none", {});
  ASSERT_EQ(quiet.exit_code, 0) << quiet.err;
  EXPECT_EQ(action_count(quiet.out), 3u) << quiet.out;
  EXPECT_EQ(statistic(quiet.err, "plan length"), "3");

  for (const std::string& call : std::vector<std::string>{"fixes", "apply"}) {
    SCOPED_TRACE(call);
    const std::string file = temp_path("skipped.txt");
    const Result r = limited(call, {"--on-plugin-failure", "skip-fix", "-o", file});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(test_support::read_whole_file(file), quiet.out);
    const long long skipped = count_statistic(r.err, "plugin failures skipped");
    EXPECT_GT(skipped, 0) << r.err;
    EXPECT_EQ(occurrences(r.err, "ipem: [warning] plugin 'ipem-test-size-limit'"),
              static_cast<std::size_t>(skipped))
        << r.err;
    std::vector<std::string> got = search_statistics(r.err);
    std::erase(got, "plugin failures skipped: " + std::to_string(skipped));
    EXPECT_EQ(got, search_statistics(quiet.err));

    const Result valid = ipem({"validate", blocks_domain(), sussman(), file});
    EXPECT_EQ(valid.exit_code, 0) << valid.out << valid.err;
    EXPECT_EQ(valid.out, "valid\n");
    std::filesystem::remove(file);
  }
}

// With a limit below every plan, skipping leaves nothing to find: a clean
// "no solution", exit 1, not a crash.
TEST(PlanCliPluginFailure, SkippingEveryPlanEndsWithNoSolution) {
  const std::vector<std::string> limit{"--ks-option", "size-limit.max-steps=2"};
  std::vector<std::string> quiet_args = limit;
  quiet_args.insert(quiet_args.end(), {"--ks-option", "size-limit.throw-in=none"});
  const Result quiet = plan_with(IPEM_SIZE_LIMIT_PLUGIN, "size-limit", "best-first", quiet_args);
  EXPECT_EQ(quiet.exit_code, 1) << quiet.err;

  std::vector<std::string> args = limit;
  args.insert(args.end(),
              {"--ks-option", "size-limit.throw-in=apply", "--on-plugin-failure", "skip-fix"});
  const Result r = plan_with(IPEM_SIZE_LIMIT_PLUGIN, "size-limit", "best-first", args);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_TRUE(statistic(r.err, "status").value_or("").starts_with("no solution (")) << r.err;
  const long long skipped = count_statistic(r.err, "plugin failures skipped");
  EXPECT_GT(skipped, 0) << r.err;
  std::vector<std::string> got = search_statistics(r.err);
  std::erase(got, "plugin failures skipped: " + std::to_string(skipped));
  EXPECT_EQ(got, search_statistics(quiet.err));
}

}  // namespace
}  // namespace ipem::plan_cli_test

// Runs the built `ipem` binary and checks exit codes, stdout and stderr.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/support/run_ipem.h"

namespace {

namespace fs = std::filesystem;

using Result = ipem::test_support::CommandRun;

Result ipem(const std::vector<std::string>& args) { return ipem::test_support::run_ipem(args); }

std::string example(const std::string& relative) {
  return (fs::path(IPEM_SOURCE_DIR) / "examples" / "domains" / relative).string();
}

TEST(Cli, CheckPrintsTheSummary) {
  const std::string domain = example("blocks/domain.pddl");
  const std::string problem = example("blocks/sussman.pddl");
  const Result r = ipem({"check", domain, problem});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "domain: blocks (" + domain + ")\n" + "problem: sussman (" + problem + ")\n" +
                       "requirements: :strips :typing :negative-preconditions :equality\n"
                       "types: 3  constants: 0  objects: 6  predicates: 2  actions: 1\n"
                       "tasks: 0  methods: 0  init facts: 6  goals: 2  initial tasks: 0  "
                       "ivar actions: 0\n"
                       "ok\n");
  EXPECT_EQ(r.err, "");
}

TEST(Cli, CheckCountsHierarchyAndIvars) {
  const Result r = ipem({"check", example("dinner/domain.hddl"), example("dinner/sandy.hddl")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("types: 4  constants: 4  objects: 4  predicates: 8  actions: 7\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("tasks: 2  methods: 4  init facts: 5  goals: 1  initial tasks: 1  "
                       "ivar actions: 1\nok\n"),
            std::string::npos)
      << r.out;
}

TEST(Cli, EveryGoodExampleChecks) {
  for (const auto& [domain, problem] : std::vector<std::pair<std::string, std::string>>{
           {"blocks/domain.pddl", "blocks/figure1.pddl"},
           {"blocks/domain.pddl", "blocks/figure1-baby.pddl"},
           {"blocks/domain.pddl", "blocks/sussman.pddl"},
           {"dinner/domain.hddl", "dinner/sandy.hddl"},
           {"transport/domain.hddl", "transport/two-packages.hddl"}}) {
    const Result r = ipem({"check", example(domain), example(problem)});
    EXPECT_EQ(r.exit_code, 0) << problem << ": " << r.err;
    EXPECT_TRUE(r.out.ends_with("\nok\n")) << r.out;
  }
}

TEST(Cli, CheckOfADomainAlone) {
  const std::string domain = example("transport/domain.hddl");
  const Result r = ipem({"check", domain});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "domain: transport (" + domain +
                       ")\n"
                       "requirements: :typing :hierarchy :negative-preconditions :equality\n"
                       "types: 4  constants: 0  predicates: 4  actions: 3\n"
                       "tasks: 2  methods: 4  ivar actions: 0\n"
                       "ok\n");
}

TEST(Cli, InputErrorsGoToStderrWithExitCode2) {
  const std::string domain = example("errors/undefined_predicate.pddl");
  Result r = ipem({"check", domain, example("blocks/sussman.pddl")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, domain + ":9:19: error: undefined predicate 'onn'\n");

  const std::string problem = example("errors/wrong_domain.pddl");
  r = ipem({"check", "--strict", example("blocks/domain.pddl"), problem});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, problem +
                       ":4:12: error: problem is for domain 'logistics', but the domain is "
                       "'blocks' (refused under --strict)\n");
}

// Every competition tool reads a problem that names another domain, and so
// does ipem, saying so once; --allow-domain-mismatch, once needed for
// that, is still accepted.
TEST(Cli, ADomainMismatchIsAWarning) {
  const std::string problem = example("errors/wrong_domain.pddl");
  for (const auto& extra : std::vector<std::vector<std::string>>{{}, {"--allow-domain-mismatch"}}) {
    std::vector<std::string> args{"check", example("blocks/domain.pddl"), problem};
    args.insert(args.end(), extra.begin(), extra.end());
    const Result r = ipem(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, problem +
                         ":4:12: warning: problem is for domain 'logistics', but the domain is "
                         "'blocks' (read anyway; --strict refuses it)\n");
    EXPECT_TRUE(r.out.ends_with("\nok\n"));
  }
  const Result both = ipem(
      {"check", "--strict", "--allow-domain-mismatch", example("blocks/domain.pddl"), problem});
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_TRUE(
      both.err.starts_with("ipem: check: --strict and --allow-domain-mismatch contradict "
                           "each other\n"))
      << both.err;
}

// The refusals that come with the lenient readings: a '?' naming no
// variable, a cycle closed by a second parent.
TEST(Cli, LenientReadingsStillRefuseWhatTheyCannotRead) {
  const std::string question = example("errors/lone_question_mark.pddl");
  Result r = ipem({"check", question});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, question + ":7:25: error: expected a variable name after '?'\n");
  const std::string cycle = example("errors/cyclic_supertypes.pddl");
  r = ipem({"check", cycle});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, cycle + ":6:11: error: cyclic type hierarchy: vehicle - van - vehicle\n");
}

TEST(Cli, MissingFileIsReportedWithoutPosition) {
  const std::string missing = example("missing.pddl");
  const Result r = ipem({"check", missing, missing});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, missing + ": error: cannot read file: No such file or directory\n");
}

TEST(Cli, WrongUsageExitsWith2AndShowsUsage) {
  Result r = ipem({});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("ipem: no command given\nUsage: ipem [--log-level LEVEL] COMMAND"),
            std::string::npos)
      << r.err;

  r = ipem({"frobnicate"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("ipem: unknown command 'frobnicate'\nUsage:"), std::string::npos) << r.err;

  r = ipem({"check"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err,
            "ipem: check: expected DOMAIN and PROBLEM, found 0 file arguments\n"
            "Usage: ipem check DOMAIN [PROBLEM] [--strict]\n"
            "Run 'ipem check --help' for more.\n");

  r = ipem({"check", "--bogus", "a", "b"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("ipem: check: unknown option '--bogus'"), std::string::npos) << r.err;

  r = ipem({"--log-level", "loud", "check"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("ipem: --log-level takes trace, debug, info, warn, error, critical or off, "
                       "not 'loud'"),
            std::string::npos)
      << r.err;
}

// True when `help` has a line "  NAME   SUMMARY..." (the padding depends on
// the longest command name).
bool lists_command(const std::string& help, const std::string& name, const std::string& summary) {
  std::istringstream lines(help);
  for (std::string line; std::getline(lines, line);) {
    if (!line.starts_with("  " + name + " ")) continue;
    const auto text = line.find_first_not_of(' ', 2 + name.size());
    if (text != std::string::npos && line.compare(text, summary.size(), summary) == 0) return true;
  }
  return false;
}

TEST(Cli, HelpListsTheCommandsFromTheTable) {
  for (const auto& args : std::vector<std::vector<std::string>>{{"--help"}, {"help"}, {"-h"}}) {
    const Result r = ipem(args);
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_TRUE(lists_command(r.out, "check", "Read and type-check a domain and a problem"))
        << r.out;
    EXPECT_TRUE(lists_command(r.out, "help", "List the commands")) << r.out;
    EXPECT_NE(r.out.find("--log-level LEVEL"), std::string::npos);
  }
  for (const auto& args :
       std::vector<std::vector<std::string>>{{"check", "--help"}, {"help", "check"}}) {
    const Result r = ipem(args);
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_TRUE(r.out.starts_with("Usage: ipem check DOMAIN [PROBLEM] [--strict]\n")) << r.out;
    EXPECT_NE(r.out.find("--strict                 refuse"), std::string::npos);
    EXPECT_NE(r.out.find("--allow-domain-mismatch  the default"), std::string::npos);
  }
  const Result r = ipem({"help", "nothing"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("ipem: help: unknown command 'nothing'"), std::string::npos) << r.err;
}

TEST(Cli, LogLevelSendsLogsToStderr) {
  const std::string domain = example("blocks/domain.pddl");
  Result r = ipem({"--log-level", "debug", "check", domain, example("blocks/sussman.pddl")});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.err.find("ipem: [debug] reading domain " + domain), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("[debug]"), std::string::npos);
  r = ipem({"check", domain, example("blocks/sussman.pddl"), "--log-level=info"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.err, "");  // nothing is logged at info by check
}

TEST(Cli, PrintsTheVersion) {
  const Result r = ipem({"--version"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(r.out.starts_with("ipem ")) << r.out;
}

}  // namespace

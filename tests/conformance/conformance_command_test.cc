// `ipem conformance` end to end: exit status 0, 1 or 2, and the report.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/support/run_ipem.h"

namespace ipem::conformance {
namespace {

using test_support::run_ipem;

std::string builtin(const std::string& name) {
  return (std::filesystem::path(IPEM_BUILD_PLUGIN_DIR) / (name + ".so")).string();
}

std::string example(const std::string& relative) {
  return (std::filesystem::path(IPEM_SOURCE_DIR) / "examples" / "domains" / relative).string();
}

TEST(ConformanceCommand, PassingPluginExitsZero) {
  const auto run = run_ipem({"conformance", builtin("excise_timed_out")});
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("PASS  detect-const"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("flaw classes covered: "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("timed-out-action"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("result: PASS"), std::string::npos) << run.out;
}

TEST(ConformanceCommand, UserDomainAndStrategy) {
  const auto run = run_ipem(
      {"conformance", "--no-project-domains", "--domain", example("blocks/domain.pddl"),
       "--problem", example("blocks/sussman.pddl"), "--threads", "1,3", builtin("ipem_strategy")});
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("from blocks/sussman.pddl\n"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("PASS  prefer-strict-weak-order"), std::string::npos) << run.out;
}

TEST(ConformanceCommand, FailingCheckExitsOne) {
  const auto run =
      run_ipem({"conformance", "--detect-budget", "100", "--run-time", "100", "--run-cycles", "500",
                "--no-project-domains", "--domain", example("blocks/domain.pddl"), "--problem",
                example("blocks/sussman.pddl"), IPEM_BROKEN_PLUGIN});
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.out.find("FAIL  detect-const"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("result: FAIL"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("FAIL  run-deterministic"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("within 500 cycles or 100 ms each"), std::string::npos) << run.out;
}

TEST(ConformanceCommand, BadRunBudgetExitsTwo) {
  for (const char* option : {"--run-cycles", "--run-time"})
    for (const char* value : {"0", "-5", "ten", "3x"}) {
      const auto run = run_ipem({"conformance", option, value, builtin("reduce")});
      EXPECT_EQ(run.exit_code, 2) << option << " " << value;
      EXPECT_NE(
          run.err.find(std::string(option) + " wants a positive integer, not '" + value + "'"),
          std::string::npos)
          << run.err;
    }
  const auto run = run_ipem({"conformance", builtin("reduce"), "--run-time"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--run-time needs a value"), std::string::npos) << run.err;
}

TEST(ConformanceCommand, BadInputExitsTwo) {
  auto run = run_ipem({"conformance", "/no/such/plugin.so"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("/no/such/plugin.so: no such file"), std::string::npos) << run.err;

  run = run_ipem({"conformance", IPEM_NOT_A_PLUGIN});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("not-a-plugin.so: cannot be loaded as a shared library"),
            std::string::npos)
      << run.err;

  run = run_ipem({"conformance"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("no PLUGIN_FILE given"), std::string::npos) << run.err;

  run = run_ipem({"conformance", "--domain", example("blocks/domain.pddl"), builtin("reduce")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--problem"), std::string::npos) << run.err;

  run = run_ipem({"conformance", "--domain", example("blocks/domain.pddl"), "--problem",
                  example("errors/empty.pddl"), builtin("reduce")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("empty.pddl"), std::string::npos) << run.err;
}

TEST(ConformanceCommand, HelpComesFromTheCommand) {
  const auto run = run_ipem({"conformance", "--help"});
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_NE(run.out.find("Usage: ipem conformance"), std::string::npos) << run.out;
  const auto overview = run_ipem({"--help"});
  EXPECT_NE(overview.out.find("conformance"), std::string::npos) << overview.out;
}

}  // namespace
}  // namespace ipem::conformance

// The examples built with the project run as their comments say.

#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "tests/support/run_ipem.h"

namespace ipem::examples_test {
namespace {

using test_support::run_program;

std::size_t position(const std::string& text, const std::string& what) {
  const std::size_t at = text.find(what);
  EXPECT_NE(at, std::string::npos) << "no '" << what << "' in:\n" << text;
  return at;
}

// examples/effectors/toy_arm.cc: a user's effector over a stand-in robot
// SDK. Its first move of block a slips; the executive sees the failure,
// times the step out, excises it and still reaches the goals.
TEST(ToyArmExample, AFailedMoveIsExcisedAndThePlanStillSucceeds) {
  const test_support::CommandRun run = run_program(IPEM_TOY_ARM, {});
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  const std::size_t failed = position(run.out, "the gripper opened too early");
  const std::size_t timed_out = position(run.out, "timed out: it failed");
  const std::size_t excised = run.out.find("-> excise", timed_out);
  EXPECT_NE(excised, std::string::npos) << run.out;
  const std::size_t done = position(run.out, "done: goals achieved");
  EXPECT_LT(failed, timed_out);
  EXPECT_LT(timed_out, excised);
  EXPECT_LT(excised, done);
}

TEST(ToyArmExample, AProblemOutsideItsDomainIsRefusedWithExit2) {
  const test_support::CommandRun run = run_program(
      IPEM_TOY_ARM, {std::string(IPEM_SOURCE_DIR) + "/examples/domains/dinner/domain.hddl",
                     std::string(IPEM_SOURCE_DIR) + "/examples/domains/dinner/sandy.hddl"});
  EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
  EXPECT_NE(run.err.find("ipem-example-toy-arm: "), std::string::npos) << run.err;
}

TEST(ToyArmExample, AMissingFileIsNamed) {
  const test_support::CommandRun run =
      run_program(IPEM_TOY_ARM, {"/no/such/domain.pddl", "/no/such/problem.pddl"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("/no/such/domain.pddl"), std::string::npos) << run.err;
}

// examples/plugins/bind-variable, the worked example of
// docs/writing-a-plugin.md: a step whose parameter only its effects mention
// is never executable until the plugin binds it.
const std::string kPaint = std::string(IPEM_SOURCE_DIR) + "/examples/plugins/bind-variable/";

TEST(BindVariableExample, WithoutItTheRunCannotExecuteTheStep) {
  const test_support::CommandRun run = test_support::run_ipem({"run", kPaint + "box.scenario"});
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.err.find("its actions can never be executed"), std::string::npos) << run.err;
}

TEST(BindVariableExample, WithItTheBoxIsPainted) {
  const test_support::CommandRun run = test_support::run_ipem(
      {"run", kPaint + "box.scenario", "--plugins", IPEM_BIND_VARIABLE_PLUGIN});
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  const std::size_t bound = position(run.out, "unbound-variable unbound variable: argument 2");
  const std::size_t started = position(run.out, "(paint box red)");
  EXPECT_LT(bound, started);
  position(run.out, "goals achieved");

  const test_support::CommandRun plan = test_support::run_ipem(
      {"plan", kPaint + "paint.pddl", kPaint + "box.pddl", "--plugins", IPEM_BIND_VARIABLE_PLUGIN});
  EXPECT_EQ(plan.exit_code, 0) << plan.err;
  EXPECT_TRUE(plan.out.starts_with("(paint box red)\n")) << plan.out;
}

TEST(BindVariableExample, PassesTheConformanceKitOnItsOwnDomain) {
  const test_support::CommandRun run =
      test_support::run_ipem({"conformance", "--domain", kPaint + "paint.pddl", "--problem",
                              kPaint + "box.pddl", IPEM_BIND_VARIABLE_PLUGIN});
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  position(run.out, "knowledge source 'bind-variable'");
  position(run.out, "result: PASS");
  // The samples hold unbound variables, so the checks saw flaws and fixes.
  EXPECT_EQ(run.out.find("detect-const: 0 flaws"), std::string::npos) << run.out;
}

// examples/templates/strategy, also built in the tree: loaded with --plugins,
// it plans PDDL and HDDL tasks, and the plans validate. The HTN task is the
// one it once called unsolvable, before reduce stopped reporting open
// preconditions that a compound step may still produce (reduce.h).
TEST(FewestFixesFirstTemplate, PlansPddlAndHtnTasksWithValidPlans) {
  const std::string domains = std::string(IPEM_SOURCE_DIR) + "/examples/domains/";
  for (const auto& [domain, problem] :
       {std::pair<std::string, std::string>{"blocks/domain.pddl", "blocks/sussman.pddl"},
        {"figure1/domain.pddl", "figure1/problem.pddl"},
        {"transport/domain.hddl", "transport/two-packages.hddl"}}) {
    SCOPED_TRACE(problem);
    const std::string file = ::testing::TempDir() + "/fewest-fixes-first-plan.txt";
    const test_support::CommandRun planned = test_support::run_ipem(
        {"plan", domains + domain, domains + problem, "-o", file, "--plugins",
         IPEM_FEWEST_FIXES_FIRST_PLUGIN, "--strategy", "fewest-fixes-first", "--time-limit", "60"});
    ASSERT_EQ(planned.exit_code, 0) << planned.err;
    position(planned.err, "strategy: fewest-fixes-first");
    const test_support::CommandRun valid =
        test_support::run_ipem({"validate", domains + domain, domains + problem, file});
    EXPECT_EQ(valid.exit_code, 0) << valid.out << valid.err;
    EXPECT_EQ(valid.out, "valid\n");
  }
}

}  // namespace
}  // namespace ipem::examples_test

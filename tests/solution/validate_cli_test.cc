// `ipem validate` end to end: runs the built binary and checks exit codes,
// stdout and stderr.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/support/run_ipem.h"

#include "tests/solution/solution_test_support.h"

namespace ipem::solution {
namespace {

using namespace testing;

using test_support::CommandRun;

CommandRun ipem(const std::vector<std::string>& args) { return test_support::run_ipem(args); }

const std::string kBlocks = domain_file("blocks/domain.pddl");
const std::string kSussman = domain_file("blocks/sussman.pddl");

TEST(ValidateCommand, ValidPlanExitsZero) {
  const CommandRun r = ipem({"validate", kBlocks, kSussman, plan_file("blocks/sussman.plan")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "valid\n");
  EXPECT_EQ(r.err, "");
  const CommandRun htn =
      ipem({"validate", domain_file("transport/domain.hddl"),
            domain_file("transport/two-packages.hddl"), plan_file("transport/two-packages.plan")});
  EXPECT_EQ(htn.exit_code, 0) << htn.err;
  EXPECT_EQ(htn.out, "valid\n");
}

TEST(ValidateCommand, InvalidPlanExitsOneWithTheViolation) {
  const CommandRun r =
      ipem({"validate", kBlocks, kSussman, plan_file("blocks/sussman-clobbered.plan")});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.out,
            "plan is not valid: step 2 (move c a t3): precondition (clear c) does not hold\n");
  EXPECT_EQ(r.err, "");
}

TEST(ValidateCommand, MalformedPlanExitsTwoNamingThePosition) {
  const std::string plan = plan_file("errors/unknown_object.plan");
  const CommandRun r = ipem({"validate", kBlocks, kSussman, plan});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, plan + ":2:11: error: unknown object 'z'\n");
  const CommandRun missing = ipem({"validate", kBlocks, kSussman, "/nonexistent.plan"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.err, "/nonexistent.plan: error: cannot read file: No such file or directory\n");
}

TEST(ValidateCommand, VerbosePrintsTheStateChanges) {
  const CommandRun r =
      ipem({"validate", "--verbose", kBlocks, kSussman, plan_file("blocks/sussman.plan")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out,
            "initial state: 6 facts\n"
            "step 1 (move c a t3)\n  - (on c a)\n  - (clear t3)\n  + (on c t3)\n  + (clear a)\n"
            "step 2 (move b t2 c)\n  - (on b t2)\n  - (clear c)\n  + (on b c)\n  + (clear t2)\n"
            "step 3 (move a t1 b)\n  - (on a t1)\n  - (clear b)\n  + (on a b)\n  + (clear t1)\n"
            "valid\n");
}

TEST(ValidateCommand, DomainMismatchIsAWarningUnlessStrict) {
  std::string problem = test_support::read_whole_file(kSussman);
  problem.replace(problem.find("(:domain blocks)"), 16, "(:domain blocks-2)");
  const std::filesystem::path renamed =
      std::filesystem::path(::testing::TempDir()) / "ipem_validate_renamed_domain.pddl";
  std::ofstream(renamed) << problem;
  const std::string plan = plan_file("blocks/sussman.plan");
  const CommandRun strict = ipem({"validate", "--strict", kBlocks, renamed.string(), plan});
  EXPECT_EQ(strict.exit_code, 2);
  EXPECT_EQ(strict.out, "");
  EXPECT_EQ(strict.err, renamed.string() +
                            ":4:12: error: problem is for domain 'blocks-2', but the domain is "
                            "'blocks' (refused under --strict)\n");
  for (const char* option : {"--allow-domain-mismatch", "--verbose"}) {
    const CommandRun lenient = ipem({"validate", option, kBlocks, renamed.string(), plan});
    EXPECT_EQ(lenient.exit_code, 0) << lenient.err;
    EXPECT_TRUE(lenient.out.ends_with("valid\n")) << lenient.out;
    EXPECT_EQ(lenient.err, renamed.string() +
                               ":4:12: warning: problem is for domain 'blocks-2', but the domain "
                               "is 'blocks' (read anyway; --strict refuses it)\n");
  }
}

// What the IPC 2020 verifier would reject in a valid plan is a warning on
// stderr; --case-sensitive refuses a name not spelled as declared.
TEST(ValidateCommand, WarnsOfWhatTheIpcVerifierRejects) {
  const std::string domain = domain_file("courier/domain.hddl");
  const std::string problem = domain_file("courier/ordered.hddl");
  const CommandRun good = ipem(
      {"validate", "--case-sensitive", domain, problem, plan_file("courier/three-parcels.plan")});
  EXPECT_EQ(good.exit_code, 0) << good.err;
  EXPECT_EQ(good.out, "valid\n");
  EXPECT_EQ(good.err, "");

  const std::string as_written = plan_file("courier/three-parcels-as-written.plan");
  const CommandRun order = ipem({"validate", domain, problem, as_written});
  EXPECT_EQ(order.exit_code, 0) << order.err;
  EXPECT_EQ(order.out, "valid\n");
  EXPECT_EQ(order.err,
            as_written +
                ": warning: the root line lists the initial tasks in an order that the initial "
                "task network does not allow, which the IPC 2020 verifier rejects (task 13 "
                "(Deliver ParcelB Market) is written before task 12 (Deliver ParcelC Depot), but "
                "the initial task network orders (< task2 task1))\n");

  const std::string lower = plan_file("courier/three-parcels-lower-case.plan");
  const CommandRun spelled = ipem({"validate", domain, problem, lower});
  EXPECT_EQ(spelled.exit_code, 0) << spelled.err;
  EXPECT_EQ(spelled.out, "valid\n");
  const std::string tail =
      ": the IPC 2020 HTN verifier, which compares names as written, rejects it\n";
  EXPECT_EQ(spelled.err, lower + ":5:3: warning: action 'drive' is declared as 'Drive'" + tail +
                             lower + ":5:9: warning: object 'van1' is declared as 'Van1'" + tail +
                             lower + ":19:24: warning: method 'M-drive' is declared as 'M-Drive'" +
                             tail);
  const CommandRun refused = ipem({"validate", "--case-sensitive", domain, problem, lower});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_EQ(refused.out, "");
  EXPECT_EQ(refused.err, lower +
                             ":5:3: error: action 'drive' is declared as 'Drive' (names are "
                             "compared as written)\n");
}

TEST(ValidateCommand, UsageErrors) {
  const CommandRun few = ipem({"validate", kBlocks, kSussman});
  EXPECT_EQ(few.exit_code, 2);
  EXPECT_EQ(few.out, "");
  EXPECT_NE(few.err.find("ipem: validate: expected DOMAIN, PROBLEM and PLAN, found 2 file "
                         "arguments\nUsage: ipem validate DOMAIN PROBLEM PLAN"),
            std::string::npos)
      << few.err;
  const CommandRun option = ipem({"validate", "--fast", kBlocks, kSussman, "p.plan"});
  EXPECT_EQ(option.exit_code, 2);
  EXPECT_NE(option.err.find("unknown option '--fast'"), std::string::npos) << option.err;
}

TEST(ValidateCommand, IsListedWithItsHelp) {
  const CommandRun list = ipem({"--help"});
  EXPECT_NE(list.out.find("  validate "), std::string::npos) << list.out;
  const CommandRun help = ipem({"validate", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--strict"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("--case-sensitive"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("--allow-domain-mismatch"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("--verbose"), std::string::npos) << help.out;
}

}  // namespace
}  // namespace ipem::solution

// Each broken component of the test plugin fails the check it breaks, with
// a message that says why.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <sstream>
#include <string>

#include "tests/conformance/conformance_test_support.h"

namespace ipem::conformance {
namespace {

const Report& broken_report() {
  static const Report report = [] {
    // One small task and few flaws per plan keep this quick under
    // sanitizers: every broken component fails on its first plans anyway.
    Options options;
    options.project_tasks = false;
    const std::filesystem::path blocks =
        std::filesystem::path(IPEM_SOURCE_DIR) / "examples" / "domains" / "blocks";
    options.tasks.push_back({blocks / "domain.pddl", blocks / "sussman.pddl"});
    options.max_flaws_per_sample = 4;
    options.detect_budget = std::chrono::milliseconds(100);  // slow-detect sleeps 300 ms
    return Kit(options).check(IPEM_BROKEN_PLUGIN);
  }();
  return report;
}

struct Expected {
  const char* component;
  const char* check;
  const char* reason;  // a part of the first failure's text
};

class BrokenCheck : public ::testing::TestWithParam<Expected> {};

TEST_P(BrokenCheck, FailsWithItsReason) {
  const Expected& expected = GetParam();
  const ComponentReport* component = broken_report().find(expected.component);
  ASSERT_NE(component, nullptr) << expected.component;
  const CheckResult* check = component->find(expected.check);
  ASSERT_NE(check, nullptr) << expected.check;
  EXPECT_FALSE(check->passed);
  ASSERT_FALSE(check->failures.empty());
  EXPECT_NE(check->failures.front().find(expected.reason), std::string::npos)
      << check->failures.front();
  EXPECT_NE(check->failures.front().find("on '"), std::string::npos)
      << "names the sample: " << check->failures.front();
}

INSTANTIATE_TEST_SUITE_P(
    Conformance, BrokenCheck,
    ::testing::Values(
        Expected{"mutating-detect", "detect-const", "detect changed the plan"},
        Expected{"nondeterministic", "detect-deterministic", "two detect calls"},
        Expected{"nondeterministic", "detect-threads", "flaws"},
        Expected{"no-fix", "flaws-have-fixes", "has no fix"},
        Expected{"ill-formed-fix", "fixes-keep-well-formed", "leaves the plan ill-formed"},
        Expected{"keeps-flaw", "fixes-remove-flaw", "leaves that flaw in the plan"},
        Expected{"not-undoable", "undo-restores-plan", "cannot be undone"},
        Expected{"throwing", "no-exceptions", "knowledge source 'throwing'"},
        Expected{"not-strict-weak", "prefer-strict-weak-order", "not irreflexive"},
        Expected{"unknown-class-throws", "unknown-flaw-classes", "conformance-unknown-class"}));

TEST(BrokenPlugin, ThrowingNamesEachCall) {
  const CheckResult* check = broken_report().find("throwing")->find("no-exceptions");
  ASSERT_NE(check, nullptr);
  std::string all;
  for (const std::string& failure : check->failures) all += failure + "\n";
  EXPECT_NE(all.find(", detect: detect fails"), std::string::npos) << all;
  EXPECT_NE(all.find(", fixes on broken flaw at"), std::string::npos) << all;
  EXPECT_NE(all.find(", apply on broken flaw at"), std::string::npos) << all;
}

TEST(BrokenPlugin, SlowDetectIsOverBudget) {
  const CheckResult* check = broken_report().find("slow-detect")->find("detect-budget");
  ASSERT_NE(check, nullptr);
  EXPECT_FALSE(check->passed);
  ASSERT_FALSE(check->failures.empty());
  EXPECT_NE(check->failures.front().find("over the budget of 100 ms"), std::string::npos)
      << check->failures.front();
}

// A component that breaks one check passes the others it does not touch.
TEST(BrokenPlugin, OtherChecksStillPass) {
  const ComponentReport* no_fix = broken_report().find("no-fix");
  ASSERT_NE(no_fix, nullptr);
  for (const char* name :
       {"metadata", "detect-const", "detect-deterministic", "detect-threads", "no-exceptions"})
    EXPECT_TRUE(no_fix->find(name)->passed) << name;
  const ComponentReport* keeps = broken_report().find("keeps-flaw");
  EXPECT_TRUE(keeps->find("fixes-keep-well-formed")->passed);
  EXPECT_TRUE(keeps->find("undo-restores-plan")->passed);
}

TEST(BrokenPlugin, ReportPrintsFailures) {
  std::ostringstream out;
  broken_report().print(out);
  EXPECT_NE(out.str().find("FAIL  detect-const"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("result: FAIL"), std::string::npos);
  EXPECT_FALSE(broken_report().passed());
}

}  // namespace
}  // namespace ipem::conformance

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
    options.run_time = std::chrono::milliseconds(250);       // ignores-deadline sleeps 1 s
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
        Expected{"missing-trigger", "triggers-complete",
                 "a RangeRemoved event, not in its triggers, changed its flaws"},
        Expected{"ignores-range", "detect-threads",
                 "and one call over all steps gave different flaws"},
        Expected{"wrong-anchors", "anchors-complete", "affected_anchors for the events since"},
        Expected{"not-strict-weak", "prefer-strict-weak-order", "not irreflexive"},
        Expected{"unknown-class-throws", "unknown-flaw-classes", "conformance-unknown-class"},
        Expected{"option-keeps-flaw", "fixes-remove-flaw", "with cost=0, on '"},
        Expected{"impossible-settings", "plans-tasks",
                 "knowledge_source_settings cannot be applied to the built-in sources: "
                 "knowledge source 'reduce'"},
        Expected{"ignores-deadline", "plans-tasks",
                 "over its budget of 250 ms: a call ignores the deadline begin_run gives"},
        Expected{"run-counter", "run-deterministic",
                 "a second run with 1 thread decided otherwise than the first"}));

TEST(BrokenPlugin, FactoryRefusingALegalValueFailsOptionsAccepted) {
  const ComponentReport* component = broken_report().find("option-refused");
  ASSERT_NE(component, nullptr);
  const CheckResult* check = component->find("options-accepted");
  ASSERT_NE(check, nullptr);
  EXPECT_FALSE(check->passed);
  ASSERT_EQ(check->failures.size(), 1u);
  EXPECT_NE(check->failures.front().find("the factory fails with strict=true, a legal value: "),
            std::string::npos)
      << check->failures.front();
  EXPECT_NE(check->failures.front().find("refuses strict=true, a value it declares legal"),
            std::string::npos)
      << check->failures.front();
  EXPECT_NE(check->detail.find("1 other setting, one option at a time, 1 refused"),
            std::string::npos)
      << check->detail;
  // With its defaults it is conformant.
  for (const CheckResult& other : component->checks)
    if (other.name != "options-accepted") {
      EXPECT_TRUE(other.passed) << other.name;
    }
}

// Only the setting that misbehaves fails, and the report says how many
// settings were tried.
TEST(BrokenPlugin, OptionVariantFailuresNameTheSetting) {
  const ComponentReport* component = broken_report().find("option-keeps-flaw");
  ASSERT_NE(component, nullptr);
  const CheckResult* removes = component->find("fixes-remove-flaw");
  ASSERT_NE(removes, nullptr);
  for (const std::string& failure : removes->failures)
    EXPECT_EQ(failure.rfind("with cost=0, ", 0), 0u) << failure;
  EXPECT_NE(removes->detail.find("with 2 other option settings"), std::string::npos)
      << removes->detail;
  const CheckResult* accepted = component->find("options-accepted");
  ASSERT_NE(accepted, nullptr);
  EXPECT_TRUE(accepted->passed);
  EXPECT_NE(accepted->detail.find("cost=0, cost=10"), std::string::npos) << accepted->detail;
  for (const char* name :
       {"metadata", "detect-const", "detect-deterministic", "detect-threads", "flaws-have-fixes",
        "fixes-keep-well-formed", "undo-restores-plan", "no-exceptions"})
    EXPECT_TRUE(component->find(name)->passed) << name;
}

// A strategy nondeterministic only across runs passes the checks of single
// calls, and plans: its plans are valid.
TEST(BrokenPlugin, RunCounterFailsOnlyAcrossRuns) {
  const ComponentReport* component = broken_report().find("run-counter");
  ASSERT_NE(component, nullptr);
  for (const char* name :
       {"metadata", "prefer-strict-weak-order", "deterministic", "no-exceptions", "plans-tasks"})
    EXPECT_TRUE(component->find(name)->passed) << name;
  EXPECT_NE(component->find("plans-tasks")->detail.find("blocks/sussman.pddl solved"),
            std::string::npos)
      << component->find("plans-tasks")->detail;
  const CheckResult* same = component->find("run-deterministic");
  ASSERT_NE(same, nullptr);
  EXPECT_NE(same->failures.front().find("decision "), std::string::npos) << same->failures.front();
}

// A source missing one trigger fails only that check, and names the kind;
// one that ignores its steps is caught once the plan is split into small
// blocks; one whose anchors fall short fails only anchors-complete.
TEST(BrokenPlugin, EventChecksNameWhatIsMissing) {
  const ComponentReport* missing = broken_report().find("missing-trigger");
  ASSERT_NE(missing, nullptr);
  for (const std::string& failure : missing->find("triggers-complete")->failures)
    EXPECT_NE(failure.find("a RangeRemoved event"), std::string::npos) << failure;
  for (const char* name :
       {"detect-const", "detect-threads", "undo-restores-plan", "anchors-complete"})
    EXPECT_TRUE(missing->find(name)->passed) << name;
  EXPECT_NE(missing->find("anchors-complete")->detail.find("skipped"), std::string::npos);

  const ComponentReport* ignores = broken_report().find("ignores-range");
  ASSERT_NE(ignores, nullptr);
  // The first plans have two or three steps: only blocks of one split them.
  EXPECT_NE(
      ignores->find("detect-threads")->failures.front().find("detect over blocks of 1 step id"),
      std::string::npos)
      << ignores->find("detect-threads")->failures.front();
  EXPECT_TRUE(ignores->find("detect-deterministic")->passed);

  const ComponentReport* anchors = broken_report().find("wrong-anchors");
  ASSERT_NE(anchors, nullptr);
  EXPECT_NE(anchors->find("anchors-complete")->failures.front().find("left out step s"),
            std::string::npos)
      << anchors->find("anchors-complete")->failures.front();
  for (const char* name : {"detect-threads", "triggers-complete", "undo-restores-plan"})
    EXPECT_TRUE(anchors->find(name)->passed) << name;
}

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
// A strategy that calls a solvable task unsolvable (its estimate prunes
// every plan long enough to be a solution) fails plans-tasks, which checks
// a "no plan" against best-first.
TEST(BrokenPlugin, NoPlanForASolvableTaskFailsPlansTasks) {
  Options options;
  options.project_tasks = false;
  const std::filesystem::path transport =
      std::filesystem::path(IPEM_SOURCE_DIR) / "examples" / "domains" / "transport";
  options.tasks.push_back({transport / "domain.hddl", transport / "two-packages.hddl"});
  options.max_flaws_per_sample = 1;
  options.detect_budget = std::chrono::milliseconds(100);
  options.run_time = std::chrono::milliseconds(250);
  const Report report = Kit(options).check(IPEM_BROKEN_PLUGIN);
  const ComponentReport* component = report.find("gives-up-early");
  ASSERT_NE(component, nullptr);
  const CheckResult* check = component->find("plans-tasks");
  ASSERT_NE(check, nullptr);
  EXPECT_FALSE(check->passed);
  ASSERT_FALSE(check->failures.empty());
  EXPECT_NE(check->failures.front().find("on 'transport/two-packages.hddl': the run ends with "
                                         "'the search space is exhausted"),
            std::string::npos)
      << check->failures.front();
  EXPECT_NE(check->failures.front().find("but best-first solves it"), std::string::npos)
      << check->failures.front();
  // The well-behaved strategies of the same plugin are not blamed for it.
  EXPECT_TRUE(report.find("not-strict-weak")->find("plans-tasks")->passed);
}

TEST(BrokenPlugin, OtherChecksStillPass) {
  const ComponentReport* no_fix = broken_report().find("no-fix");
  ASSERT_NE(no_fix, nullptr);
  for (const char* name : {"metadata", "detect-const", "detect-deterministic", "detect-threads",
                           "no-exceptions", "triggers-complete", "anchors-complete"})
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

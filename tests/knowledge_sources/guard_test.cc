#include "knowledge_sources/guard.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tests/knowledge_sources/test_support.h"

namespace ipem::knowledge_sources {
namespace {

using testing::LampPlan;

// The throwing test plugin, linked statically, configured by `settings`,
// guarded as registry source 0.
class GuardTest : public ::testing::Test {
 protected:
  GuardTest() { registry_.register_static(IPEM_STATIC_PLUGIN_INFO(test_throwing)()); }

  GuardedKnowledgeSource guarded(std::vector<std::string> settings) {
    return make_guarded_knowledge_source(registry_, 0, settings);
  }
  std::string step_two() { return "primitive step " + lamps_.plan().step_name(2); }

  Registry registry_;
  LampPlan lamps_;
  const Flaw flaw_{0, {2, 0, 0, 0}};
};

TEST_F(GuardTest, WellBehavedCallsPassThrough) {
  const GuardedKnowledgeSource source = guarded({});
  EXPECT_EQ(source.plugin(), "ipem-test-throwing");
  EXPECT_EQ(source.info().name, "throwing");
  std::vector<Flaw> flaws;
  EXPECT_EQ(source.detect(lamps_.plan(), {0, 10}, flaws), std::nullopt);
  EXPECT_EQ(flaws.size(), 3u);
  const FixesOutcome fixes = source.fixes(lamps_.plan(), flaw_);
  EXPECT_FALSE(fixes.failure);
  ASSERT_EQ(fixes.fixes.size(), 1u);
  const std::string before = lamps_.plan().dump();
  EXPECT_EQ(source.apply(lamps_.plan(), flaw_, fixes.fixes[0]).status, ApplyStatus::kApplied);
  EXPECT_NE(lamps_.plan().dump(), before);
  EXPECT_EQ(lamps_.plan().state(2), blackboard::StepState::kExecuting);
  EXPECT_EQ(lamps_.plan().step_count(), 6u);
}

TEST_F(GuardTest, DetectSetsTheSourceIndex) {
  const GuardedKnowledgeSource source(registry_.create_knowledge_source(0), "p", 5);
  std::vector<Flaw> flaws;
  ASSERT_EQ(source.detect(lamps_.plan(), {3, 10}, flaws), std::nullopt);
  ASSERT_EQ(flaws.size(), 2u);
  EXPECT_EQ(flaws[0], (Flaw{5, {3, 0, 0, 0}}));
  EXPECT_EQ(flaws[1], (Flaw{5, {4, 0, 0, 0}}));
}

TEST_F(GuardTest, DetectFailureIsReportedAndOutRestored) {
  for (const char* exception : {"exception=std", "exception=other"}) {
    const GuardedKnowledgeSource source = guarded({"throw-in=detect", exception});
    std::vector<Flaw> flaws = {Flaw{9, {1, 2, 3, 4}}};  // from an earlier source
    const auto failure = source.detect(lamps_.plan(), {0, 10}, flaws);
    ASSERT_TRUE(failure);
    EXPECT_EQ(failure->plugin, "ipem-test-throwing");
    EXPECT_EQ(failure->knowledge_source, "throwing");
    EXPECT_EQ(failure->call, "detect");
    EXPECT_EQ(failure->flaw, "");
    EXPECT_EQ(flaws, (std::vector<Flaw>{Flaw{9, {1, 2, 3, 4}}}));
    if (std::string(exception) == "exception=std") {
      EXPECT_EQ(failure->what, "deliberate failure in detect at s2");
      EXPECT_EQ(failure->message(),
                "plugin 'ipem-test-throwing', knowledge source 'throwing', detect: deliberate "
                "failure in detect at s2");
    } else {
      EXPECT_EQ(failure->what, "an exception not derived from std::exception");
    }
  }
}

TEST_F(GuardTest, FixesFailureNamesTheFlaw) {
  const GuardedKnowledgeSource source = guarded({"throw-in=fixes"});
  const FixesOutcome outcome = source.fixes(lamps_.plan(), flaw_);
  EXPECT_TRUE(outcome.fixes.empty());
  ASSERT_TRUE(outcome.failure);
  EXPECT_EQ(outcome.failure->call, "fixes");
  EXPECT_EQ(outcome.failure->flaw, step_two());
  EXPECT_EQ(outcome.failure->what, "deliberate failure in fixes at s2");
  EXPECT_EQ(outcome.failure->message(),
            "plugin 'ipem-test-throwing', knowledge source 'throwing', fixes on " + step_two() +
                ": deliberate failure in fixes at s2");
}

TEST_F(GuardTest, FixesThatTheHostCannotUseAreFailures) {
  const FixesOutcome kind = guarded({"bad-fix=kind"}).fixes(lamps_.plan(), flaw_);
  ASSERT_TRUE(kind.failure);
  EXPECT_TRUE(kind.fixes.empty());
  EXPECT_EQ(kind.failure->what, "fix 0 has kind 7, but the knowledge source declares 1 fix kind");
  const FixesOutcome cost = guarded({"bad-fix=cost"}).fixes(lamps_.plan(), flaw_);
  ASSERT_TRUE(cost.failure);
  EXPECT_EQ(cost.failure->what, "fix 0 has a cost that is not a finite number");
}

TEST_F(GuardTest, ApplyFailureLeavesThePlanAsBefore) {
  for (const char* exception : {"exception=std", "exception=other"}) {
    const GuardedKnowledgeSource source = guarded({"throw-in=apply", exception});
    const std::string before = lamps_.plan().dump();
    const std::size_t mark = lamps_.plan().mark();
    const ApplyOutcome outcome = source.apply(lamps_.plan(), flaw_, Fix{});
    EXPECT_EQ(outcome.status, ApplyStatus::kFailed);
    EXPECT_EQ(lamps_.plan().dump(), before);
    EXPECT_EQ(lamps_.plan().mark(), mark);
    EXPECT_EQ(lamps_.plan().step_count(), 5u);
    ASSERT_TRUE(outcome.failure);
    EXPECT_EQ(outcome.failure->call, "apply");
    EXPECT_EQ(outcome.failure->flaw, step_two());
    EXPECT_EQ(outcome.failure->what, std::string(exception) == "exception=std"
                                         ? "deliberate failure in apply at s2"
                                         : "an exception not derived from std::exception");
  }
}

TEST_F(GuardTest, RefusedApplyIsUndone) {
  const GuardedKnowledgeSource source = guarded({"apply-result=false"});
  const std::string before = lamps_.plan().dump();
  const ApplyOutcome outcome = source.apply(lamps_.plan(), flaw_, Fix{});
  EXPECT_EQ(outcome.status, ApplyStatus::kNotApplicable);
  EXPECT_FALSE(outcome.failure);
  EXPECT_EQ(lamps_.plan().dump(), before);
}

TEST_F(GuardTest, FailingDescribeBecomesANote) {
  const GuardedKnowledgeSource source = guarded({"throw-in=describe"});
  EXPECT_EQ(source.describe(lamps_.plan(), flaw_),
            "(describe failed: deliberate failure in describe at s2)");
  EXPECT_EQ(guarded({}).describe(lamps_.plan(), flaw_), step_two());
}

TEST_F(GuardTest, FlawOfAnotherSourceIsAHostBug) {
  const GuardedKnowledgeSource source = guarded({});
  EXPECT_THROW(source.apply(lamps_.plan(), Flaw{3, {2}}, Fix{}), std::invalid_argument);
}

TEST(OnPluginFailure, ParsesAndPrints) {
  EXPECT_EQ(parse_on_plugin_failure("skip-fix"), OnPluginFailure::kSkipFix);
  EXPECT_EQ(parse_on_plugin_failure("stop"), OnPluginFailure::kStop);
  EXPECT_EQ(parse_on_plugin_failure("ignore"), std::nullopt);
  EXPECT_EQ(to_string(OnPluginFailure::kSkipFix), "skip-fix");
  EXPECT_EQ(to_string(OnPluginFailure::kStop), "stop");
}

}  // namespace
}  // namespace ipem::knowledge_sources

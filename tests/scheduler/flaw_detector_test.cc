#include "scheduler/flaw_detector.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "knowledge_sources/registry.h"
#include "test_support.h"

namespace ipem::scheduler {
namespace {

namespace ks = knowledge_sources;
using ks::testing::kLampsDomain;
using ks::testing::kLampsProblem;

// A lamps plan with many primitive steps, so that detection spans many
// blocks, and a registry with the test plugins linked statically.
class FlawDetectorTest : public testing::Test {
 protected:
  FlawDetectorTest()
      : task_(pddl::read_strings(kLampsDomain, kLampsProblem, "lamps.pddl", "two-lamps.pddl")),
        plan_(task_) {
    registry_.register_static(IPEM_STATIC_PLUGIN_INFO(test_good)());
    registry_.register_static(IPEM_STATIC_PLUGIN_INFO(test_throwing)());
    for (int i = 0; i < 150; ++i)
      plan_.add_primitive_step(static_cast<blackboard::ActionId>(i % 2));
    // Some executed steps, so the flaw set is not simply every step.
    for (blackboard::StepId s = 2; s < plan_.step_count(); s += 7)
      plan_.set_step_state(s, blackboard::StepState::kExecuting);
  }

  ks::GuardedKnowledgeSource source(const std::string& name,
                                    std::vector<std::string> settings = {}) {
    return ks::make_guarded_knowledge_source(registry_, *registry_.find_knowledge_source(name),
                                             settings);
  }

  blackboard::PlanningTask task_;
  blackboard::Plan plan_;
  ks::Registry registry_;
};

TEST_F(FlawDetectorTest, SameFlawsInTheSameOrderForAnyThreadCount) {
  const ks::GuardedKnowledgeSource counting = source("count-unexecuted");
  const ks::GuardedKnowledgeSource throwing = source("throwing");
  const std::vector<const ks::GuardedKnowledgeSource*> sources{&counting, &throwing};

  // The reference: one detect call per source over all steps, in order.
  std::vector<ks::Flaw> expected;
  for (const auto* s : sources) {
    ASSERT_FALSE(
        s->detect(plan_, {0, static_cast<blackboard::StepId>(plan_.step_count())}, expected));
  }
  ASSERT_GT(expected.size(), 200u);

  for (int threads : {1, 2, 4}) {
    for (std::size_t block : {1u, 7u, 32u, 1000u}) {
      FlawDetector detector(threads, block);
      for (int repeat = 0; repeat < 3; ++repeat) {
        const DetectionResult result = detector.detect(plan_, sources);
        EXPECT_TRUE(result.failures.empty());
        EXPECT_EQ(result.flaws, expected) << threads << " threads, blocks of " << block;
      }
    }
  }
}

TEST_F(FlawDetectorTest, FlawsCarryTheirSourceIndex) {
  const ks::GuardedKnowledgeSource counting = source("count-unexecuted");
  const std::vector<const ks::GuardedKnowledgeSource*> sources{&counting};
  FlawDetector detector(2);
  const DetectionResult result = detector.detect(plan_, sources);
  ASSERT_FALSE(result.flaws.empty());
  for (const ks::Flaw& flaw : result.flaws) EXPECT_EQ(flaw.source, counting.source_index());
}

TEST_F(FlawDetectorTest, AThrowingDetectIsReportedPerBlockAndLeavesTheOthers) {
  const ks::GuardedKnowledgeSource counting = source("count-unexecuted");
  const ks::GuardedKnowledgeSource throwing = source("throwing", {"throw-in=detect"});
  const std::vector<const ks::GuardedKnowledgeSource*> sources{&throwing, &counting};
  const std::string before = plan_.dump();

  std::vector<ks::Flaw> expected;
  ASSERT_FALSE(
      counting.detect(plan_, {0, static_cast<blackboard::StepId>(plan_.step_count())}, expected));

  const std::size_t block = 40;
  const std::size_t blocks = (plan_.step_count() + block - 1) / block;
  for (int threads : {1, 2}) {
    FlawDetector detector(threads, block);
    const DetectionResult result = detector.detect(plan_, sources);
    EXPECT_EQ(result.flaws, expected);
    ASSERT_EQ(result.failures.size(), blocks);
    for (const ks::PluginFailure& failure : result.failures) {
      EXPECT_EQ(failure.call, "detect");
      EXPECT_EQ(failure.knowledge_source, "throwing");
      EXPECT_FALSE(failure.what.empty());
    }
  }
  EXPECT_EQ(plan_.dump(), before);
}

TEST(FlawDetector, RefusesNonsenseSettings) {
  EXPECT_THROW(FlawDetector(0), std::invalid_argument);
  EXPECT_THROW(FlawDetector(1, 0), std::invalid_argument);
}

}  // namespace
}  // namespace ipem::scheduler

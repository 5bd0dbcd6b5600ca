// The well-behaved test plugin end to end on a real plan: its knowledge
// source through the guard, and its strategy ranking agenda entries.

#include <gtest/gtest.h>

#include <algorithm>
#include <thread>
#include <vector>

#include "knowledge_sources/guard.h"
#include "tests/knowledge_sources/test_support.h"

namespace ipem::knowledge_sources {
namespace {

namespace bb = ipem::blackboard;
using testing::LampPlan;

class CountUnexecutedTest : public ::testing::Test {
 protected:
  CountUnexecutedTest() { registry_.register_static(IPEM_STATIC_PLUGIN_INFO(test_good)()); }

  GuardedKnowledgeSource source(std::vector<std::string> settings = {}) {
    return make_guarded_knowledge_source(registry_, 0, settings);
  }
  std::vector<Flaw> detect_all(const GuardedKnowledgeSource& ks) {
    std::vector<Flaw> flaws;
    EXPECT_EQ(ks.detect(plan(), {0, static_cast<bb::StepId>(plan().step_count())}, flaws),
              std::nullopt);
    return flaws;
  }
  bb::Plan& plan() { return lamps_.plan(); }

  Registry registry_;
  LampPlan lamps_;
};

TEST_F(CountUnexecutedTest, DetectsUnexecutedPrimitiveSteps) {
  const auto ks = source();
  EXPECT_EQ(detect_all(ks), (std::vector<Flaw>{{0, {2}}, {0, {3}}, {0, {4}}}));
  std::vector<Flaw> part;
  ks.detect(plan(), {3, 4}, part);
  EXPECT_EQ(part, (std::vector<Flaw>{{0, {3}}}));
  part.clear();
  ks.detect(plan(), {0, 2}, part);  // BEGIN and END are no primitive steps
  EXPECT_TRUE(part.empty());
}

TEST_F(CountUnexecutedTest, SplitRangesAcrossThreadsGiveTheSameFlaws) {
  for (int i = 0; i < 20; ++i) plan().add_primitive_step(i % 2);
  const auto ks = source();
  const std::vector<Flaw> whole = detect_all(ks);
  ASSERT_EQ(whole.size(), 23u);

  const auto steps = static_cast<bb::StepId>(plan().step_count());
  constexpr bb::StepId kThreads = 4;
  std::vector<std::vector<Flaw>> parts(kThreads);
  {
    std::vector<std::jthread> threads;
    for (bb::StepId t = 0; t < kThreads; ++t)
      threads.emplace_back([&, t] {
        ks.detect(plan(), {steps * t / kThreads, steps * (t + 1) / kThreads}, parts[t]);
      });
  }
  std::vector<Flaw> merged;
  for (auto& part : parts) merged.insert(merged.end(), part.begin(), part.end());
  std::sort(merged.begin(), merged.end());
  EXPECT_EQ(merged, whole);
}

TEST_F(CountUnexecutedTest, FixesFollowTheOptions) {
  const Flaw flaw{0, {3}};
  const FixesOutcome both = source().fixes(plan(), flaw);
  ASSERT_FALSE(both.failure);
  EXPECT_EQ(both.fixes, (std::vector<Fix>{{0, {3}, false, 1.0}, {1, {3}, false, 2.0}}));
  const FixesOutcome one = source({"offer-time-out=no", "cost=0.25"}).fixes(plan(), flaw);
  EXPECT_EQ(one.fixes, (std::vector<Fix>{{0, {3}, false, 0.25}}));
  EXPECT_TRUE(source().fixes(plan(), Flaw{0, {1}}).fixes.empty());  // END: unfixable
}

TEST_F(CountUnexecutedTest, ApplyChangesTheStateThroughThePlan) {
  const auto ks = source();
  std::vector<bb::Event> events;
  const auto subscription =
      plan().subscribe(bb::event_mask(bb::EventKind::kStepStateChanged),
                       [&](const bb::Event& e, bool) { events.push_back(e); });
  const Flaw flaw{0, {2}};
  const std::vector<Fix> fixes = ks.fixes(plan(), flaw).fixes;
  ASSERT_EQ(fixes.size(), 2u);

  EXPECT_EQ(ks.apply(plan(), flaw, fixes[1]).status, ApplyStatus::kApplied);
  EXPECT_EQ(plan().state(2), bb::StepState::kTimedOut);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].step, 2u);
  EXPECT_EQ(events[0].new_state, bb::StepState::kTimedOut);
  EXPECT_EQ(detect_all(ks), (std::vector<Flaw>{{0, {3}}, {0, {4}}}));
  EXPECT_TRUE(ks.fixes(plan(), flaw).fixes.empty());

  // A stale fix no longer applies and changes nothing.
  const std::string before = plan().dump();
  EXPECT_EQ(ks.apply(plan(), flaw, fixes[0]).status, ApplyStatus::kNotApplicable);
  EXPECT_EQ(plan().dump(), before);
  EXPECT_EQ(events.size(), 1u);
  plan().unsubscribe(subscription);
}

TEST_F(CountUnexecutedTest, DescribeNamesTheStep) {
  EXPECT_EQ(source().describe(plan(), Flaw{0, {4}}), "unexecuted step s4 " + plan().step_name(4));
  EXPECT_EQ(source({"label=idle"}).describe(plan(), Flaw{0, {4}}),
            "idle step s4 " + plan().step_name(4));
}

TEST_F(CountUnexecutedTest, StrategyPrefersFewestFixesThenClassThenFlaw) {
  const auto fewest = registry_.create_strategy(0);
  const auto most = registry_.create_strategy(0, std::vector<std::string>{"order=most"});
  const Flaw f2{0, {2}}, f3{0, {3}}, g2{1, {2}};
  const Fix any_fix;
  const FixedAgendaEntry one_fix{f3, "unexecuted-step", {any_fix}};
  const FixedAgendaEntry two_fixes{f2, "unexecuted-step", {any_fix, any_fix}};
  const FixedAgendaEntry same_count_lower_flaw{f2, "unexecuted-step", {any_fix}};
  const FixedAgendaEntry same_count_other_class{g2, "a-class", {any_fix}};

  EXPECT_TRUE(fewest->prefer(plan(), one_fix, two_fixes));
  EXPECT_FALSE(fewest->prefer(plan(), two_fixes, one_fix));
  EXPECT_TRUE(most->prefer(plan(), two_fixes, one_fix));
  EXPECT_TRUE(fewest->prefer(plan(), same_count_lower_flaw, one_fix));
  EXPECT_TRUE(fewest->prefer(plan(), same_count_other_class, one_fix));
  EXPECT_FALSE(fewest->prefer(plan(), one_fix, one_fix));  // irreflexive

  std::vector<Fix> fixes = {
      {0, {}, true, 3.0}, {1, {}, true, 1.0}, {2, {}, true, 3.0}, {3, {}, true, 1.0}};
  fewest->order_fixes(plan(), two_fixes, fixes);
  std::vector<std::uint32_t> kinds;
  for (const Fix& fix : fixes) kinds.push_back(fix.kind);
  EXPECT_EQ(kinds, (std::vector<std::uint32_t>{1, 3, 0, 2}));  // by cost, stable
}

}  // namespace
}  // namespace ipem::knowledge_sources

// Property test: random edit sequences keep the plan well-formed, failed
// edits record nothing, and undo to any earlier mark restores its dump().
#include <gtest/gtest.h>

#include <array>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "blackboard/plan.h"
#include "blackboard/well_formed.h"
#include "tests/blackboard/plan_fixture.h"
#include "tests/blackboard/random_plan.h"

namespace ipem::blackboard {
namespace {

std::string joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  return text;
}

class PlanProperty : public ::testing::TestWithParam<std::tuple<unsigned, bool>> {};

TEST_P(PlanProperty, RandomEditsStayWellFormedAndUndoExactly) {
  const auto [seed, htn] = GetParam();
  const PlanningTask task = make_blocks_task(htn);
  Plan plan(task);
  RandomPlanDriver driver(plan, seed);
  long applied_minus_undone = 0;
  plan.subscribe(kAllEvents,
                 [&](const Event&, bool undone) { applied_minus_undone += undone ? -1 : 1; });

  const std::string initial = plan.dump();
  std::vector<std::pair<std::size_t, std::string>> marks = {{0, initial}};
  int successes = 0, undos = 0;
  std::array<int, RandomPlanDriver::kOperationCount> successes_by_operation{};
  for (int i = 0; i < 600; ++i) {
    const std::size_t mark = plan.mark();
    const std::string before = plan.dump();
    const auto [operation, succeeded] = driver.step();
    SCOPED_TRACE("seed " + std::to_string(seed) + " iteration " + std::to_string(i) +
                 " operation " + std::to_string(static_cast<int>(operation)));
    if (succeeded) {
      ++successes;
      ++successes_by_operation[static_cast<std::size_t>(operation)];
    } else {
      ASSERT_EQ(plan.mark(), mark);
      ASSERT_EQ(plan.dump(), before);
    }
    const std::vector<std::string> problems = check_well_formed(plan);
    ASSERT_TRUE(problems.empty()) << joined(problems) << plan.dump();
    ASSERT_EQ(applied_minus_undone, static_cast<long>(plan.mark()));

    if (driver.pick(8) == 0) marks.emplace_back(plan.mark(), plan.dump());
    if (driver.pick(20) == 0) {
      const std::size_t k = driver.pick(marks.size());
      plan.undo_to(marks[k].first);
      ++undos;
      ASSERT_EQ(plan.dump(), marks[k].second);
      ASSERT_TRUE(check_well_formed(plan).empty());
      marks.resize(k + 1);
    }
  }
  EXPECT_GT(successes, 150);  // the driver must really exercise the plan
  EXPECT_GT(undos, 5);
  for (int op = 0; op < RandomPlanDriver::kOperationCount; ++op)
    EXPECT_GT(successes_by_operation[op], 0) << "operation " << op << " never succeeded";
  plan.undo_to(0);
  EXPECT_EQ(plan.dump(), initial);
  EXPECT_EQ(applied_minus_undone, 0);
}

INSTANTIATE_TEST_SUITE_P(Seeds, PlanProperty,
                         ::testing::Combine(::testing::Values(1u, 2u, 3u, 17u, 42u, 1988u),
                                            ::testing::Bool()));

}  // namespace
}  // namespace ipem::blackboard

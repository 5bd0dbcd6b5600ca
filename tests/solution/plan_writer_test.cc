// Writing plans: the exact text of both formats, and reading written text
// back gives the same SolutionPlan for every example plan and domain.
#include <gtest/gtest.h>

#include <cctype>
#include <ostream>

#include "solution/plan_writer.h"
#include "tests/solution/solution_test_support.h"

namespace ipem::solution {
namespace {

using namespace testing;
namespace bb = ipem::blackboard;

TEST(PlanWriter, WritesSequentialPlansWithTheirCost) {
  const bb::PlanningTask task = sussman();
  const SolutionPlan plan = read_plan_file(task, plan_file("blocks/sussman.plan"));
  EXPECT_EQ(plan_text(task, plan),
            "(move c a t3)\n(move b t2 c)\n(move a t1 b)\n; cost = 3 (unit cost)\n");
  EXPECT_EQ(plan_text(task, SolutionPlan{}), "; cost = 0 (unit cost)\n");
}

TEST(PlanWriter, WritesTheIpcHtnFormat) {
  const bb::PlanningTask task = sandy();
  const SolutionPlan plan = read_plan_file(task, plan_file("dinner/sandy.plan"));
  EXPECT_EQ(plan_text(task, plan),
            "==>\n"
            "0 ask sandy pizza\n"
            "1 go home pizzeria\n"
            "2 order pizzeria pizza\n"
            "3 dine sandy pizza\n"
            "root 4\n"
            "4 dinner-with sandy -> m-dinner-with 0 5 3\n"
            "5 get pizza -> m-get-pizza 1 2\n"
            "<==\n");
}

struct Example {
  std::string domain;
  std::string problem;
  std::string plan;
};

// What gtest prints for a parameter (in test lists, ctest's names).
void PrintTo(const Example& example, std::ostream* out) { *out << example.plan; }

class PlanRoundTrip : public ::testing::TestWithParam<Example> {};

TEST_P(PlanRoundTrip, ReadingWrittenTextGivesThePlanBack) {
  const bb::PlanningTask task = load(GetParam().domain, GetParam().problem);
  const SolutionPlan plan = read_plan_file(task, plan_file(GetParam().plan));
  const std::string text = plan_text(task, plan);
  EXPECT_EQ(read_plan(task, text), plan) << text;
  EXPECT_EQ(plan_text(task, read_plan(task, text)), text);
}

INSTANTIATE_TEST_SUITE_P(
    Examples, PlanRoundTrip,
    ::testing::Values(
        Example{"blocks/domain.pddl", "blocks/sussman.pddl", "blocks/sussman.plan"},
        Example{"blocks/domain.pddl", "blocks/figure1.pddl", "blocks/figure1.plan"},
        Example{"blocks/domain.pddl", "blocks/figure1-baby.pddl", "blocks/figure1-baby.plan"},
        Example{"blocks/domain.pddl", "blocks/sussman.pddl", "blocks/sussman-clobbered.plan"},
        Example{"transport/domain.hddl", "transport/two-packages.hddl",
                "transport/two-packages.plan"},
        Example{"transport/domain.hddl", "transport/two-packages.hddl",
                "transport/two-packages-top.plan"},
        Example{"transport/domain.hddl", "transport/two-packages.hddl",
                "transport/two-packages-unordered.plan"},
        Example{"dinner/domain.hddl", "dinner/sandy.hddl", "dinner/sandy.plan"}),
    // Test names from the plan file: "blocks/sussman.plan" -> blocks_sussman.
    [](const ::testing::TestParamInfo<Example>& info) {
      std::string name = info.param.plan.substr(0, info.param.plan.rfind('.'));
      for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return name;
    });

// Plans built in memory with every action, task and method of each example
// domain, so the writer's names are checked for all of them.
class SchemaRoundTrip : public ::testing::TestWithParam<std::pair<std::string, std::string>> {};

TEST_P(SchemaRoundTrip, EverySchemaSurvivesWritingAndReading) {
  const bb::PlanningTask task = load(GetParam().first, GetParam().second);
  SolutionPlan plan;
  plan.hierarchical = task.problem.has_htn;
  const auto object_count = static_cast<bb::ObjectId>(task.problem.objects.size());
  TaskId next = 0;
  for (bb::ActionId a = 0; a < task.domain.actions.size(); ++a) {
    PrimitiveStep step{next++, a, {}};
    for (std::size_t i = 0; i < task.domain.actions[a].parameters.size(); ++i)
      step.args.push_back(static_cast<bb::ObjectId>((a + i) % object_count));
    plan.steps.push_back(step);
  }
  if (plan.hierarchical) {
    for (bb::MethodId m = 0; m < task.domain.methods.size(); ++m) {
      const bb::CompoundTaskId t = task.domain.methods[m].task.index;
      Decomposition d{next, t, {}, m, {}};
      for (std::size_t i = 0; i < task.domain.tasks[t].parameters.size(); ++i)
        d.args.push_back(static_cast<bb::ObjectId>((m + 2 * i) % object_count));
      if (m > 0) d.children.push_back(next - 1);
      d.children.push_back(m % plan.steps.size());
      plan.decompositions.push_back(d);
      ++next;
    }
    plan.roots.push_back(next - 1);
  }
  const std::string text = plan_text(task, plan);
  EXPECT_EQ(read_plan(task, text), plan) << text;
}

INSTANTIATE_TEST_SUITE_P(Domains, SchemaRoundTrip,
                         ::testing::Values(std::pair{"blocks/domain.pddl", "blocks/figure1.pddl"},
                                           std::pair{"transport/domain.hddl",
                                                     "transport/two-packages.hddl"},
                                           std::pair{"dinner/domain.hddl", "dinner/sandy.hddl"}));

}  // namespace
}  // namespace ipem::solution

// The IPC 2020 HTN plan format: what it accepts and every refusal with its
// exact message.
#include <gtest/gtest.h>

#include <algorithm>

#include "solution/plan_reader.h"
#include "tests/solution/solution_test_support.h"

namespace ipem::solution {
namespace {

using namespace testing;
namespace bb = ipem::blackboard;

class HtnPlanReaderTest : public ::testing::Test {
 protected:
  std::uint32_t id_of(const std::vector<bb::Object>& objects, const std::string& name) const {
    for (std::uint32_t i = 0; i < objects.size(); ++i)
      if (task_.domain.symbols.name(objects[i].name) == name) return i;
    ADD_FAILURE() << "no object " << name;
    return 0;
  }
  template <typename Schemas>
  std::uint32_t schema(const Schemas& schemas, const std::string& name) const {
    for (std::uint32_t i = 0; i < schemas.size(); ++i)
      if (task_.domain.symbols.name(schemas[i].name) == name) return i;
    ADD_FAILURE() << "no schema " << name;
    return 0;
  }
  std::vector<bb::ObjectId> objects(std::initializer_list<std::string> names) const {
    std::vector<bb::ObjectId> ids;
    for (const std::string& n : names) ids.push_back(id_of(task_.problem.objects, n));
    return ids;
  }

  bb::PlanningTask task_ = two_packages();
};

TEST_F(HtnPlanReaderTest, ReadsStepsRootsAndDecompositions) {
  const SolutionPlan plan = read_plan_file(task_, plan_file("transport/two-packages.plan"));
  EXPECT_TRUE(plan.hierarchical);
  ASSERT_EQ(plan.steps.size(), 8u);
  EXPECT_EQ(plan.steps[0], (PrimitiveStep{0, schema(task_.domain.actions, "pick-up"),
                                          objects({"truck1", "depot", "crate"})}));
  EXPECT_EQ(plan.steps[7].id, 7u);
  EXPECT_EQ(plan.roots, (std::vector<TaskId>{8, 9, 10}));
  ASSERT_EQ(plan.decompositions.size(), 8u);
  EXPECT_EQ(plan.decompositions[0], (Decomposition{8,
                                                   schema(task_.domain.tasks, "deliver"),
                                                   objects({"crate", "harbour"}),
                                                   schema(task_.domain.methods, "m-deliver"),
                                                   {11, 0, 12, 3}}));
  EXPECT_EQ(plan.decompositions[2], (Decomposition{10,
                                                   schema(task_.domain.tasks, "get-to"),
                                                   objects({"truck1", "depot"}),
                                                   schema(task_.domain.methods, "m-already-there"),
                                                   {}}));
}

// `__top`, braced tasks and any order of lines mean the same plan.
TEST_F(HtnPlanReaderTest, TheArtificialTopTaskStandsForTheRoots) {
  const SolutionPlan plain = read_plan_file(task_, plan_file("transport/two-packages.plan"));
  SolutionPlan top = read_plan_file(task_, plan_file("transport/two-packages-top.plan"));
  EXPECT_EQ(top.steps, plain.steps);
  EXPECT_EQ(top.roots, plain.roots);
  std::sort(top.decompositions.begin(), top.decompositions.end(),
            [](const Decomposition& a, const Decomposition& b) { return a.id < b.id; });
  EXPECT_EQ(top.decompositions, plain.decompositions);
}

TEST_F(HtnPlanReaderTest, SkipsCommentsAndBlankLinesAnywhere) {
  const SolutionPlan plan = read_plan(task_,
                                      "; found by hand\n\n==>  ; start\n\n"
                                      "0 PICK-UP Truck1 depot crate ; first\n"
                                      "root\n\n"
                                      "<==\n\n; done\n");
  EXPECT_EQ(plan.steps.size(), 1u);
  EXPECT_TRUE(plan.roots.empty());
  EXPECT_TRUE(plan.decompositions.empty());
}

TEST_F(HtnPlanReaderTest, ChildrenMayBeDefinedFurtherDown) {
  const SolutionPlan plan = read_plan(task_,
                                      "==>\n0 drive truck1 depot market\n"
                                      "3 drive truck1 market harbour\nroot 1\n"
                                      "1 get-to truck1 harbour -> m-drive-via 0 2\n"
                                      "2 get-to truck1 harbour -> m-drive 3\n<==\n");
  EXPECT_EQ(plan.steps.size(), 2u);
  ASSERT_EQ(plan.decompositions.size(), 2u);
  EXPECT_EQ(plan.decompositions[0].children, (std::vector<TaskId>{0, 2}));
}

struct ErrorCase {
  std::string file;
  std::string message;  // after "FILE:"
};

class HtnPlanErrorFile : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(HtnPlanErrorFile, IsRefusedWithItsMessage) {
  const bb::PlanningTask task = two_packages();
  const std::string path = plan_file("errors/" + GetParam().file);
  EXPECT_EQ(read_error_of([&] { read_plan_file(task, path); }), path + ":" + GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(
    Examples, HtnPlanErrorFile,
    ::testing::Values(
        ErrorCase{"htn_missing_start.plan",
                  "2:1: expected '==>' (the start of an HTN plan), found '0'"},
        ErrorCase{"htn_missing_end.plan",
                  "5:1: expected '<==' (the end of the plan), found the end of the file"},
        ErrorCase{"htn_missing_root.plan",
                  "3:1: expected a step id or 'root', found the end of the file"},
        ErrorCase{"htn_duplicate_id.plan", "3:1: id 0 is used twice (first on line 2)"},
        ErrorCase{"htn_unknown_child.plan", "4:38: id 2 does not exist (no line defines it)"},
        ErrorCase{"htn_cycle.plan",
                  "5:38: decomposition cycle: task 1 is below itself (1 -> 2 -> 3 -> 1)"},
        ErrorCase{"htn_unknown_method.plan", "3:26: unknown method 'm-teleport'"},
        ErrorCase{"htn_wrong_task_arity.plan", "3:3: task 'get-to' takes 2 arguments, found 1"},
        ErrorCase{"htn_unknown_task.plan", "3:3: unknown task 'fly'"},
        ErrorCase{"htn_compound_as_step.plan",
                  "2:3: 'deliver' is a compound task, not an action: primitive lines come "
                  "before the 'root' line"},
        ErrorCase{"htn_missing_arrow.plan",
                  "3:23: expected '->' after the task, found 'm-already-there'"},
        ErrorCase{"htn_after_end.plan", "5:1: expected the end of the file after '<==', found '('"},
        ErrorCase{"htn_bad_root_id.plan", "2:8: expected a task id, found 'x'"}),
    [](const auto& info) {
      std::string name = info.param.file.substr(0, info.param.file.find('.'));
      for (char& c : name)
        if (c == '_') c = 'X';
      return name;
    });

TEST_F(HtnPlanReaderTest, RefusesMalformedLines) {
  EXPECT_EQ(plan_error(task_, ""),
            "p.plan:1:1: expected '==>' (the start of an HTN plan), found the end of the file");
  EXPECT_EQ(plan_error(task_, "(move c a t3)\n"),
            "p.plan:1:1: expected '==>' (the start of an HTN plan), found '('");
  EXPECT_EQ(plan_error(task_, "==> 0\n"),
            "p.plan:1:5: expected end of line after '==>', found '0'");
  EXPECT_EQ(plan_error(task_, "==>\n<==\n"),
            "p.plan:2:1: expected 'root' and the decomposition before '<==', found '<=='");
  EXPECT_EQ(plan_error(task_, "==>\n-1 drive truck1 depot market\n"),
            "p.plan:2:1: expected a step id or 'root', found '-1'");
  EXPECT_EQ(plan_error(task_, "==>\n99999999999 drive truck1 depot market\n"),
            "p.plan:2:1: expected a step id or 'root', found '99999999999'");
  EXPECT_EQ(plan_error(task_, "==>\n0\n"),
            "p.plan:2:2: expected an action name, found end of line");
  EXPECT_EQ(plan_error(task_, "==>\n0 fly truck1\n"), "p.plan:2:3: unknown action 'fly'");
  EXPECT_EQ(plan_error(task_, "==>\n0 drive truck1 depot\n"),
            "p.plan:2:3: action 'drive' takes 3 arguments, found 2");
  EXPECT_EQ(plan_error(task_, "==>\n0 drive truck1 depot market harbour\n"),
            "p.plan:2:3: action 'drive' takes 3 arguments, found 4");
  EXPECT_EQ(plan_error(task_, "==>\n0 drive truck1 depot moon\n"),
            "p.plan:2:22: unknown object 'moon'");
  EXPECT_EQ(plan_error(task_, "==>\n0 (drive truck1 depot market\n"),
            "p.plan:2:29: expected ')' to close the action, found end of line");
  EXPECT_EQ(plan_error(task_, "==>\n0 (drive truck1 depot market) x\n"),
            "p.plan:2:31: expected end of line after the action, found 'x'");
  EXPECT_EQ(plan_error(task_, "==>\nroot 1\nx get-to truck1 depot -> m-already-there\n"),
            "p.plan:3:1: expected a task id or '<==', found 'x'");
  EXPECT_EQ(plan_error(task_, "==>\nroot 1\n1 drive truck1 depot market -> m-drive\n"),
            "p.plan:3:3: 'drive' is a primitive action: decomposition lines name compound tasks");
  EXPECT_EQ(plan_error(task_, "==>\nroot 1\n1 get-to truck1 depot ->\n"),
            "p.plan:3:25: expected a method name after '->', found end of line");
  EXPECT_EQ(plan_error(task_, "==>\nroot 1\n1 get-to truck1 depot -> m-drive 0 x\n<==\n"),
            "p.plan:3:36: expected a task id, found 'x'");
  EXPECT_EQ(plan_error(task_, "==>\nroot 1\n1 (get-to truck1 depot -> m-drive\n"),
            "p.plan:3:24: expected ')' to close the task, found '->'");
  EXPECT_EQ(plan_error(task_, "==>\nroot 1\n1 get-to truck1 depot -> m-drive-via 1\n<==\n"),
            "p.plan:3:38: decomposition cycle: task 1 is below itself (1 -> 1)");
  EXPECT_EQ(plan_error(task_,
                       "==>\n0 drive truck1 depot market\nroot 1\n"
                       "0 get-to truck1 depot -> m-drive 0\n<==\n"),
            "p.plan:4:1: id 0 is used twice (first on line 2)");
  EXPECT_EQ(plan_error(task_, "==>\nroot 9\n<==\n"),
            "p.plan:2:6: id 9 does not exist (no line defines it)");
}

TEST_F(HtnPlanReaderTest, RefusesMisusedTopTasks) {
  EXPECT_EQ(plan_error(task_,
                       "==>\nroot 1 2\n1 __top -> __top_method 2\n"
                       "2 get-to truck1 depot -> m-already-there\n<==\n"),
            "p.plan:3:1: '__top' must be the only root task");
  EXPECT_EQ(plan_error(task_,
                       "==>\nroot 2\n1 __top -> __top_method\n"
                       "2 get-to truck1 depot -> m-already-there 1\n<==\n"),
            "p.plan:4:42: '__top' cannot be a subtask");
  EXPECT_EQ(plan_error(task_, "==>\nroot 1\n1 __top -> m-deliver\n<==\n"),
            "p.plan:3:12: expected '__top_method' after '__top ->', found 'm-deliver'");
  EXPECT_EQ(plan_error(task_, "==>\nroot 1\n1 __top crate -> __top_method\n<==\n"),
            "p.plan:3:3: task '__top' takes 0 arguments, found 1");
  EXPECT_EQ(
      plan_error(task_, "==>\nroot 1\n1 __top -> __top_method\n2 __top -> __top_method\n<==\n"),
      "p.plan:4:3: '__top' is defined twice (first on line 3)");
}

}  // namespace
}  // namespace ipem::solution

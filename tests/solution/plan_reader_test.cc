// The sequential (PDDL) plan format: what it accepts and every refusal with
// its exact message.
#include <gtest/gtest.h>

#include "solution/plan_reader.h"
#include "tests/solution/solution_test_support.h"

namespace ipem::solution {
namespace {

using namespace testing;
namespace bb = ipem::blackboard;

class SequentialPlanReaderTest : public ::testing::Test {
 protected:
  bb::ObjectId object(const std::string& name) const {
    for (bb::ObjectId o = 0; o < task_.problem.objects.size(); ++o)
      if (object_name(task_, o) == name) return o;
    ADD_FAILURE() << "no object " << name;
    return 0;
  }
  PrimitiveStep move(TaskId id, const std::string& b, const std::string& from,
                     const std::string& to) const {
    return {id, 0, {object(b), object(from), object(to)}};
  }

  bb::PlanningTask task_ = sussman();
};

TEST_F(SequentialPlanReaderTest, ReadsOneActionPerLine) {
  const SolutionPlan plan = read_plan_file(task_, plan_file("blocks/sussman.plan"));
  EXPECT_FALSE(plan.hierarchical);
  EXPECT_TRUE(plan.roots.empty());
  EXPECT_TRUE(plan.decompositions.empty());
  EXPECT_EQ(plan.steps,
            (std::vector<PrimitiveStep>{move(0, "c", "a", "t3"), move(1, "b", "t2", "c"),
                                        move(2, "a", "t1", "b")}));
}

TEST_F(SequentialPlanReaderTest, AcceptsCaseTimeStampsCommentsBlankLinesAndCrLf) {
  const std::string text =
      "\xEF\xBB\xBF; a plan as planners print it\r\n"
      "\r\n"
      "0: (MOVE C A T3)   ; clear a\r\n"
      "   1.000:(Move b t2 c)\r\n"
      "\t(move\ta  t1 b )\r\n"
      "; cost = 3 (unit cost)";
  const SolutionPlan plan = read_plan(task_, text);
  EXPECT_EQ(plan.steps,
            (std::vector<PrimitiveStep>{move(0, "c", "a", "t3"), move(1, "b", "t2", "c"),
                                        move(2, "a", "t1", "b")}));
}

TEST_F(SequentialPlanReaderTest, EmptyTextIsTheEmptyPlan) {
  EXPECT_TRUE(read_plan(task_, "").steps.empty());
  EXPECT_TRUE(read_plan(task_, "\n\n; nothing to do\n").steps.empty());
}

TEST_F(SequentialPlanReaderTest, ActionsWithoutParameters) {
  const bb::PlanningTask task = pddl::read_strings(
      "(define (domain d) (:predicates (p)) (:action a :parameters () :effect (p)))",
      "(define (problem q) (:domain d) (:objects b) (:init) (:goal (p)))");
  const SolutionPlan plan = read_plan(task, "(a)\n( A )\n");
  EXPECT_EQ(plan.steps, (std::vector<PrimitiveStep>{{0, 0, {}}, {1, 0, {}}}));
  EXPECT_EQ(plan_error(task, "(a b)"), "p.plan:1:2: action 'a' takes 0 arguments, found 1");
}

struct ErrorCase {
  std::string file;
  std::string message;  // after "FILE:"
};

class SequentialPlanErrorFile : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(SequentialPlanErrorFile, IsRefusedWithItsMessage) {
  const bb::PlanningTask task = sussman();
  const std::string path = plan_file("errors/" + GetParam().file);
  EXPECT_EQ(read_error_of([&] { read_plan_file(task, path); }), path + ":" + GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(
    Examples, SequentialPlanErrorFile,
    ::testing::Values(
        ErrorCase{"unknown_action.plan", "3:2: unknown action 'fly'"},
        ErrorCase{"wrong_arity.plan", "2:2: action 'move' takes 3 arguments, found 2"},
        ErrorCase{"unknown_object.plan", "2:11: unknown object 'z'"},
        ErrorCase{"unclosed_action.plan",
                  "2:13: expected ')' to close the action, found end of line"},
        ErrorCase{"missing_parenthesis.plan", "2:1: expected '(' to start an action, found 'move'"},
        ErrorCase{"duration.plan",
                  "2:22: durations are not supported (plans are sequential), found '['"},
        ErrorCase{"two_actions.plan", "2:15: expected end of line after the action, found '('"},
        ErrorCase{"bad_time_stamp.plan",
                  "2:1: expected a time stamp such as '0:', found 'first:'"}),
    [](const auto& info) {
      std::string name = info.param.file.substr(0, info.param.file.find('.'));
      for (char& c : name)
        if (c == '_') c = 'X';
      return name;
    });

TEST_F(SequentialPlanReaderTest, RefusesMalformedLines) {
  EXPECT_EQ(plan_error(task_, "(move c a t3 b)"),
            "p.plan:1:2: action 'move' takes 3 arguments, found 4");
  EXPECT_EQ(plan_error(task_, "(move c a t3 zz)"),
            "p.plan:1:14: expected ')' to close the action, found 'zz'");
  EXPECT_EQ(plan_error(task_, "()"), "p.plan:1:2: expected an action name, found ')'");
  EXPECT_EQ(plan_error(task_, "  ("), "p.plan:1:4: expected an action name, found end of line");
  EXPECT_EQ(plan_error(task_, "0:"),
            "p.plan:1:3: expected '(' to start an action, found end of line");
  EXPECT_EQ(plan_error(task_, "1.: (move c a t3)"),
            "p.plan:1:1: expected a time stamp such as '0:', found '1.:'");
  EXPECT_EQ(plan_error(task_, "(move c (a) t3)"), "p.plan:1:9: expected an object, found '('");
  EXPECT_EQ(plan_error(task_, "(move c a t3))"),
            "p.plan:1:14: expected end of line after the action, found ')'");
  EXPECT_EQ(plan_error(task_, "(move c a t3)\n\n(move b t2 c) [2]"),
            "p.plan:3:15: durations are not supported (plans are sequential), found '['");
  EXPECT_EQ(plan_error(task_, "==>\n(move c a t3)\n"),
            "p.plan:1:1: expected '(' to start an action, found '==>' (an HTN plan, but the "
            "problem has no initial task network)");
}

TEST(SequentialPlanReader, NamesACompoundTaskUsedAsAnAction) {
  const bb::PlanningTask task = two_packages();
  EXPECT_EQ(read_error_of([&] { read_sequential_plan(task, "(deliver crate harbour)", "s.plan"); }),
            "s.plan:1:2: unknown action 'deliver' (a compound task, not an action)");
}

TEST(SequentialPlanReader, UnreadableFile) {
  const bb::PlanningTask task = sussman();
  EXPECT_EQ(read_error_of([&] { read_plan_file(task, "/nonexistent/x.plan"); }),
            "/nonexistent/x.plan: cannot read file: No such file or directory");
}

}  // namespace
}  // namespace ipem::solution

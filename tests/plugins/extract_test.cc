// extract_solution on plans the knowledge sources made: the synthetic
// method-precondition steps that expand adds never reach the solution, the
// numbering stays dense, and the order puts a method's first step right
// after its precondition step, as the IPC 2020 rule reads the precondition.

#include "solution/extract.h"

#include <gtest/gtest.h>

#include "blackboard/plan_graph.h"
#include "solution/plan_writer.h"
#include "solution/validator.h"
#include "tests/plugins/plugin_test_support.h"
#include "tests/plugins/search_support.h"

namespace ipem::plugins::testing {
namespace {

// Applies `method_name` to the unexpanded compound `step` with expand.
void expand_by(const ks::KnowledgeSource& expand, bb::Plan& plan, bb::StepId step,
               const std::string& method_name) {
  const ks::Flaw unexpanded = flaw(step);
  const bb::MethodId wanted = method(plan.task(), method_name);
  for (const ks::Fix& fix : expand.fixes(plan, unexpanded))
    if (fix.data[0] == wanted) {
      ASSERT_TRUE(expand.apply(plan, unexpanded, fix)) << method_name;
      return;
    }
  FAIL() << method_name << " does not fit s" << step;
}

// Every id a decomposition names is a real step or a decomposed task.
void expect_dense_ids(const solution::SolutionPlan& solution) {
  const std::size_t steps = solution.steps.size();
  for (std::size_t i = 0; i < steps; ++i) EXPECT_EQ(solution.steps[i].id, i);
  for (std::size_t i = 0; i < solution.decompositions.size(); ++i) {
    EXPECT_EQ(solution.decompositions[i].id, steps + i);
    for (solution::TaskId child : solution.decompositions[i].children)
      EXPECT_LT(child, steps + solution.decompositions.size());
  }
}

// The transport example solved by all three sources: each expansion by a
// method with a precondition added a synthetic step, which the solution
// leaves out.
TEST(ExtractSolved, TheTransportExampleWithoutSyntheticSteps) {
  const bb::PlanningTask task =
      read_example("transport/domain.hddl", "transport/two-packages.hddl");
  bb::Plan plan(task);
  const auto reduce = make_reduce();
  const auto linearize = make_linearize();
  const auto expand = make_expand();
  DepthFirstSearch search({{linearize.get()}, {reduce.get(), precondition_ready}, {expand.get()}},
                          60, 200000);
  ASSERT_TRUE(search.run(plan).solved);
  std::size_t synthetic = 0, real = 0;
  for (bb::StepId step : plan.live_steps()) {
    if (plan.kind(step) != bb::StepKind::kPrimitive) continue;
    ++(blackboard::is_synthetic_action(task.domain, plan.schema(step)) ? synthetic : real);
  }
  ASSERT_GT(synthetic, 0u);

  const solution::SolutionPlan solution = solution::extract_solution(plan);
  EXPECT_EQ(solution.steps.size(), real);
  for (const solution::PrimitiveStep& step : solution.steps)
    EXPECT_FALSE(blackboard::is_synthetic_action(task.domain, step.action));
  expect_dense_ids(solution);
  const std::string text = solution::plan_text(task, solution);
  EXPECT_EQ(text.find("__"), std::string::npos) << text;
  EXPECT_EQ(text,
            "==>\n"
            "0 pick-up truck1 depot crate\n"
            "1 drive truck1 depot market\n"
            "2 drive truck1 market harbour\n"
            "3 drop truck1 harbour crate\n"
            "4 drive truck1 harbour market\n"
            "5 pick-up truck1 market barrel\n"
            "6 drive truck1 market depot\n"
            "7 drop truck1 depot barrel\n"
            "root 8 12 15\n"
            "8 deliver crate harbour -> m-deliver 9 0 10 3\n"
            "9 get-to truck1 depot -> m-already-there\n"
            "10 get-to truck1 harbour -> m-drive-via 1 11\n"
            "11 get-to truck1 harbour -> m-drive 2\n"
            "12 deliver barrel depot -> m-deliver 13 5 14 7\n"
            "13 get-to truck1 market -> m-drive 4\n"
            "14 get-to truck1 depot -> m-drive 6\n"
            "15 get-to truck1 depot -> m-already-there\n"
            "<==\n");
  EXPECT_EQ(solution::validate(task, solution).str(), "valid");
  // Extraction reads the plan only: a second one gives the same text.
  EXPECT_EQ(solution::plan_text(task, solution::extract_solution(plan)), text);
}

// (look l1) needs the lamp on before its glance; (turn-off l1) switches it
// off. Linearize's promotion puts the switch after look's precondition
// step, but nothing orders it against the glance.
constexpr const char* kLampsDomain = R"(
(define (domain lamps)
  (:requirements :typing :hierarchy :method-preconditions :negative-preconditions)
  (:types lamp)
  (:predicates (on ?l - lamp) (seen ?l - lamp))
  (:task look :parameters (?l - lamp))
  (:task turn-off :parameters (?l - lamp))
  (:method m-look
    :parameters (?l - lamp)
    :task (look ?l)
    :precondition (on ?l)
    :subtasks (glance ?l))
  (:method m-turn-off
    :parameters (?l - lamp)
    :task (turn-off ?l)
    :subtasks (switch-off ?l))
  (:action glance :parameters (?l - lamp) :effect (seen ?l))
  (:action switch-off
    :parameters (?l - lamp)
    :precondition (on ?l)
    :effect (not (on ?l))))
)";
constexpr const char* kOneLamp = R"(
(define (problem one)
  (:domain lamps)
  (:objects l1 - lamp)
  (:htn :parameters () :subtasks (and (t1 (look l1)) (t2 (turn-off l1))))
  (:init (on l1)))
)";

TEST(ExtractOrder, AMethodsFirstStepFollowsItsPreconditionStep) {
  const bb::PlanningTask task = read_text(kLampsDomain, kOneLamp);
  bb::Plan plan(task);
  const auto expand = make_expand();
  const bb::StepId look = plan.network_steps()[0], off = plan.network_steps()[1];
  // turn-off first, so that the switch gets the smaller id.
  expand_by(*expand, plan, off, "m-turn-off");
  const bb::StepId switch_off = plan.children(off)[0];
  expand_by(*expand, plan, look, "m-look");
  const bb::StepId glance = plan.children(look)[0];
  const bb::StepId check = static_cast<bb::StepId>(plan.step_count() - 1);
  ASSERT_TRUE(blackboard::is_synthetic_action(task.domain, plan.schema(check)));
  ASSERT_LT(switch_off, glance);

  const bb::CwdFactId lamp_on = fact(plan, "on", {"l1"});
  ASSERT_TRUE(plan.add_range(bb::kBeginStep, lamp_on, check, 0).has_value());
  ASSERT_TRUE(plan.add_range(bb::kBeginStep, lamp_on, switch_off, 0).has_value());
  ASSERT_TRUE(plan.add_order(check, switch_off));  // the promotion
  // The plain linearization, smallest ready id first, switches off before
  // the glance, and the method's precondition no longer holds there.
  std::vector<bb::StepId> plain;
  for (bb::StepId step : bb::topological_order(plan))
    if (step == glance || step == switch_off) plain.push_back(step);
  ASSERT_EQ(plain, (std::vector<bb::StepId>{switch_off, glance}));

  const solution::SolutionPlan solution = solution::extract_solution(plan);
  EXPECT_EQ(solution::plan_text(task, solution),
            "==>\n"
            "0 glance l1\n"
            "1 switch-off l1\n"
            "root 2 3\n"
            "2 look l1 -> m-look 0\n"
            "3 turn-off l1 -> m-turn-off 1\n"
            "<==\n");
  EXPECT_EQ(solution::validate(task, solution).str(), "valid");
}

// With no method precondition to honour the order is the plain one: the
// same plan without the look expansion's check is not reordered.
TEST(ExtractOrder, WithoutPreconditionStepsTheOrderIsThePlainOne) {
  const bb::PlanningTask task = read_text(kLampsDomain, kOneLamp);
  bb::Plan plan(task);
  const auto expand = make_expand();
  const bb::StepId look = plan.network_steps()[0], off = plan.network_steps()[1];
  expand_by(*expand, plan, off, "m-turn-off");
  expand_by(*expand, plan, look, "m-look");
  const bb::StepId check = static_cast<bb::StepId>(plan.step_count() - 1);
  ASSERT_TRUE(plan.remove_step(check));
  const solution::SolutionPlan solution = solution::extract_solution(plan);
  EXPECT_EQ(solution.steps.size(), 2u);
  EXPECT_EQ(solution.steps[0].action, action(task, "switch-off"));
  EXPECT_EQ(solution.steps[1].action, action(task, "glance"));
  expect_dense_ids(solution);
}

}  // namespace
}  // namespace ipem::plugins::testing

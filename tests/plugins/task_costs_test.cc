// The decomposition costs of HDDL tasks (plugins/heuristics/task_costs.h): the
// fewest primitive steps a task, a method or a network takes, recursion,
// unreachable actions and method preconditions, synthetic subtasks.

#include <gtest/gtest.h>

#include <string_view>

#include "plugins/heuristics/relaxed_costs.h"
#include "plugins/heuristics/task_costs.h"
#include "tests/plugins/plugin_test_support.h"

namespace ipem::plugins::testing {
namespace {

using heuristics::kInfiniteCost;
using heuristics::RelaxedCosts;
using heuristics::TaskDecompositionCosts;

TEST(TaskDecompositionCosts, Transport) {
  const bb::PlanningTask task =
      read_example("transport/domain.hddl", "transport/two-packages.hddl");
  const RelaxedCosts relaxed(task);
  for (const TaskDecompositionCosts& costs :
       {TaskDecompositionCosts(task), TaskDecompositionCosts(task, &relaxed)}) {
    // get-to: m-already-there has no subtasks, so 0; m-drive is one drive
    // and m-drive-via one drive plus get-to (0).
    EXPECT_EQ(costs.min_primitive_steps(compound(task, "get-to")), 0.0);
    EXPECT_EQ(costs.method_min_primitive_steps(method(task, "m-already-there")), 0.0);
    EXPECT_EQ(costs.method_min_primitive_steps(method(task, "m-drive")), 1.0);
    EXPECT_EQ(costs.method_min_primitive_steps(method(task, "m-drive-via")), 1.0);
    // deliver: get-to + pick-up + get-to + drop = 0 + 1 + 0 + 1.
    EXPECT_EQ(costs.min_primitive_steps(compound(task, "deliver")), 2.0);
    EXPECT_EQ(costs.method_min_primitive_steps(method(task, "m-deliver")), 2.0);
    // The :htn: two deliveries and a get-to.
    EXPECT_EQ(costs.network_min_primitive_steps(task.problem.htn), 4.0);
    EXPECT_EQ(costs.primitive_steps(action(task, "drive")), 1.0);
    // Method preconditions are bookkeeping, not steps of the solution.
    const auto check = blackboard::method_precondition_action(task.domain, method(task, "m-drive"));
    ASSERT_TRUE(check.has_value());
    EXPECT_EQ(costs.primitive_steps(*check), 0.0);
  }
}

// climb terminates through m-climb-last and recurses through
// m-climb-step; loop only recurses; blocked needs break-seal, whose
// precondition nothing makes; wait's method has such a precondition.
constexpr std::string_view kStairsDomain = R"(
(define (domain stairs)
  (:requirements :typing :hierarchy)
  (:types spot)
  (:predicates (at ?s - spot) (next ?a ?b - spot) (sealed))
  (:task climb :parameters (?to - spot))
  (:task loop :parameters ())
  (:task blocked :parameters ())
  (:task wait :parameters (?s - spot))
  (:method m-climb-step :parameters (?from ?via ?to - spot) :task (climb ?to)
    :ordered-subtasks (and (step ?from ?via) (climb ?to)))
  (:method m-climb-last :parameters (?from ?to - spot) :task (climb ?to)
    :ordered-subtasks (and (step ?from ?to) (rest ?to)))
  (:method m-loop :parameters () :task (loop) :subtasks (loop))
  (:method m-blocked :parameters (?s - spot) :task (blocked)
    :ordered-subtasks (and (break-seal) (climb ?s)))
  (:method m-wait :parameters (?s - spot) :task (wait ?s) :precondition (sealed)
    :subtasks (rest ?s))
  (:action step :parameters (?from ?to - spot)
    :precondition (and (at ?from) (next ?from ?to)) :effect (and (at ?to) (not (at ?from))))
  (:action rest :parameters (?s - spot) :precondition (at ?s) :effect ())
  (:action break-seal :parameters () :precondition (sealed) :effect ()))
)";

constexpr std::string_view kStairsProblem = R"(
(define (problem three-steps) (:domain stairs)
  (:objects s1 s2 s3 - spot)
  (:htn :parameters () :subtasks (climb s3))
  (:init (at s1) (next s1 s2) (next s2 s3)))
)";

TEST(TaskDecompositionCosts, ARecursiveTaskGetsItsCheapestFiniteDecomposition) {
  const bb::PlanningTask task = read_text(kStairsDomain, kStairsProblem);
  const TaskDecompositionCosts costs(task);
  EXPECT_EQ(costs.method_min_primitive_steps(method(task, "m-climb-last")), 2.0);
  EXPECT_EQ(costs.min_primitive_steps(compound(task, "climb")), 2.0);
  EXPECT_EQ(costs.method_min_primitive_steps(method(task, "m-climb-step")), 3.0);
  EXPECT_EQ(costs.min_primitive_steps(compound(task, "loop")), kInfiniteCost);
  EXPECT_EQ(costs.method_min_primitive_steps(method(task, "m-loop")), kInfiniteCost);
  // Without reachability, preconditions do not count.
  EXPECT_EQ(costs.min_primitive_steps(compound(task, "blocked")), 3.0);
  EXPECT_EQ(costs.min_primitive_steps(compound(task, "wait")), 1.0);
  EXPECT_EQ(costs.network_min_primitive_steps(task.problem.htn), 2.0);
  EXPECT_EQ(costs.min_primitive_steps(static_cast<bb::CompoundTaskId>(task.domain.tasks.size())),
            kInfiniteCost);
}

TEST(TaskDecompositionCosts, UnreachableActionsAndPreconditionsMakeMethodsInfinite) {
  const bb::PlanningTask task = read_text(kStairsDomain, kStairsProblem);
  const RelaxedCosts relaxed(task);
  const TaskDecompositionCosts costs(task, &relaxed);
  EXPECT_EQ(costs.primitive_steps(action(task, "break-seal")), kInfiniteCost);
  EXPECT_EQ(costs.min_primitive_steps(compound(task, "blocked")), kInfiniteCost);
  EXPECT_EQ(costs.min_primitive_steps(compound(task, "wait")), kInfiniteCost);  // (sealed)
  EXPECT_EQ(costs.min_primitive_steps(compound(task, "climb")), 2.0);
}

TEST(TaskDecompositionCosts, SyntheticSubtasksCostNothing) {
  // A method of loop whose only subtask is a synthetic action: loop then has
  // a decomposition of no real step, unless that action is unreachable.
  bb::PlanningTask task = read_text(kStairsDomain, kStairsProblem);
  const auto check = blackboard::method_precondition_action(task.domain, method(task, "m-wait"));
  ASSERT_TRUE(check.has_value());
  bb::Method bookkeeping = task.domain.methods[method(task, "m-loop")];
  bookkeeping.name = task.domain.symbols.intern("m-loop-out");
  bookkeeping.network.subtasks = {
      bb::Subtask{0, bb::TaskCall{bb::TaskCall::Kind::kPrimitive, *check, {}}}};
  task.domain.methods.push_back(bookkeeping);
  task.domain.tasks[compound(task, "loop")].methods.push_back(
      static_cast<bb::MethodId>(task.domain.methods.size() - 1));
  EXPECT_EQ(TaskDecompositionCosts(task).min_primitive_steps(compound(task, "loop")), 0.0);
  const RelaxedCosts relaxed(task);
  EXPECT_EQ(TaskDecompositionCosts(task, &relaxed).min_primitive_steps(compound(task, "loop")),
            kInfiniteCost);
}

}  // namespace
}  // namespace ipem::plugins::testing

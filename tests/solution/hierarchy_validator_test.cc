// The hierarchical validator: plans that refine the initial task network,
// and plans broken in each way the rules name, with their exact verdicts.
#include <gtest/gtest.h>

#include "pddl/reader.h"
#include "tests/solution/solution_test_support.h"

namespace ipem::solution {
namespace {

using namespace testing;
namespace bb = ipem::blackboard;

// `text` with the first occurrence of `from` replaced by `to`.
std::string edited(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

std::string two_packages_plan() {
  return pddl::read_text_file(plan_file("transport/two-packages.plan"));
}

TEST(HierarchyValidator, AcceptsTheExamplePlans) {
  EXPECT_EQ(verdict_of_file(two_packages(), "transport/two-packages.plan"), "valid");
  EXPECT_EQ(verdict_of_file(two_packages(), "transport/two-packages-top.plan"), "valid");
  EXPECT_EQ(verdict_of_file(sandy(), "dinner/sandy.plan"), "valid");
}

TEST(HierarchyValidator, RootsMustFollowTheInitialNetworksOrdering) {
  EXPECT_EQ(verdict_of_file(two_packages(), "transport/two-packages-unordered.plan"),
            "plan is not valid: ordering (< first second) of the initial task network is "
            "violated: task 10 (deliver crate harbour) ends at step 8, but task 11 (deliver barrel "
            "depot) starts at step 1");
}

TEST(HierarchyValidator, RefusesBrokenTreeStructure) {
  const bb::PlanningTask task = two_packages();
  const std::string plan = two_packages_plan();
  EXPECT_EQ(verdict(task, edited(plan, "root", "99 drive truck1 depot market\nroot")),
            "plan is not valid: step 9 (drive truck1 depot market) [id 99] belongs to no task of "
            "the decomposition");
  EXPECT_EQ(verdict(task, edited(plan, "<==", "30 get-to truck1 depot -> m-already-there\n<==")),
            "plan is not valid: task 30 (get-to truck1 depot) is not below any root task");
  EXPECT_EQ(verdict(task, edited(plan, "m-deliver 14 5", "m-deliver 11 5")),
            "plan is not valid: task 11 (get-to truck1 depot) is a child of both task 8 (deliver "
            "crate harbour) and task 9 (deliver barrel depot)");
  EXPECT_EQ(verdict(task, edited(plan, "root 8 9 10", "root 8 9 10 8")),
            "plan is not valid: task 8 (deliver crate harbour) is listed twice among the roots");
  EXPECT_EQ(verdict(task, edited(plan, "root 8 9 10", "root 8 9 10 11")),
            "plan is not valid: task 11 (get-to truck1 depot) is a root and also a child of task 8 "
            "(deliver crate harbour)");
  EXPECT_EQ(verdict(task, edited(plan, "m-drive-via 1 13", "m-drive-via 1 1")),
            "plan is not valid: task 12 (get-to truck1 harbour) lists step 2 (drive truck1 depot "
            "market) [id 1] twice");
}

TEST(HierarchyValidator, RefusesHandBuiltTreesNoReaderWouldProduce) {
  const bb::PlanningTask task = two_packages();
  const SolutionPlan good = read_plan(task, two_packages_plan());
  const bb::CompoundTaskId get_to = good.decompositions[2].task;
  const bb::MethodId already_there = good.decompositions[2].method;

  SolutionPlan cycle = good;
  cycle.decompositions.push_back({40, get_to, good.decompositions[2].args, already_there, {41}});
  cycle.decompositions.push_back({41, get_to, good.decompositions[2].args, already_there, {40}});
  EXPECT_EQ(
      validate(task, cycle).str(),
      "plan is not valid: decomposition cycle: task 40 (get-to truck1 depot) is below itself");

  SolutionPlan twice = good;
  twice.decompositions[2].id = 3;
  EXPECT_EQ(validate(task, twice).str(),
            "plan is not valid: id 3 is used by both step 4 (drop truck1 harbour crate) [id 3] and "
            "task 3 (get-to truck1 depot)");

  SolutionPlan missing_root = good;
  missing_root.roots.push_back(77);
  EXPECT_EQ(validate(task, missing_root).str(),
            "plan is not valid: root 77 is not a task of the plan");

  SolutionPlan missing_child = good;
  missing_child.decompositions[0].children.push_back(77);
  EXPECT_EQ(validate(task, missing_child).str(),
            "plan is not valid: task 8 (deliver crate harbour) has child 77, which is not a task "
            "of the plan");

  SolutionPlan no_method = good;
  no_method.decompositions[0].method = 99;
  EXPECT_EQ(validate(task, no_method).str(),
            "plan is not valid: task 8 names no method of the domain (method id 99)");

  SolutionPlan wrong_type = good;
  wrong_type.decompositions[0].args[0] = good.steps[0].args[0];  // truck1
  EXPECT_EQ(validate(task, wrong_type).str(),
            "plan is not valid: task 8 (deliver truck1 harbour): argument truck1 does not fit ?p "
            "- package of task deliver");
}

TEST(HierarchyValidator, RefusesDecompositionsThatDoNotMatchTheirMethod) {
  const bb::PlanningTask task = two_packages();
  const std::string plan = two_packages_plan();
  EXPECT_EQ(verdict(task, edited(edited(plan, "root 8 9 10", "root 8 9"),
                                 "10 get-to truck1 depot -> m-already-there\n", "")),
            "plan is not valid: the initial task network has 3 subtasks, but the plan has 2 roots");
  EXPECT_EQ(verdict(task, edited(plan, "10 get-to truck1 depot -> m-already-there",
                                 "10 get-to truck1 depot -> m-deliver")),
            "plan is not valid: task 10 (get-to truck1 depot): method m-deliver decomposes "
            "deliver, not get-to");
  EXPECT_EQ(verdict(task, edited(plan, "10 get-to truck1 depot -> m-already-there",
                                 "10 get-to truck1 depot -> m-drive")),
            "plan is not valid: task 10 (get-to truck1 depot): method m-drive has 1 subtask, but "
            "the task has 0 children");
  EXPECT_EQ(verdict(task, edited(plan, "13 get-to truck1 harbour", "13 get-to truck1 market")),
            "plan is not valid: task 12 (get-to truck1 harbour): no subtask of method m-drive-via "
            "matches task 13 (get-to truck1 market) (with ?t = truck1, ?from = depot, ?via = "
            "market, ?to = harbour)");
  // Reaching market from harbour "via market" breaks (not (= ?via ?to)).
  EXPECT_EQ(verdict(task, edited(edited(plan, "14 get-to truck1 market -> m-drive 4",
                                        "14 get-to truck1 market -> m-drive-via 4 16"),
                                 "<==", "16 get-to truck1 market -> m-already-there\n<==")),
            "plan is not valid: task 14 (get-to truck1 market): constraint (not (= market "
            "market)) of method m-drive-via does not hold");
}

TEST(HierarchyValidator, ConstraintsOfTheInitialNetwork) {
  const std::string problem =
      edited(pddl::read_text_file(domain_file("transport/two-packages.hddl")), ":constraints ()",
             ":constraints (not (= ?t truck1))");
  const bb::PlanningTask task = pddl::read_strings(
      pddl::read_text_file(domain_file("transport/domain.hddl")), problem, "d.hddl", "p.hddl");
  EXPECT_EQ(verdict(task, two_packages_plan()),
            "plan is not valid: constraint (not (= truck1 truck1)) of the initial task network "
            "does not hold");
}

TEST(HierarchyValidator, MethodTasksWithConstantsAndPartialOrders) {
  const bb::PlanningTask task = sandy();
  const std::string plan = pddl::read_text_file(plan_file("dinner/sandy.plan"));
  EXPECT_EQ(verdict(task, edited(plan, "-> m-get-pizza", "-> m-get-fondue")),
            "plan is not valid: task 5 (get pizza): argument 1 is pizza, but the task of method "
            "m-get-fondue is (get fondue)");
  // The children of a partially ordered method may be listed in any order.
  EXPECT_EQ(verdict(task,
                    "==>\n0 ask sandy fondue\n1 reserve chalet\n2 dress-up\n3 go home chalet\n"
                    "4 order-formal chalet fondue\n5 dine sandy fondue\nroot 6\n"
                    "6 dinner-with sandy -> m-dinner-with 5 7 0\n"
                    "7 get fondue -> m-get-fondue 3 2 4 1\n<==\n"),
            "valid");
  // The information variable of `ask` is an ordinary argument once ground.
  EXPECT_EQ(verdict(task, edited(plan, "0 ask sandy pizza", "0 ask sandy fondue")),
            "plan is not valid: step 4 (dine sandy pizza) [id 3]: precondition (likes sandy "
            "pizza) does not hold");
  EXPECT_EQ(verdict(task, edited(edited(plan, "3 dine sandy pizza\n", ""), "0 5 3", "0 5")),
            "plan is not valid: goal (dined-with sandy) does not hold at the end of the plan");
}

// Orderings, preconditions and tasks without steps, in a domain made for
// them: m-room tidies before it sweeps, m-room-done needs the room clean
// already, m-room-after (with a step) and m-room-later (without) need some
// other room clean; m-mop is for wet rooms only (the kitchen).
constexpr const char* kChoresDomain = R"(
(define (domain chores)
  (:requirements :typing :hierarchy :negative-preconditions :method-preconditions :equality)
  (:types wet - room)
  (:predicates (clean ?r - room) (tidy ?r - room))
  (:task do-room :parameters (?r - room))
  (:task do-two :parameters ())
  (:method m-room :parameters (?r - room) :task (do-room ?r)
    :subtasks (and (a (tidy-up ?r)) (b (sweep ?r))) :ordering (< a b))
  (:method m-room-done :parameters (?r - room) :task (do-room ?r)
    :precondition (clean ?r) :subtasks ())
  (:method m-room-after :parameters (?r - room ?other - room) :task (do-room ?r)
    :precondition (and (clean ?other) (not (= ?r ?other))) :subtasks (sweep ?r))
  (:method m-room-later :parameters (?r - room ?other - room) :task (do-room ?r)
    :precondition (and (clean ?other) (not (= ?r ?other))) :subtasks ())
  (:method m-mop :parameters (?r - wet) :task (do-room ?r) :subtasks (sweep ?r))
  (:method m-two :parameters (?x - room ?y - room) :task (do-two)
    :subtasks (and (x (do-room ?x)) (y (do-room ?y))) :ordering (< x y)
    :constraints (not (= ?x ?y)))
  (:action tidy-up :parameters (?r - room) :effect (tidy ?r))
  (:action sweep :parameters (?r - room) :precondition (not (clean ?r)) :effect (clean ?r)))
)";

bb::PlanningTask chores(const std::string& htn) {
  return pddl::read_strings(
      kChoresDomain,
      "(define (problem p) (:domain chores) (:objects kitchen - wet hall - room)"
      " (:htn " +
          htn + ") (:init))",
      "chores.hddl", "p.hddl");
}

const std::string kTwoRooms =
    "==>\n0 tidy-up kitchen\n1 sweep kitchen\n2 sweep hall\nroot 3\n3 do-two -> m-two 4 5\n"
    "4 do-room kitchen -> m-room 0 1\n5 do-room hall -> m-room-after 2\n<==\n";

TEST(HierarchyValidator, OrderingsInsideMethods) {
  const bb::PlanningTask task = chores(":subtasks (t (do-two))");
  EXPECT_EQ(verdict(task, kTwoRooms), "valid");
  EXPECT_EQ(verdict(task, edited(kTwoRooms, "m-two 4 5", "m-two 5 4")), "valid");
  EXPECT_EQ(verdict(task, edited(edited(kTwoRooms, "0 tidy-up kitchen\n1 sweep kitchen",
                                        "0 sweep kitchen\n1 tidy-up kitchen"),
                                 "m-room 0 1", "m-room 1 0")),
            "plan is not valid: task 4 (do-room kitchen): ordering (< a b) of method m-room is "
            "violated: step 2 (tidy-up kitchen) [id 1] ends at step 2, but step 1 (sweep kitchen) "
            "[id 0] starts at step 1");
  // Interleaved rooms: neither room can be m-two's ?x.
  EXPECT_EQ(verdict(task,
                    "==>\n0 tidy-up kitchen\n1 sweep hall\n2 sweep kitchen\nroot 3\n"
                    "3 do-two -> m-two 4 5\n4 do-room kitchen -> m-room 0 2\n"
                    "5 do-room hall -> m-room-after 1\n<==\n"),
            "plan is not valid: task 3 (do-two): ordering (< x y) of method m-two is violated: "
            "task 4 (do-room kitchen) ends at step 3, but task 5 (do-room hall) starts at step 2");
}

TEST(HierarchyValidator, ConstraintsAndChildrenOfMethods) {
  const bb::PlanningTask task = chores(":subtasks (t (do-two))");
  EXPECT_EQ(verdict(task, edited(edited(kTwoRooms, "5 do-room hall -> m-room-after 2",
                                        "5 do-room kitchen -> m-room-done"),
                                 "2 sweep hall\n", "")),
            "plan is not valid: task 3 (do-two): constraint (not (= kitchen kitchen)) of method "
            "m-two does not hold");
  EXPECT_EQ(verdict(task, edited(kTwoRooms, "-> m-room-after 2", "-> m-room-done 2")),
            "plan is not valid: task 5 (do-room hall): method m-room-done has 0 subtasks, but the "
            "task has 1 child");
  EXPECT_EQ(verdict(task, edited(edited(kTwoRooms, "m-two 4 5", "m-two 4 2"),
                                 "5 do-room hall -> m-room-after 2\n", "")),
            "plan is not valid: task 3 (do-two): no subtask of method m-two matches step 3 (sweep "
            "hall) [id 2] (with ?x = kitchen)");
  EXPECT_EQ(verdict(task, edited(kTwoRooms, "m-room-after 2", "m-mop 2")),
            "plan is not valid: task 5 (do-room hall): argument hall does not fit ?r - wet of "
            "method m-mop");
  EXPECT_EQ(verdict(task, edited(kTwoRooms, "4 do-room kitchen -> m-room 0 1",
                                 "4 do-room kitchen -> m-two 0 1")),
            "plan is not valid: task 4 (do-room kitchen): method m-two decomposes do-two, not "
            "do-room");
}

// The roots must fit the :htn subtasks under one binding of its parameters.
TEST(HierarchyValidator, RootsShareOneBindingOfTheNetworksParameters) {
  const bb::PlanningTask task =
      chores(":parameters (?r - room) :subtasks (and (t1 (do-room ?r)) (t2 (do-room ?r)))");
  const std::string plan =
      "==>\n0 tidy-up kitchen\n1 sweep kitchen\n2 sweep hall\nroot 3 4\n"
      "3 do-room kitchen -> m-room 0 1\n4 do-room hall -> m-room-after 2\n<==\n";
  EXPECT_EQ(verdict(task, plan),
            "plan is not valid: no subtask of the initial task network matches task 4 (do-room "
            "hall) (with ?r = kitchen)");
  EXPECT_EQ(verdict(task, edited(edited(plan, "4 do-room hall -> m-room-after 2",
                                        "4 do-room kitchen -> m-room-done"),
                                 "2 sweep hall\n", "")),
            "valid");
}

TEST(HierarchyValidator, MethodPreconditionsHoldBeforeTheFirstStepBelow) {
  const bb::PlanningTask task = chores(":subtasks (t (do-two))");
  // m-room-after needs a room other than hall clean before hall is swept.
  EXPECT_EQ(verdict(task,
                    "==>\n0 sweep hall\n1 tidy-up kitchen\n2 sweep kitchen\nroot 3\n"
                    "3 do-two -> m-two 4 5\n4 do-room hall -> m-room-after 0\n"
                    "5 do-room kitchen -> m-room 1 2\n<==\n"),
            "plan is not valid: task 4 (do-room hall): the precondition of method m-room-after "
            "holds before step 1 for no value of ?other");
}

TEST(HierarchyValidator, TasksWithoutStepsTakeAStateTheirOrderingsAllow) {
  // hall comes after kitchen in m-two, so it sits in the state after step 2,
  // where hall is not clean.
  const bb::PlanningTask two = chores(":subtasks (t (do-two))");
  EXPECT_EQ(verdict(two,
                    "==>\n0 tidy-up kitchen\n1 sweep kitchen\nroot 3\n3 do-two -> m-two 4 5\n"
                    "4 do-room kitchen -> m-room 0 1\n5 do-room hall -> m-room-done\n<==\n"),
            "plan is not valid: task 3 (do-two): task 5 (do-room hall) has no steps and does not "
            "fit in the state after step 2: precondition (clean hall) of method m-room-done does "
            "not hold in the state after step 2");
  // Unordered, the task without steps may wait for the state where the
  // kitchen is clean.
  const bb::PlanningTask unordered =
      chores(":subtasks (and (t1 (do-room kitchen)) (t2 (do-room kitchen)))");
  const std::string plan =
      "==>\n0 tidy-up kitchen\n1 sweep kitchen\nroot 2 3\n2 do-room kitchen -> m-room 0 1\n"
      "3 do-room kitchen -> m-room-done\n<==\n";
  EXPECT_EQ(verdict(unordered, plan), "valid");
  // Ordered first, it has only the initial state.
  const bb::PlanningTask ordered =
      chores(":subtasks (and (t1 (do-room hall)) (t2 (do-room kitchen))) :ordering (< t2 t1)");
  EXPECT_EQ(verdict(ordered,
                    "==>\n0 tidy-up hall\n1 sweep hall\nroot 2 3\n2 do-room hall -> m-room 0 1\n"
                    "3 do-room kitchen -> m-room-done\n<==\n"),
            "plan is not valid: task 3 (do-room kitchen) has no steps and does not fit in the "
            "initial state: precondition (clean kitchen) of method m-room-done does not hold in "
            "the initial state");
  // A precondition over a parameter no task argument fixes.
  const bb::PlanningTask later =
      chores(":subtasks (and (t1 (do-room kitchen)) (t2 (do-room hall)))");
  const std::string hall_later =
      "==>\n0 tidy-up kitchen\n1 sweep kitchen\nroot 2 3\n2 do-room kitchen -> m-room 0 1\n"
      "3 do-room hall -> m-room-later\n<==\n";
  EXPECT_EQ(verdict(later, hall_later), "valid");
  const bb::PlanningTask hall_first =
      chores(":subtasks (and (t1 (do-room kitchen)) (t2 (do-room hall))) :ordering (< t2 t1)");
  EXPECT_EQ(verdict(hall_first, hall_later),
            "plan is not valid: task 3 (do-room hall) has no steps and does not fit in the initial "
            "state: the precondition of method m-room-later holds in the initial state for no "
            "value of ?other");
  // An empty plan: both tasks sit in the initial state.
  const bb::PlanningTask clean = pddl::read_strings(
      kChoresDomain,
      "(define (problem p) (:domain chores) (:objects kitchen - wet hall - room)"
      " (:htn :subtasks (and (t1 (do-room hall)) (t2 (do-room kitchen)))) (:init (clean hall)))");
  EXPECT_EQ(verdict(clean,
                    "==>\nroot 1 2\n1 do-room hall -> m-room-done\n"
                    "2 do-room kitchen -> m-room-done\n<==\n"),
            "plan is not valid: task 2 (do-room kitchen) has no steps and does not fit in the "
            "initial state: precondition (clean kitchen) of method m-room-done does not hold in "
            "the initial state");
}

}  // namespace
}  // namespace ipem::solution

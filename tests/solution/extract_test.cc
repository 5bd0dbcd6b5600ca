// Extracting ground solutions from partial plans built through Plan's API,
// and checking that the validator accepts what comes out.
#include "solution/extract.h"

#include <gtest/gtest.h>

#include "solution/plan_writer.h"
#include "solution/validator.h"
#include "tests/solution/plan_building.h"
#include "tests/solution/solution_test_support.h"

namespace ipem::solution {
namespace {

using namespace testing;
namespace bb = ipem::blackboard;

std::string message_of(const std::function<void()>& extract) {
  try {
    extract();
  } catch (const ExtractionError& e) {
    return e.what();
  }
  return "<no ExtractionError>";
}

// Move preconditions: (on ?b ?from) (clear ?b) (clear ?to); effects:
// (on ?b ?to) (clear ?from) (not (on ?b ?from)) (not (clear ?to)).
constexpr std::uint32_t kOnFrom = 0, kClearBlock = 1, kClearTo = 2;
constexpr std::uint32_t kOnTo = 0, kClearFrom = 1;

class BlocksExtractionTest : public ::testing::Test {
 protected:
  bb::CwdFactId fact(const std::string& predicate, std::vector<std::string> args) const {
    bb::GroundAtom atom{build_.index(task_.domain.predicates, predicate), {}};
    for (const std::string& a : args) atom.args.push_back(build_.object(a));
    return *plan_.find_cwd_fact(atom);
  }
  void range(bb::StepId producer, std::uint32_t effect, bb::StepId consumer, std::uint32_t pre) {
    EXPECT_TRUE(plan_.add_range(producer, effect, consumer, pre).has_value());
  }

  bb::PlanningTask task_ = sussman();
  bb::Plan plan_{task_};
  PlanBuilder build_{plan_};
};

// BEGIN -> three moves with ranges -> END; two arguments are left to the
// ranges' codesignations, and the steps are added out of execution order.
TEST_F(BlocksExtractionTest, GroundsAndLinearizesTheSussmanPlan) {
  const bb::StepId third = build_.primitive("move", {"a", kFresh, "b"});
  const bb::StepId second = build_.primitive("move", {"b", "t2", "c"});
  const bb::StepId first = build_.primitive("move", {"c", "a", kFresh});
  range(bb::kBeginStep, fact("on", {"c", "a"}), first, kOnFrom);
  range(bb::kBeginStep, fact("clear", {"t3"}), first, kClearTo);
  range(bb::kBeginStep, fact("on", {"a", "t1"}), third, kOnFrom);
  range(first, kClearFrom, third, kClearBlock);
  range(bb::kBeginStep, fact("clear", {"b"}), second, kClearBlock);
  range(bb::kBeginStep, fact("clear", {"b"}), third, kClearTo);
  range(second, kOnTo, bb::kEndStep, 1);
  range(third, kOnTo, bb::kEndStep, 0);
  build_.order(first, second);  // c must leave a before b covers c
  build_.order(second, third);  // a must not cover b before b moves

  const SolutionPlan solution = extract_solution(plan_);
  EXPECT_EQ(plan_text(task_, solution),
            "(move c a t3)\n(move b t2 c)\n(move a t1 b)\n; cost = 3 (unit cost)\n");
  EXPECT_EQ(validate(task_, solution).str(), "valid");
}

// Unordered steps come out smallest step id first.
TEST(Extraction, ParallelStepsFollowTheDeterministicLinearization) {
  const bb::PlanningTask task = load("blocks/domain.pddl", "blocks/figure1.pddl");
  bb::Plan plan(task);
  PlanBuilder build(plan);
  build.primitive("move", {"u2", "t5", "r1"});
  build.primitive("move", {"a", "b", "c"});
  const SolutionPlan solution = extract_solution(plan);
  EXPECT_EQ(plan_text(task, solution), "(move u2 t5 r1)\n(move a b c)\n; cost = 2 (unit cost)\n");
  EXPECT_EQ(validate(task, solution).str(), "valid");
}

TEST(Extraction, TheEmptyPlan) {
  const bb::PlanningTask task = sussman();
  const bb::Plan plan(task);
  const SolutionPlan solution = extract_solution(plan);
  EXPECT_EQ(solution, SolutionPlan{});
  EXPECT_EQ(validate(task, solution).str(),
            "plan is not valid: goal (on a b) does not hold at the end of the plan");
}

TEST(Extraction, RefusesAPlanWithoutAGrounding) {
  const bb::PlanningTask task = sussman();
  bb::Plan plan(task);
  PlanBuilder build(plan);
  std::vector<bb::VarId> destinations;
  for (int i = 0; i < 3; ++i) {
    const bb::StepId step = build.primitive("move", {"c", "a", kFresh});
    destinations.push_back(plan.args(step)[2]);
    for (const char* other : {"b", "t3"})
      ASSERT_TRUE(plan.separate(destinations.back(), build.object(other)));
  }
  for (int i = 0; i < 3; ++i)
    ASSERT_TRUE(plan.separate(destinations[i], destinations[(i + 1) % 3]));
  EXPECT_EQ(
      message_of([&] { extract_solution(plan); }).rfind("no grounding keeps every separation", 0),
      0u);
}

class TransportExtractionTest : public ::testing::Test {
 protected:
  bb::PlanningTask task_ = two_packages();
  bb::Plan plan_{task_};
  PlanBuilder build_{plan_};
};

TEST_F(TransportExtractionTest, RefusesUnexpandedCompoundSteps) {
  EXPECT_EQ(message_of([&] { extract_solution(plan_); }),
            "step s2 deliver(crate, harbour) is a compound task that was never expanded");
}

// The whole decomposition of the example plan, built step by step. The
// truck is left to grounding: every step of the first delivery shares one
// unbound variable, and the :htn parameter ?t is never bound.
TEST_F(TransportExtractionTest, ExtractsTheDecompositionInIpcNumbering) {
  const std::span<const bb::StepId> network = plan_.network_steps();
  ASSERT_EQ(network.size(), 3u);
  const bb::StepId first = network[0], second = network[1], park = network[2];

  const bb::StepId reach = build_.compound("get-to", {kFresh, "depot"});
  const bb::VarId truck = plan_.args(reach)[0];
  const bb::StepId load = build_.primitive("pick-up", {truck, "depot", "crate"});
  const bb::StepId carry = build_.compound("get-to", {truck, "harbour"});
  const bb::StepId unload = build_.primitive("drop", {truck, "harbour", "crate"});
  build_.expand(first, "m-deliver", {reach, load, carry, unload});
  build_.expand(reach, "m-already-there", {});
  const bb::StepId to_market = build_.primitive("drive", {truck, "depot", "market"});
  const bb::StepId rest = build_.compound("get-to", {truck, "harbour"});
  build_.expand(carry, "m-drive-via", {to_market, rest});
  build_.expand(rest, "m-drive", {build_.primitive("drive", {truck, "market", "harbour"})});

  const bb::StepId reach2 = build_.compound("get-to", {"truck1", "market"});
  const bb::StepId load2 = build_.primitive("pick-up", {"truck1", "market", "barrel"});
  const bb::StepId carry2 = build_.compound("get-to", {"truck1", "depot"});
  const bb::StepId unload2 = build_.primitive("drop", {"truck1", "depot", "barrel"});
  build_.expand(second, "m-deliver", {reach2, load2, carry2, unload2});
  build_.expand(reach2, "m-drive", {build_.primitive("drive", {"truck1", "harbour", "market"})});
  build_.expand(carry2, "m-drive", {build_.primitive("drive", {"truck1", "market", "depot"})});
  build_.expand(park, "m-already-there", {});

  const SolutionPlan solution = extract_solution(plan_);
  EXPECT_EQ(plan_text(task_, solution),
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
  EXPECT_EQ(validate(task_, solution).str(), "valid");
}

// The decomposition must still reach every step it names: removing a
// compound child or a primitive one after the expansion breaks it.
TEST_F(TransportExtractionTest, RefusesACompoundChildRemovedUnexpanded) {
  const std::span<const bb::StepId> network = plan_.network_steps();
  const bb::StepId reach = build_.compound("get-to", {"truck1", "depot"});
  const bb::StepId load = build_.primitive("pick-up", {"truck1", "depot", "crate"});
  const bb::StepId carry = build_.compound("get-to", {"truck1", "harbour"});
  const bb::StepId unload = build_.primitive("drop", {"truck1", "harbour", "crate"});
  const bb::StepId second = network[1], park = network[2];
  build_.expand(network[0], "m-deliver", {reach, load, carry, unload});
  for (bb::StepId step : {reach, carry, second, park}) ASSERT_TRUE(plan_.remove_step(step));
  EXPECT_EQ(message_of([&] { extract_solution(plan_); }),
            "compound step s" + std::to_string(reach) + " " + plan_.step_name(reach) +
                " was removed without being expanded");
}

TEST_F(TransportExtractionTest, RefusesAPrimitiveChildNoLongerInThePlan) {
  const std::span<const bb::StepId> network = plan_.network_steps();
  const bb::StepId reach = build_.compound("get-to", {"truck1", "depot"});
  const bb::StepId load = build_.primitive("pick-up", {"truck1", "depot", "crate"});
  const bb::StepId carry = build_.compound("get-to", {"truck1", "harbour"});
  const bb::StepId unload = build_.primitive("drop", {"truck1", "harbour", "crate"});
  const bb::StepId second = network[1], park = network[2];
  build_.expand(network[0], "m-deliver", {reach, load, carry, unload});
  build_.expand(reach, "m-already-there", {});
  build_.expand(carry, "m-drive", {build_.primitive("drive", {"truck1", "depot", "harbour"})});
  for (bb::StepId step : {load, second, park}) ASSERT_TRUE(plan_.remove_step(step));
  EXPECT_EQ(message_of([&] { extract_solution(plan_); }),
            "step s" + std::to_string(load) + " " + plan_.step_name(load) +
                " of the decomposition is no longer in the plan");
}

}  // namespace
}  // namespace ipem::solution

// Extraction of plans whose negative preconditions BEGIN supports under the
// closed world: the range's separations alone do not keep its atom out of
// the world once two argument positions are open, so the grounding must.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pddl/reader.h"
#include "solution/extract.h"
#include "solution/plan_writer.h"
#include "solution/validator.h"
#include "tests/solution/plan_building.h"

namespace ipem::solution {
namespace {

using namespace testing;
using ::testing::HasSubstr;
using ::testing::StartsWith;
namespace bb = ipem::blackboard;

constexpr const char* kGridDomain = R"(
(define (domain grid)
  (:requirements :typing :negative-preconditions)
  (:types cell)
  (:predicates (blocked ?a ?b - cell) (done))
  (:action mark
    :parameters (?a ?b - cell)
    :precondition (not (blocked ?a ?b))
    :effect (done))
  (:action stay
    :parameters (?a - cell)
    :precondition (not (blocked ?a ?a))
    :effect (done)))
)";

// Every pair from c1 is blocked, and c2 -> c1: mark can only take (c2 c2),
// (c2 c3) or a pair from c3.
constexpr const char* kThreeCells = R"(
(define (problem three)
  (:domain grid)
  (:objects c1 c2 c3 - cell)
  (:init (blocked c1 c1) (blocked c1 c2) (blocked c1 c3) (blocked c2 c1))
  (:goal (done)))
)";

constexpr const char* kAllBlocked = R"(
(define (problem all-blocked)
  (:domain grid)
  (:objects c1 c2 - cell)
  (:init (blocked c1 c1) (blocked c1 c2) (blocked c2 c1) (blocked c2 c2))
  (:goal (done)))
)";

std::string message_of(const std::function<void()>& extract) {
  try {
    extract();
  } catch (const ExtractionError& e) {
    return e.what();
  }
  return "<no ExtractionError>";
}

class ClosedWorldExtractionTest : public ::testing::Test {
 protected:
  explicit ClosedWorldExtractionTest(const char* problem = kThreeCells)
      : task_(pddl::read_strings(kGridDomain, problem)) {}

  // A step of `action` that achieves the goal, its negative precondition
  // supported by BEGIN while the blocked facts are out of the world; they
  // come back afterwards (as execution monitoring may put facts back), so
  // the range never separated its arguments from any of them and every
  // fact leaves both positions open.
  bb::StepId step_with_late_facts(const std::string& action,
                                  const std::vector<PlanBuilder::Arg>& args) {
    const bb::StepId step = build_.primitive(action, args);
    EXPECT_TRUE(plan_.add_range(step, 0, bb::kEndStep, 0).has_value());
    const std::vector<bb::GroundAtom> facts = blocked_facts();
    for (const bb::GroundAtom& fact : facts) EXPECT_TRUE(plan_.remove_cwd_fact(fact));
    range_ = plan_.add_closed_world_range(step, 0).value_or(bb::RangeId{999});
    for (const bb::GroundAtom& fact : facts) EXPECT_TRUE(plan_.add_cwd_fact(fact).has_value());
    return step;
  }

  std::vector<bb::GroundAtom> blocked_facts() const {
    std::vector<bb::GroundAtom> facts;
    for (const bb::GroundAtom& atom : task_.problem.init)
      if (task_.domain.symbols.name(task_.domain.predicates[atom.predicate].name) == "blocked")
        facts.push_back(atom);
    return facts;
  }

  bb::PlanningTask task_;
  bb::Plan plan_{task_};
  PlanBuilder build_{plan_};
  bb::RangeId range_ = 0;
};

// Smallest first would give (mark c1 c1), which is blocked: c1 is ruled out
// for ?a by every ?b, and then c1 for ?b by (blocked c2 c1).
TEST_F(ClosedWorldExtractionTest, AvoidsFactsThatLeaveTwoPositionsOpen) {
  const bb::StepId step = step_with_late_facts("mark", {kFresh, kFresh});
  EXPECT_TRUE(plan_.unsupported_ranges().empty());  // the planner sees no flaw
  for (bb::CwdFactId f = 0; f < plan_.cwd_slot_count(); ++f)
    if (plan_.cwd_fact_alive(f)) {
      EXPECT_EQ(plan_.open_positions(plan_.args(step), f)->size(), 2u);
    }
  const SolutionPlan solution = extract_solution(plan_);
  EXPECT_EQ(plan_text(task_, solution), "(mark c2 c2)\n; cost = 1 (unit cost)\n");
  EXPECT_EQ(validate(task_, solution).str(), "valid");
}

// The range is made while another owner holds ?a = c2, so only (blocked c2
// c1) had an open position (?b != c1 is the range's); withdrawing the
// binding leaves ?a free and (blocked c1 c2), (blocked c1 c3) unguarded.
TEST_F(ClosedWorldExtractionTest, AvoidsFactsKeptApartOnlyByAWithdrawnBinding) {
  const bb::StepId step = build_.primitive("mark", {kFresh, kFresh});
  ASSERT_TRUE(plan_.add_range(step, 0, bb::kEndStep, 0).has_value());
  const bb::VarId a = plan_.args(step)[0];
  const bb::VarId b = plan_.args(step)[1];
  constexpr bb::ConstraintOwner kChooser = 77;
  ASSERT_TRUE(plan_.codesignate(a, build_.object("c2"), kChooser));
  ASSERT_TRUE(plan_.add_closed_world_range(step, 0).has_value());
  ASSERT_TRUE(plan_.withdraw(kChooser));
  EXPECT_FALSE(plan_.bindings().value(a).has_value());
  EXPECT_FALSE(plan_.bindings().can_denote(b, build_.object("c1")));

  const SolutionPlan solution = extract_solution(plan_);
  EXPECT_EQ(plan_text(task_, solution), "(mark c2 c2)\n; cost = 1 (unit cost)\n");
  EXPECT_EQ(validate(task_, solution).str(), "valid");
}

// One class at both positions must take one object at both: (blocked c2
// c1) says nothing about (stay c2).
TEST_F(ClosedWorldExtractionTest, AClassAtTwoPositionsTakesOneObject) {
  step_with_late_facts("stay", {kFresh});
  const SolutionPlan solution = extract_solution(plan_);
  EXPECT_EQ(plan_text(task_, solution), "(stay c2)\n; cost = 1 (unit cost)\n");
  EXPECT_EQ(validate(task_, solution).str(), "valid");
}

// A separation and the range together: ?b != c2 makes ?b the most
// constrained class, so it takes c1 first, and then only c3 is left for ?a.
TEST_F(ClosedWorldExtractionTest, KeepsSeparationsAndRangesTogether) {
  const bb::StepId step = step_with_late_facts("mark", {kFresh, kFresh});
  ASSERT_TRUE(plan_.separate(plan_.args(step)[1], build_.object("c2")));
  const SolutionPlan solution = extract_solution(plan_);
  EXPECT_EQ(plan_text(task_, solution), "(mark c3 c1)\n; cost = 1 (unit cost)\n");
  EXPECT_EQ(validate(task_, solution).str(), "valid");
}

TEST_F(ClosedWorldExtractionTest, ExtractingTwiceGivesTheSameText) {
  step_with_late_facts("mark", {kFresh, kFresh});
  step_with_late_facts("mark", {kFresh, kFresh});
  const std::string first = plan_text(task_, extract_solution(plan_));
  EXPECT_EQ(first, "(mark c2 c2)\n(mark c2 c2)\n; cost = 2 (unit cost)\n");
  EXPECT_EQ(plan_text(task_, extract_solution(plan_)), first);
  // And a plan built the same way from scratch agrees.
  bb::Plan again(task_);
  PlanBuilder build(again);
  for (int i = 0; i < 2; ++i) {
    const bb::StepId step = build.primitive("mark", {kFresh, kFresh});
    ASSERT_TRUE(again.add_range(step, 0, bb::kEndStep, 0).has_value());
  }
  for (const bb::GroundAtom& fact : blocked_facts()) ASSERT_TRUE(again.remove_cwd_fact(fact));
  for (bb::StepId step : {bb::StepId{2}, bb::StepId{3}})
    ASSERT_TRUE(again.add_closed_world_range(step, 0).has_value());
  for (const bb::GroundAtom& fact : blocked_facts()) ASSERT_TRUE(again.add_cwd_fact(fact));
  EXPECT_EQ(plan_text(task_, extract_solution(again)), first);
}

// A fact removed from the world no longer counts: with (blocked c1 c1)
// gone, (mark c1 c1) is fine.
TEST_F(ClosedWorldExtractionTest, OnlyLiveFactsAreAvoided) {
  step_with_late_facts("mark", {kFresh, kFresh});
  ASSERT_TRUE(plan_.remove_cwd_fact(blocked_facts().front()));
  EXPECT_EQ(plan_text(task_, extract_solution(plan_)), "(mark c1 c1)\n; cost = 1 (unit cost)\n");
}

// A negative precondition supported by a step's delete effect is an
// ordinary range: its atom is the deleted one, and nothing is avoided.
TEST(ClosedWorldExtraction, ADeleteEffectSupportIsAnOrdinaryRange) {
  const bb::PlanningTask task = pddl::read_strings(R"(
(define (domain doors)
  (:requirements :typing :negative-preconditions)
  (:types door)
  (:predicates (open ?d - door) (passed ?d - door))
  (:action close
    :parameters (?d - door)
    :precondition (open ?d)
    :effect (not (open ?d)))
  (:action pass-closed
    :parameters (?d - door)
    :precondition (not (open ?d))
    :effect (passed ?d)))
)",
                                                   R"(
(define (problem one)
  (:domain doors)
  (:objects front back - door)
  (:init (open front) (open back))
  (:goal (passed back)))
)");
  bb::Plan plan(task);
  PlanBuilder build(plan);
  const bb::StepId close = build.primitive("close", {kFresh});
  const bb::StepId pass = build.primitive("pass-closed", {kFresh});
  ASSERT_TRUE(plan.add_range(close, 0, pass, 0).has_value());
  ASSERT_TRUE(plan.add_range(pass, 0, bb::kEndStep, 0).has_value());
  const bb::GroundAtom open_back{0, {build.object("back")}};
  ASSERT_TRUE(plan.add_range(bb::kBeginStep, *plan.find_cwd_fact(open_back), close, 0));
  const SolutionPlan solution = extract_solution(plan);
  EXPECT_EQ(plan_text(task, solution),
            "(close back)\n(pass-closed back)\n; cost = 2 (unit cost)\n");
  EXPECT_EQ(validate(task, solution).str(), "valid");
}

class AllBlockedTest : public ClosedWorldExtractionTest {
 protected:
  AllBlockedTest() : ClosedWorldExtractionTest(kAllBlocked) {}
};

TEST_F(AllBlockedTest, RefusesWhenEveryGroundingPutsTheAtomInTheWorld) {
  const bb::StepId step = step_with_late_facts("mark", {kFresh, kFresh});
  const std::string message = message_of([&] { extract_solution(plan_); });
  EXPECT_THAT(message, StartsWith("no grounding keeps every separation and closed-world range "
                                  "among the classes "));
  for (bb::VarId arg : plan_.args(step))
    EXPECT_THAT(message, HasSubstr("?x" + std::to_string(arg) + " (c1 c2)"));
  EXPECT_THAT(message, HasSubstr("; closed-world ranges: r" + std::to_string(range_) +
                                 " not blocked(?x" + std::to_string(plan_.args(step)[0]) + ", ?x" +
                                 std::to_string(plan_.args(step)[1]) + ") of s" +
                                 std::to_string(step) + " mark("));
}

// Both arguments bound: the range's atom is simply in the world.
TEST_F(AllBlockedTest, RefusesAGroundAtomInTheWorld) {
  step_with_late_facts("mark", {"c1", "c2"});
  EXPECT_EQ(plan_.unsupported_ranges(), std::vector<bb::RangeId>{range_});
  EXPECT_EQ(message_of([&] { extract_solution(plan_); }),
            "no grounding: closed-world range r" + std::to_string(range_) +
                " supports not blocked(c1, c2) of s2 mark(c1, c2), but blocked(c1, c2) is in the "
                "world");
}

}  // namespace
}  // namespace ipem::solution

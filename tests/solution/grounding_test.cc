// Grounding codesignation classes: constants, a choice the pairwise store
// cannot make alone, and the refusal when no choice keeps every separation.
#include "solution/grounding.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "solution/extract.h"
#include "tests/solution/plan_building.h"
#include "tests/solution/solution_test_support.h"

namespace ipem::solution {
namespace {

using namespace testing;
using ::testing::HasSubstr;
using ::testing::StartsWith;
namespace bb = ipem::blackboard;

class GroundingTest : public ::testing::Test {
 protected:
  // The ?to variable of a fresh move step, limited to `allowed` by
  // separating it from every other object.
  bb::VarId destination(const std::vector<std::string>& allowed) {
    const bb::StepId step = build_.primitive("move", {kFresh, kFresh, kFresh});
    const bb::VarId to = plan_.args(step)[2];
    for (bb::ObjectId o = 0; o < task_.problem.objects.size(); ++o) {
      if (std::find(allowed.begin(), allowed.end(), object_name(task_, o)) == allowed.end()) {
        EXPECT_TRUE(plan_.separate(to, o));
      }
    }
    return to;
  }
  bb::ObjectId value(const std::unordered_map<bb::VarId, bb::ObjectId>& values, bb::VarId v) const {
    return values.at(plan_.bindings().find(v));
  }

  bb::PlanningTask task_ = sussman();
  bb::Plan plan_{task_};
  PlanBuilder build_{plan_};
};

TEST_F(GroundingTest, BoundClassesKeepTheirConstant) {
  const bb::StepId step = build_.primitive("move", {"c", "a", kFresh});
  const std::vector<bb::VarId> nodes(plan_.args(step).begin(), plan_.args(step).end());
  const auto values = ground_classes(plan_, nodes);
  EXPECT_EQ(value(values, nodes[0]), build_.object("c"));
  EXPECT_EQ(value(values, nodes[1]), build_.object("a"));
  // ?to is separated from c and a by the schema's equalities: b is the
  // smallest object left.
  EXPECT_EQ(value(values, nodes[2]), build_.object("b"));
}

// p may be t1 or t2, q only t1, and p != q: taking the smallest value in
// node order (p = t1) would strand q; the most constrained class goes first.
TEST_F(GroundingTest, SearchesInsteadOfTakingTheFirstValue) {
  const bb::VarId p = destination({"t1", "t2"});
  const bb::VarId q = destination({"t1"});
  ASSERT_TRUE(plan_.separate(p, q));
  const std::vector<bb::VarId> nodes = {p, q};
  const auto values = ground_classes(plan_, nodes);
  EXPECT_EQ(value(values, p), build_.object("t2"));
  EXPECT_EQ(value(values, q), build_.object("t1"));
}

TEST_F(GroundingTest, SeparationsFromBoundClassesRuleTheirObjectOut) {
  const bb::VarId p = destination({"t1", "t2"});
  const bb::VarId bound = destination({"t1", "t2", "t3"});
  ASSERT_TRUE(plan_.codesignate(bound, build_.object("t1")));
  ASSERT_TRUE(plan_.separate(p, bound));
  const std::vector<bb::VarId> nodes = {p};
  EXPECT_EQ(value(ground_classes(plan_, nodes), p), build_.object("t2"));
}

// Three classes limited to {t1, t2}, pairwise separated: the store accepts
// every constraint (it checks pairs), but no grounding exists.
TEST_F(GroundingTest, RefusesWhenNoGroundingKeepsTheSeparations) {
  const bb::VarId x = destination({"t1", "t2"});
  const bb::VarId y = destination({"t1", "t2"});
  const bb::VarId z = destination({"t1", "t2"});
  ASSERT_TRUE(plan_.separate(x, y));
  ASSERT_TRUE(plan_.separate(y, z));
  constexpr bb::ConstraintOwner kLast = 7;
  ASSERT_TRUE(plan_.separate(x, z, kLast));
  const std::vector<bb::VarId> nodes = {x, y, z};
  try {
    ground_classes(plan_, nodes);
    ADD_FAILURE() << "no ExtractionError";
  } catch (const ExtractionError& e) {
    const std::string message = e.what();
    EXPECT_THAT(message, StartsWith("no grounding keeps every separation among the classes "));
    for (bb::VarId v : nodes)
      EXPECT_THAT(message, HasSubstr("?x" + std::to_string(v) + " (t1 t2)"));
  }
  // Every class a live constraint touches is grounded, asked for or not.
  const std::vector<bb::VarId> two = {x, y};
  EXPECT_THROW(ground_classes(plan_, two), ExtractionError);
  // Without x != z, x and z can share an object.
  ASSERT_TRUE(plan_.withdraw(kLast));
  const auto values = ground_classes(plan_, nodes);
  EXPECT_EQ(value(values, x), value(values, z));
  EXPECT_NE(value(values, x), value(values, y));
}

// Variables that nothing binds, such as method parameters made with
// Plan::add_variable, take the smallest object of their type; a separation
// between two of them is kept even when neither is asked for.
TEST(Grounding, UnboundVariablesTakeTheSmallestObjectOfTheirDomain) {
  const bb::PlanningTask task = two_packages();
  bb::Plan plan(task);
  PlanBuilder build(plan);
  const bb::TypeSpec& location =
      task.domain.actions[build.index(task.domain.actions, "drive")].parameters[1].type;
  const bb::VarId lone = plan.add_variable(location);
  const bb::VarId from = plan.add_variable(location);
  const bb::VarId to = plan.add_variable(location);
  ASSERT_TRUE(plan.separate(from, to));
  const std::vector<bb::VarId> nodes = {lone};
  const auto values = ground_classes(plan, nodes);
  EXPECT_EQ(values.at(lone), build.object("depot"));
  EXPECT_EQ(values.at(from), build.object("depot"));
  EXPECT_EQ(values.at(to), build.object("market"));
  for (bb::VarId v : {lone, from, to}) {
    const std::vector<bb::ObjectId> domain = plan.bindings().domain(v);
    EXPECT_NE(std::find(domain.begin(), domain.end(), values.at(v)), domain.end());
  }
  EXPECT_EQ(ground_classes(plan, nodes), values);
}

}  // namespace
}  // namespace ipem::solution

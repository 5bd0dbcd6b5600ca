// The simulated world: the problem's init, PDDL effect semantics (deletes
// before adds, only real changes reported), preconditions and messages.

#include "sim/world.h"

#include <gtest/gtest.h>

#include "sim_test_support.h"

namespace ipem::sim {
namespace {

using namespace ipem::sim::testing;

class WorldTest : public ::testing::Test {
 protected:
  bb::PlanningTask task_ = example("blocks/domain.pddl", "blocks/figure1.pddl");
};

TEST_F(WorldTest, StartsFromTheProblemsInit) {
  World world(task_.problem);
  EXPECT_EQ(world.atoms().size(), task_.problem.init.size());
  EXPECT_TRUE(world.holds(atom(task_, "on", {"a", "b"})));
  EXPECT_TRUE(world.holds(atom(task_, "clear", {"r1"})));
  EXPECT_FALSE(world.holds(atom(task_, "on", {"a", "c"})));
}

TEST_F(WorldTest, DeletesBeforeAddsSoAnAtomBothDeletedAndAddedIsTrue) {
  World world(task_.problem);
  auto clear_a = atom(task_, "clear", {"a"});
  auto clear_b = atom(task_, "clear", {"b"});
  // The add is listed first: order in the effect does not matter.
  auto changes = world.apply({add(clear_a), del(clear_a), add(clear_b), del(clear_b)});
  EXPECT_TRUE(world.holds(clear_a));
  EXPECT_TRUE(world.holds(clear_b));
  // (clear a) was true and stays so: no change; (clear b) was false: added.
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0], add(clear_b));
}

TEST_F(WorldTest, ReportsOnlyRealChangesDeletionsFirst) {
  World world(task_.problem);
  auto changes = world.apply({add(atom(task_, "on", {"a", "c"})), add(atom(task_, "clear", {"b"})),
                              del(atom(task_, "on", {"a", "b"})), del(atom(task_, "clear", {"c"})),
                              del(atom(task_, "clear", {"t1"}))});  // already false
  ASSERT_EQ(changes.size(), 4u);
  EXPECT_FALSE(changes[0].positive);
  EXPECT_FALSE(changes[1].positive);
  EXPECT_TRUE(changes[2].positive);
  EXPECT_TRUE(changes[3].positive);
  EXPECT_TRUE(world.apply({add(atom(task_, "on", {"a", "c"}))}).empty());
}

TEST_F(WorldTest, UnmetNamesTheFirstFailingPrecondition) {
  World world(task_.problem);
  const bb::ActionSchema& move = task_.domain.actions[action(task_, "move")];
  auto args = [&](const char* b, const char* from, const char* to) {
    return std::vector<bb::ObjectId>{object(task_, b), object(task_, from), object(task_, to)};
  };
  EXPECT_EQ(unmet(task_, move.precondition, args("a", "b", "c"), world), std::nullopt);
  EXPECT_EQ(unmet(task_, move.precondition, args("b", "t1", "c"), world), "(clear b)");
  EXPECT_EQ(unmet(task_, move.precondition, args("a", "b", "b"), world), "(clear b)");
  EXPECT_EQ(unmet(task_, move.precondition, args("c", "t2", "c"), world), "(not (= c c))");
}

TEST_F(WorldTest, GroundsSchemaAtomsAndDescribesLiterals) {
  const bb::ActionSchema& move = task_.domain.actions[action(task_, "move")];
  std::vector<bb::ObjectId> args{object(task_, "a"), object(task_, "b"), object(task_, "c")};
  EXPECT_EQ(ground(move.effects[0].atom, args), atom(task_, "on", {"a", "c"}));
  EXPECT_EQ(describe(task_, del(ground(move.effects[3].atom, args))), "(not (clear c))");
}

}  // namespace
}  // namespace ipem::sim

// The codesignation store (blackboard/codesignation.h): constants, binding
// through chains of variables, separation, Ivars, constraints withdrawn by
// their owner and undo. What a class may denote is in
// codesignation_domain_test.cc; the comparison with a naive reference in
// codesignation_property_test.cc.

#include "blackboard/codesignation.h"

#include <gtest/gtest.h>

#include <optional>
#include <vector>

#include "tests/blackboard/codesignation_support.h"

namespace ipem::blackboard {
namespace {

TEST_F(CodesignationTest, ObjectsComeFirstAsConstants) {
  EXPECT_EQ(cd.object_count(), 9u);
  EXPECT_EQ(cd.node_count(), 9u);
  for (ObjectId o = 0; o < 9; ++o) {
    EXPECT_TRUE(cd.is_constant(o));
    EXPECT_EQ(cd.value(o), o);
    EXPECT_EQ(cd.find(o), o);
    EXPECT_EQ(cd.domain(o), std::vector<ObjectId>{o});
  }
  const VarId x = cd.add_variable(World::of({w.location}));
  EXPECT_EQ(x, 9u);
  EXPECT_FALSE(cd.is_constant(x));
  EXPECT_EQ(cd.value(x), std::nullopt);
}

// What a withdrawal would leave, asked without making it: x is bound to l1
// through y by owner 1, y to l1 by owner 2, z to x by owner 3.
TEST_F(CodesignationTest, HeldAtTellsWhatAWithdrawalWouldLeaveBound) {
  const VarId x = cd.add_variable(World::of({w.location}));
  const VarId y = cd.add_variable(World::of({w.location}));
  const VarId z = cd.add_variable(World::of({w.location}));
  ASSERT_TRUE(cd.codesignate(x, y, 1));
  ASSERT_TRUE(cd.codesignate(y, w.l1, 2));
  ASSERT_TRUE(cd.codesignate(z, x, 3));
  ASSERT_TRUE(cd.separate(z, w.l2, 1));
  EXPECT_TRUE(cd.held_at(w.l1, w.l1, 2));  // an object's own node
  EXPECT_FALSE(cd.held_at(w.l2, w.l1, 2));
  EXPECT_TRUE(cd.held_at(y, w.l1, 1));
  EXPECT_FALSE(cd.held_at(y, w.l1, 2));
  EXPECT_FALSE(cd.held_at(x, w.l1, 1));  // only owner 1 joins x to y
  EXPECT_TRUE(cd.held_at(x, w.l1, 3));
  EXPECT_TRUE(cd.held_at(z, w.l1, 8));  // three equalities away, none of owner 8
  EXPECT_FALSE(cd.held_at(z, w.l1, 3));
  EXPECT_FALSE(cd.held_at(z, w.l2, 7));  // another object
  const std::vector<Codesignation::PostedConstraint> posted = cd.posted_by(1);
  ASSERT_EQ(posted.size(), 2u);
  EXPECT_EQ(posted[0].a, x);
  EXPECT_EQ(posted[0].b, y);
  EXPECT_TRUE(posted[0].equal);
  EXPECT_EQ(posted[1].a, z);
  EXPECT_FALSE(posted[1].equal);
  EXPECT_TRUE(cd.posted_by(kNoOwner).empty());
  // What it says is what the withdrawal does.
  const std::size_t mark = cd.mark();
  cd.withdraw(1);
  EXPECT_EQ(cd.value(y), w.l1);
  EXPECT_EQ(cd.value(x), std::nullopt);
  EXPECT_EQ(cd.value(z), std::nullopt);
  cd.undo_to(mark);
  cd.withdraw(3);
  EXPECT_EQ(cd.value(x), w.l1);
  EXPECT_EQ(cd.value(z), std::nullopt);
}

TEST_F(CodesignationTest, TwoConstantsNeverCodesignate) {
  EXPECT_FALSE(cd.codesignate(w.l1, w.l2));
  EXPECT_FALSE(cd.possibly_codesignate(w.l1, w.l2));
  EXPECT_TRUE(cd.necessarily_codesignate(w.l1, w.l1));
  EXPECT_TRUE(cd.codesignate(w.l1, w.l1));
  const VarId x = cd.add_variable(World::of({w.location}));
  ASSERT_TRUE(cd.codesignate(x, w.l1));
  // Through a variable the clash is the same.
  EXPECT_FALSE(cd.codesignate(x, w.l2));
  EXPECT_FALSE(cd.possibly_codesignate(w.l2, x));
}

TEST_F(CodesignationTest, BindingThroughAChainOfVariables) {
  const VarId x = cd.add_variable(World::of({w.location}));
  const VarId y = cd.add_variable(World::of({0}));
  const VarId z = cd.add_variable(World::of({w.boat, w.location}));
  ASSERT_TRUE(cd.codesignate(x, y));
  ASSERT_TRUE(cd.codesignate(z, y));
  EXPECT_TRUE(cd.necessarily_codesignate(x, z));
  EXPECT_EQ(cd.find(x), cd.find(z));
  EXPECT_EQ(cd.domain(y), (std::vector<ObjectId>{w.l1, w.l2, w.l3, w.c1}));
  ASSERT_TRUE(cd.codesignate(z, w.c1));
  EXPECT_EQ(cd.value(x), w.c1);
  EXPECT_EQ(cd.domain(x), std::vector<ObjectId>{w.c1});
  EXPECT_TRUE(cd.can_denote(x, w.c1));
  EXPECT_FALSE(cd.can_denote(x, w.l1));
  EXPECT_EQ(cd.domain_size(y), 1u);
}

TEST_F(CodesignationTest, SeparationBlocksLaterCodesignation) {
  const VarId x = cd.add_variable(World::of({w.location}));
  const VarId y = cd.add_variable(World::of({w.location}));
  const VarId z = cd.add_variable(World::of({w.location}));
  ASSERT_TRUE(cd.separate(x, y));
  EXPECT_TRUE(cd.separated(x, y));
  EXPECT_FALSE(cd.possibly_codesignate(x, y));
  EXPECT_FALSE(cd.codesignate(y, x));
  // Through a third variable on either side.
  ASSERT_TRUE(cd.codesignate(z, y));
  EXPECT_TRUE(cd.separated(x, z));
  EXPECT_FALSE(cd.possibly_codesignate(z, x));
  EXPECT_FALSE(cd.codesignate(x, z));
  // Separation does not spread to what both may still denote.
  ASSERT_TRUE(cd.codesignate(x, w.l1));
  EXPECT_TRUE(cd.codesignate(z, w.l2));
}

TEST_F(CodesignationTest, SeparateFailsOnCodesignatedNodes) {
  const VarId x = cd.add_variable(World::of({w.location}));
  const VarId y = cd.add_variable(World::of({w.location}));
  EXPECT_FALSE(cd.separate(x, x));
  ASSERT_TRUE(cd.codesignate(x, y));
  const std::size_t mark = cd.mark();
  EXPECT_FALSE(cd.separate(y, x));
  EXPECT_EQ(cd.mark(), mark);
  ASSERT_TRUE(cd.codesignate(y, w.l3));
  EXPECT_FALSE(cd.separate(x, w.l3));
  EXPECT_FALSE(cd.separate(w.l3, w.l3));
}

TEST_F(CodesignationTest, SeparatingDifferentConstantsIsTriviallyTrue) {
  const std::size_t count = cd.constraint_count();
  EXPECT_TRUE(cd.separate(w.l1, w.l2));
  EXPECT_EQ(cd.constraint_count(), count + 1);
  EXPECT_TRUE(cd.separated(w.l1, w.l2));
}

TEST_F(CodesignationTest, IvarsCodesignateWithVariablesNotConstants) {
  const VarId thing = cd.add_variable(World::of({w.location}), /*is_ivar=*/true);
  const VarId meal = cd.add_variable(World::of({w.location}));
  EXPECT_TRUE(cd.is_ivar(thing));
  EXPECT_TRUE(cd.declared_ivar(thing));
  EXPECT_FALSE(cd.is_ivar(meal));
  EXPECT_FALSE(cd.possibly_codesignate(thing, w.l1));
  EXPECT_FALSE(cd.codesignate(thing, w.l1));
  EXPECT_FALSE(cd.codesignate(w.l1, thing));
  // What sensing may return is still the type's objects.
  EXPECT_EQ(cd.domain(thing), (std::vector<ObjectId>{w.l1, w.l2, w.l3, w.c1}));
  EXPECT_TRUE(cd.can_denote(thing, w.l1));

  ASSERT_TRUE(cd.codesignate(meal, thing));
  EXPECT_TRUE(cd.is_ivar(meal));  // the class holds an Ivar
  EXPECT_FALSE(cd.declared_ivar(meal));
  EXPECT_EQ(cd.value(meal), std::nullopt);
  EXPECT_FALSE(cd.possibly_codesignate(meal, w.l2));
  EXPECT_FALSE(cd.codesignate(meal, w.l2));

  // A bound variable cannot take an Ivar in either.
  const VarId bound = cd.add_variable(World::of({w.location}));
  ASSERT_TRUE(cd.codesignate(bound, w.l3));
  EXPECT_FALSE(cd.possibly_codesignate(thing, bound));
  EXPECT_FALSE(cd.codesignate(bound, meal));
  // Two Ivars may codesignate: both are variables.
  const VarId other = cd.add_variable(World::of({0}), /*is_ivar=*/true);
  EXPECT_TRUE(cd.codesignate(other, thing));
}

TEST_F(CodesignationTest, WithdrawRemovesOnlyThatOwnersConstraints) {
  const VarId meal = cd.add_variable(World::of({w.location}));
  const VarId thing = cd.add_variable(World::of({w.location}));
  const VarId other = cd.add_variable(World::of({w.location}));
  ASSERT_TRUE(cd.codesignate(meal, w.l1, /*owner=*/1));
  ASSERT_TRUE(cd.codesignate(other, meal, /*owner=*/2));
  ASSERT_TRUE(cd.separate(thing, meal, /*owner=*/1));
  EXPECT_FALSE(cd.codesignate(meal, w.l2, 3));
  const std::size_t mark = cd.mark();

  cd.withdraw(1);
  EXPECT_EQ(cd.value(meal), std::nullopt);
  EXPECT_TRUE(cd.necessarily_codesignate(other, meal));  // owner 2's stays
  EXPECT_FALSE(cd.separated(thing, meal));
  EXPECT_TRUE(cd.possibly_codesignate(thing, other));
  // New bindings are permissible now (paper 3.3.1, excise range).
  EXPECT_TRUE(cd.codesignate(meal, w.l2, 3));
  EXPECT_EQ(cd.value(other), w.l2);

  cd.undo_to(mark);
  EXPECT_EQ(cd.value(meal), w.l1);
  EXPECT_EQ(cd.value(other), w.l1);
  EXPECT_TRUE(cd.separated(thing, meal));
  EXPECT_FALSE(cd.codesignate(meal, w.l2, 3));
}

TEST_F(CodesignationTest, WithdrawKeepsAnotherOwnersCopy) {
  const VarId x = cd.add_variable(World::of({w.location}));
  const VarId y = cd.add_variable(World::of({w.location}));
  ASSERT_TRUE(cd.codesignate(x, y, 1));
  ASSERT_TRUE(cd.codesignate(y, x, 2));  // already implied, recorded anyway
  cd.withdraw(1);
  EXPECT_TRUE(cd.necessarily_codesignate(x, y));
  cd.withdraw(2);
  EXPECT_FALSE(cd.necessarily_codesignate(x, y));
}

TEST_F(CodesignationTest, WithdrawIgnoresPermanentAndUnknownOwners) {
  const VarId x = cd.add_variable(World::of({w.location}));
  ASSERT_TRUE(cd.codesignate(x, w.l1));
  const std::size_t mark = cd.mark();
  cd.withdraw(kNoOwner);
  cd.withdraw(77);
  EXPECT_EQ(cd.mark(), mark);
  EXPECT_EQ(cd.value(x), w.l1);
}

TEST_F(CodesignationTest, UndoRestoresClassesExactly) {
  std::vector<VarId> vars;
  for (int i = 0; i < 6; ++i) vars.push_back(cd.add_variable(World::of({w.location})));
  ASSERT_TRUE(cd.codesignate(vars[0], vars[1], 1));
  ASSERT_TRUE(cd.separate(vars[2], vars[3], 2));
  std::vector<VarId> roots;
  for (VarId v = 0; v < cd.node_count(); ++v) roots.push_back(cd.find(v));
  const std::size_t nodes = cd.node_count();
  const std::size_t mark = cd.mark();

  ASSERT_TRUE(cd.codesignate(vars[1], vars[2], 3));
  ASSERT_TRUE(cd.codesignate(vars[4], w.l2, 1));
  const VarId extra = cd.add_variable(World::of({w.truck}));
  ASSERT_TRUE(cd.codesignate(extra, w.t1, 2));
  cd.withdraw(1);
  ASSERT_TRUE(cd.codesignate(vars[5], vars[3], 3));
  cd.withdraw(3);

  cd.undo_to(mark);
  EXPECT_EQ(cd.node_count(), nodes);
  for (VarId v = 0; v < cd.node_count(); ++v) EXPECT_EQ(cd.find(v), roots[v]) << v;
  EXPECT_TRUE(cd.necessarily_codesignate(vars[0], vars[1]));
  EXPECT_TRUE(cd.separated(vars[2], vars[3]));
  EXPECT_FALSE(cd.necessarily_codesignate(vars[1], vars[2]));
  EXPECT_EQ(cd.value(vars[4]), std::nullopt);
}

TEST_F(CodesignationTest, UnknownNodesAnswerFalse) {
  const auto unknown = static_cast<VarId>(cd.node_count() + 3);
  EXPECT_FALSE(cd.codesignate(unknown, w.l1));
  EXPECT_FALSE(cd.separate(w.l1, unknown));
  EXPECT_FALSE(cd.possibly_codesignate(unknown, unknown));
  EXPECT_FALSE(cd.necessarily_codesignate(unknown, w.l1));
  EXPECT_EQ(cd.value(unknown), std::nullopt);
  EXPECT_TRUE(cd.domain(unknown).empty());
  EXPECT_FALSE(cd.can_denote(w.l1, 1000));
}

}  // namespace
}  // namespace ipem::blackboard

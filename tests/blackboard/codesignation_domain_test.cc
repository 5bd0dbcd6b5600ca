// What a codesignation class may denote (blackboard/codesignation.h): the
// objects its types allow, either-types, intersections when classes merge,
// the constants it is separated from; and the interned object sets behind
// those domains (ObjectSetTable).

#include "blackboard/codesignation.h"

#include <gtest/gtest.h>

#include <vector>

#include "tests/blackboard/codesignation_support.h"

namespace ipem::blackboard {
namespace {

TEST_F(CodesignationTest, TypesGiveTheDomain) {
  const VarId place = cd.add_variable(World::of({w.location}));
  const VarId vehicle = cd.add_variable(World::of({w.vehicle}));
  const VarId anything = cd.add_variable(World::of({0}));
  EXPECT_EQ(cd.domain(place), (std::vector<ObjectId>{w.l1, w.l2, w.l3, w.c1}));
  EXPECT_EQ(cd.domain(vehicle), (std::vector<ObjectId>{w.t1, w.t2, w.p1, w.a1}));
  EXPECT_EQ(cd.domain_size(anything), 9u);
  EXPECT_TRUE(cd.can_denote(place, w.c1));
  EXPECT_FALSE(cd.can_denote(place, w.t1));
  EXPECT_FALSE(cd.codesignate(place, w.t1));
  EXPECT_FALSE(cd.possibly_codesignate(place, vehicle));
  EXPECT_FALSE(cd.codesignate(place, vehicle));
  EXPECT_TRUE(cd.possibly_codesignate(anything, vehicle));
}

TEST_F(CodesignationTest, EitherSpecIsTheUnionOfItsTypes) {
  const VarId carrier = cd.add_variable(World::of({w.plane, w.boat}));
  EXPECT_EQ(cd.domain(carrier), (std::vector<ObjectId>{w.p1, w.b1, w.a1, w.c1}));
  // a1 is an amphibian, declared under (either truck boat): it is a truck too.
  const VarId truck = cd.add_variable(World::of({w.truck}));
  EXPECT_EQ(cd.domain(truck), (std::vector<ObjectId>{w.t1, w.t2, w.a1}));
  ASSERT_TRUE(cd.codesignate(carrier, truck));
  EXPECT_EQ(cd.domain(carrier), std::vector<ObjectId>{w.a1});
  EXPECT_EQ(cd.domain(truck), std::vector<ObjectId>{w.a1});
  EXPECT_FALSE(cd.codesignate(truck, w.t1));
  EXPECT_TRUE(cd.codesignate(carrier, w.a1));
  EXPECT_EQ(cd.value(truck), w.a1);
}

TEST_F(CodesignationTest, EmptyIntersectionIsRefused) {
  const VarId vehicle = cd.add_variable(World::of({w.vehicle}));
  const VarId place = cd.add_variable(World::of({w.location, w.truck}));
  const VarId plane = cd.add_variable(World::of({w.plane}));
  ASSERT_TRUE(cd.codesignate(vehicle, place));
  EXPECT_EQ(cd.domain(vehicle), (std::vector<ObjectId>{w.t1, w.t2, w.a1}));
  const std::size_t mark = cd.mark();
  EXPECT_FALSE(cd.possibly_codesignate(plane, place));
  EXPECT_FALSE(cd.codesignate(plane, vehicle));
  EXPECT_EQ(cd.mark(), mark);
  EXPECT_FALSE(cd.necessarily_codesignate(plane, vehicle));
}

TEST_F(CodesignationTest, VariableWhoseTypeNothingFitsIsEmpty) {
  const VarId nothing = cd.add_variable(World::of({42}));
  EXPECT_TRUE(cd.domain(nothing).empty());
  EXPECT_EQ(cd.domain_size(nothing), 0u);
  const VarId anything = cd.add_variable(World::of({0}));
  EXPECT_FALSE(cd.codesignate(nothing, anything));
  EXPECT_TRUE(cd.codesignate(nothing, nothing));
}

TEST_F(CodesignationTest, SeparationFromAConstantShrinksTheDomain) {
  const VarId x = cd.add_variable(World::of({w.location}));
  ASSERT_TRUE(cd.separate(x, w.l2));
  EXPECT_EQ(cd.domain(x), (std::vector<ObjectId>{w.l1, w.l3, w.c1}));
  EXPECT_EQ(cd.domain_size(x), 3u);
  EXPECT_FALSE(cd.can_denote(x, w.l2));
  EXPECT_FALSE(cd.possibly_codesignate(x, w.l2));
  EXPECT_FALSE(cd.codesignate(x, w.l2));
  // A variable separated from a bound class loses that constant as well.
  const VarId y = cd.add_variable(World::of({w.location}));
  const VarId z = cd.add_variable(World::of({w.location}));
  ASSERT_TRUE(cd.separate(y, z));
  ASSERT_TRUE(cd.codesignate(z, w.l3));
  EXPECT_EQ(cd.domain(y), (std::vector<ObjectId>{w.l1, w.l2, w.c1}));
  EXPECT_FALSE(cd.codesignate(y, w.l3));
}

TEST_F(CodesignationTest, NoClassIsLeftUnableToDenoteAnObject) {
  // p1 is the only plane: separating a plane variable from it leaves nothing.
  const VarId x = cd.add_variable(World::of({w.plane}));
  EXPECT_FALSE(cd.separate(x, w.p1));
  EXPECT_EQ(cd.domain(x), std::vector<ObjectId>{w.p1});

  // Binding z to p1 would take p1 from y, which is separated from z.
  const VarId y = cd.add_variable(World::of({w.plane}));
  const VarId z = cd.add_variable(World::of({w.vehicle}));
  ASSERT_TRUE(cd.separate(y, z));
  EXPECT_FALSE(cd.possibly_codesignate(z, w.p1));
  EXPECT_FALSE(cd.codesignate(z, w.p1));
  EXPECT_TRUE(cd.codesignate(z, w.t1));

  // Two classes whose exclusions together cover their common objects.
  const VarId u = cd.add_variable(World::of({w.location}));
  const VarId v = cd.add_variable(World::of({w.location, w.boat}));
  ASSERT_TRUE(cd.separate(u, w.l1));
  ASSERT_TRUE(cd.separate(u, w.l2));
  ASSERT_TRUE(cd.separate(v, w.l3));
  ASSERT_TRUE(cd.separate(v, w.c1));
  EXPECT_FALSE(cd.possibly_codesignate(u, v));
  EXPECT_FALSE(cd.codesignate(u, v));
  // Refusals change nothing.
  EXPECT_EQ(cd.domain(u), (std::vector<ObjectId>{w.l3, w.c1}));
  EXPECT_EQ(cd.domain(v), (std::vector<ObjectId>{w.l1, w.l2, w.b1, w.a1}));
}

TEST(ObjectSetTable, InternsAndIntersects) {
  ObjectSetTable table(70);
  EXPECT_EQ(table.size(table.universe()), 70u);
  EXPECT_EQ(table.words_per_set(), 2u);
  const auto low = table.intern({0xffu, 0});
  const auto high = table.intern({0, 0x3fu});
  const auto mixed = table.intern({0x0fu, 0x1u});
  EXPECT_EQ(table.intern({0xffu, 0}), low);
  EXPECT_EQ(table.size(mixed), 5u);
  EXPECT_TRUE(table.contains(high, 64));
  EXPECT_FALSE(table.contains(high, 70));
  EXPECT_FALSE(table.intersects(low, high));
  EXPECT_TRUE(table.intersects(low, mixed));
  const auto both = table.intersect(low, mixed);
  EXPECT_EQ(table.size(both), 4u);
  EXPECT_EQ(table.intersect(mixed, low), both);
  EXPECT_EQ(table.intersect(table.universe(), mixed), mixed);
  EXPECT_EQ(table.size(table.intersect(low, high)), 0u);
}

}  // namespace
}  // namespace ipem::blackboard

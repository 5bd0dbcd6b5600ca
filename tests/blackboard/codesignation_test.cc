#include "blackboard/codesignation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace ipem::blackboard {
namespace {

// A hand-built logistics-like world:
//   object
//   +- location            l1 l2 l3
//   +- vehicle
//      +- truck            t1 t2
//      +- plane            p1
//   amphibian: (either truck boat)   a1
//   boat under object      b1
//   c1 is declared twice, as a location and as a boat.
struct World {
  Domain domain;
  Problem problem;
  TypeId location = 0, vehicle = 0, truck = 0, plane = 0, boat = 0, amphibian = 0;
  ObjectId l1 = 0, l2 = 0, l3 = 0, t1 = 0, t2 = 0, p1 = 0, b1 = 0, a1 = 0, c1 = 0;

  World() {
    auto add_type = [&](const std::string& name, std::vector<TypeId> parents) {
      domain.types.push_back({domain.symbols.intern(name), std::move(parents)});
      return static_cast<TypeId>(domain.types.size() - 1);
    };
    add_type("object", {});
    location = add_type("location", {0});
    vehicle = add_type("vehicle", {0});
    truck = add_type("truck", {vehicle});
    plane = add_type("plane", {vehicle});
    boat = add_type("boat", {0});
    amphibian = add_type("amphibian", {truck, boat});
    domain.compute_subtype_closure();
    auto add_object = [&](const std::string& name, std::vector<TypeId> types) {
      problem.objects.push_back({domain.symbols.intern(name), std::move(types), {}});
      return static_cast<ObjectId>(problem.objects.size() - 1);
    };
    l1 = add_object("l1", {location});
    l2 = add_object("l2", {location});
    l3 = add_object("l3", {location});
    t1 = add_object("t1", {truck});
    t2 = add_object("t2", {truck});
    p1 = add_object("p1", {plane});
    b1 = add_object("b1", {boat});
    a1 = add_object("a1", {amphibian});
    c1 = add_object("c1", {location, boat});
  }
  static TypeSpec of(std::vector<TypeId> alternatives) { return TypeSpec{std::move(alternatives)}; }
};

class CodesignationTest : public testing::Test {
 protected:
  World w;
  Codesignation cd{w.domain, w.problem};
};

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

// ---------------------------------------------------------------------------
// Property tests against a naive reference: the list of accepted constraints,
// with classes recomputed by breadth-first search over the equalities and
// consistency checked on the whole constraint set after each post.

struct NaiveConstraint {
  VarId a;
  VarId b;
  ConstraintOwner owner;
  bool equal;
};

struct NaiveBindings {
  std::size_t objects = 0;
  std::vector<std::vector<char>> allowed;  // per node; objects allow everything
  std::vector<char> ivar;
  std::vector<NaiveConstraint> constraints;

  struct Classes {
    std::vector<std::size_t> of;               // node -> class
    std::vector<std::vector<VarId>> members;   // class -> nodes
    std::vector<std::vector<char>> separated;  // class x class
  };

  Classes classes() const {
    const std::size_t n = allowed.size();
    std::vector<std::vector<VarId>> adjacent(n);
    for (const auto& c : constraints)
      if (c.equal) {
        adjacent[c.a].push_back(c.b);
        adjacent[c.b].push_back(c.a);
      }
    Classes result;
    result.of.assign(n, n);
    for (VarId start = 0; start < n; ++start) {
      if (result.of[start] != n) continue;
      const std::size_t id = result.members.size();
      result.members.emplace_back();
      std::vector<VarId> queue{start};
      result.of[start] = id;
      for (std::size_t head = 0; head < queue.size(); ++head) {
        result.members[id].push_back(queue[head]);
        for (VarId next : adjacent[queue[head]])
          if (result.of[next] == n) {
            result.of[next] = id;
            queue.push_back(next);
          }
      }
    }
    const std::size_t count = result.members.size();
    result.separated.assign(count, std::vector<char>(count, 0));
    for (const auto& c : constraints)
      if (!c.equal) {
        result.separated[result.of[c.a]][result.of[c.b]] = 1;
        result.separated[result.of[c.b]][result.of[c.a]] = 1;
      }
    return result;
  }

  // What a set of nodes forced equal may denote; empty optional if the set is
  // inconsistent on its own (two constants, an Ivar with a constant, no
  // object left for a set of several nodes, constant outside the types).
  std::optional<std::vector<char>> group_objects(const std::vector<VarId>& group) const {
    std::vector<char> objects_left(objects, 1);
    std::vector<VarId> constants;
    bool has_ivar = false;
    for (VarId v : group) {
      if (v < objects) constants.push_back(v);
      has_ivar = has_ivar || ivar[v];
      for (std::size_t o = 0; o < objects; ++o) objects_left[o] &= allowed[v][o];
    }
    if (constants.size() > 1) return std::nullopt;
    if (!constants.empty()) {
      if (has_ivar || !objects_left[constants[0]]) return std::nullopt;
      std::vector<char> only(objects, 0);
      only[constants[0]] = 1;
      return only;
    }
    if (group.size() > 1 && std::count(objects_left.begin(), objects_left.end(), 1) == 0)
      return std::nullopt;
    return objects_left;
  }

  // The constant a class holds, if any.
  std::optional<VarId> class_constant(const std::vector<VarId>& members) const {
    for (VarId v : members)
      if (v < objects) return v;
    return std::nullopt;
  }

  bool consistent() const {
    const Classes c = classes();
    for (const auto& members : c.members)
      if (!group_objects(members)) return false;
    for (std::size_t k = 0; k < c.members.size(); ++k)
      if (c.separated[k][k]) return false;
    // A class separated from bound classes cannot denote their constants;
    // once it is merged or separated from a constant it must keep an object.
    for (std::size_t k = 0; k < c.members.size(); ++k) {
      if (class_constant(c.members[k])) continue;
      std::vector<char> left = *group_objects(c.members[k]);
      bool separated_from_constant = false;
      for (std::size_t j = 0; j < c.members.size(); ++j)
        if (c.separated[k][j])
          if (const auto constant = class_constant(c.members[j])) {
            left[*constant] = 0;
            separated_from_constant = true;
          }
      const bool empty = std::count(left.begin(), left.end(), 1) == 0;
      if (empty && (c.members[k].size() > 1 || separated_from_constant)) return false;
    }
    return true;
  }

  bool codesignate(VarId a, VarId b, ConstraintOwner owner) {
    if (a >= allowed.size() || b >= allowed.size()) return false;
    constraints.push_back({a, b, owner, true});
    if (consistent()) return true;
    constraints.pop_back();
    return false;
  }
  bool separate(VarId a, VarId b, ConstraintOwner owner) {
    if (a >= allowed.size() || b >= allowed.size()) return false;
    constraints.push_back({a, b, owner, false});
    if (consistent()) return true;
    constraints.pop_back();
    return false;
  }
  void withdraw(ConstraintOwner owner) {
    if (owner != kNoOwner)
      std::erase_if(constraints, [&](const auto& c) { return c.owner == owner; });
  }
};

void expect_same(const Codesignation& cd, const NaiveBindings& reference) {
  const std::size_t n = reference.allowed.size();
  const std::size_t objects = reference.objects;
  ASSERT_EQ(cd.node_count(), n);
  ASSERT_EQ(cd.constraint_count(), reference.constraints.size());
  const auto classes = reference.classes();
  const std::size_t count = classes.members.size();

  // Per class: what it may denote; per pair of classes: can they merge.
  std::vector<std::vector<char>> denotes(count);
  std::vector<std::optional<ObjectId>> constant(count);
  std::vector<char> has_ivar(count, 0);
  for (std::size_t k = 0; k < count; ++k) {
    denotes[k] = *reference.group_objects(classes.members[k]);
    for (VarId v : classes.members[k]) {
      if (v < objects) constant[k] = v;
      has_ivar[k] |= reference.ivar[v];
    }
  }
  // What each unbound class may still denote once the constants of the
  // classes separated from it are taken out, and how many objects that is.
  std::vector<std::vector<char>> left(count);
  std::vector<std::size_t> left_count(count, 0);
  std::vector<std::vector<std::size_t>> separated_from(count);
  for (std::size_t k = 0; k < count; ++k) {
    left[k] = denotes[k];
    for (std::size_t j = 0; j < count; ++j)
      if (classes.separated[k][j]) {
        separated_from[k].push_back(j);
        if (!constant[k] && constant[j]) left[k][*constant[j]] = 0;
      }
    left_count[k] = static_cast<std::size_t>(std::count(left[k].begin(), left[k].end(), 1));
  }
  std::vector<std::vector<char>> mergeable(count, std::vector<char>(count, 1));
  for (std::size_t i = 0; i < count; ++i)
    for (std::size_t j = i + 1; j < count; ++j) {
      bool ok = !(constant[i] && constant[j]) && !classes.separated[i][j];
      if (ok) {
        std::vector<VarId> both = classes.members[i];
        both.insert(both.end(), classes.members[j].begin(), classes.members[j].end());
        ok = reference.group_objects(both).has_value();
      }
      if (ok && !constant[i] && !constant[j]) {
        // The merged class keeps an object outside both sides' exclusions.
        bool any = false;
        for (std::size_t o = 0; o < objects && !any; ++o) any = left[i][o] && left[j][o];
        ok = any;
      } else if (ok) {
        // The merge binds a class: its constant leaves every unbound class
        // separated from either side.
        const ObjectId c = constant[i] ? *constant[i] : *constant[j];
        for (std::size_t side : {i, j})
          for (std::size_t k : separated_from[side])
            if (!constant[k] && left_count[k] - (left[k][c] ? 1 : 0) == 0) ok = false;
      }
      mergeable[i][j] = mergeable[j][i] = ok;
    }

  for (VarId a = 0; a <= n; ++a) {
    const bool known = a < n;
    const std::size_t ka = known ? classes.of[a] : 0;
    for (VarId b = 0; b <= n; ++b) {
      const bool both = known && b < n;
      const std::size_t kb = b < n ? classes.of[b] : 0;
      // Plain comparisons: a gtest assertion per pair would dominate.
      if (cd.necessarily_codesignate(a, b) != (both && ka == kb))
        FAIL() << "necessarily " << a << " " << b;
      if (cd.possibly_codesignate(a, b) != (both && mergeable[ka][kb]))
        FAIL() << "possibly " << a << " " << b;
      if (cd.separated(a, b) != (both && ka != kb && classes.separated[ka][kb]))
        FAIL() << "separated " << a << " " << b;
    }
    if (!known) continue;
    ASSERT_EQ(cd.value(a), constant[ka]) << a;
    ASSERT_EQ(cd.is_ivar(a), has_ivar[ka] != 0) << a;
    ASSERT_EQ(cd.declared_ivar(a), reference.ivar[a] != 0) << a;
    std::vector<ObjectId> domain;
    for (ObjectId o = 0; o < objects; ++o) {
      const bool denotable =
          denotes[ka][o] && (constant[ka].has_value() || !classes.separated[ka][classes.of[o]]);
      if (denotable) domain.push_back(o);
      if (cd.can_denote(a, o) != denotable) FAIL() << "can_denote " << a << " " << o;
    }
    ASSERT_EQ(cd.domain(a), domain) << a;
    ASSERT_EQ(cd.domain_size(a), domain.size()) << a;
  }
}

void run_random_binding_sequence(unsigned seed, int steps, std::size_t object_count,
                                 std::size_t max_nodes) {
  std::mt19937 random(seed);
  auto chance = [&](int percent) { return static_cast<int>(random() % 100) < percent; };
  World w;
  // Replace the fixed objects by random ones of one or two types each.
  const std::vector<TypeId> object_types{w.location, w.truck, w.plane, w.boat, w.amphibian};
  w.problem.objects.clear();
  for (std::size_t i = 0; i < object_count; ++i) {
    std::vector<TypeId> types{object_types[random() % object_types.size()]};
    if (chance(20)) types.push_back(object_types[random() % object_types.size()]);
    w.problem.objects.push_back(
        {w.domain.symbols.intern(std::string("o") + std::to_string(i)), std::move(types), {}});
  }
  const std::vector<TypeId> spec_types{0,       w.location, w.vehicle,  w.truck,
                                       w.plane, w.boat,     w.amphibian};

  Codesignation cd(w.domain, w.problem);
  NaiveBindings reference;
  reference.objects = object_count;
  for (std::size_t o = 0; o < object_count; ++o) {
    reference.allowed.emplace_back(object_count, 1);
    reference.ivar.push_back(0);
  }
  auto add_variable = [&] {
    TypeSpec spec{{spec_types[random() % spec_types.size()]}};
    if (chance(30)) spec.alternatives.push_back(spec_types[random() % spec_types.size()]);
    const bool is_ivar = chance(10);
    ASSERT_EQ(cd.add_variable(spec, is_ivar), reference.allowed.size());
    std::vector<char> fits(object_count, 0);
    for (std::size_t o = 0; o < object_count; ++o)
      fits[o] = w.domain.fits(w.problem.objects[o].types, spec) ? 1 : 0;
    reference.allowed.push_back(std::move(fits));
    reference.ivar.push_back(is_ivar ? 1 : 0);
  };
  auto pick_pair = [&] {
    const std::size_t n = reference.allowed.size();
    auto variable = [&] {
      return static_cast<VarId>(object_count + random() % (n - object_count));
    };
    auto object = [&] { return static_cast<VarId>(random() % object_count); };
    const int kind = static_cast<int>(random() % 100);
    if (kind < 55) return std::make_pair(variable(), variable());
    if (kind < 85) return std::make_pair(variable(), object());
    if (kind < 95) return std::make_pair(object(), object());
    return std::make_pair(variable(), static_cast<VarId>(n + random() % 2));  // unknown
  };

  for (std::size_t i = 0; i < (max_nodes - object_count) / 2; ++i)
    ASSERT_NO_FATAL_FAILURE(add_variable());
  struct Saved {
    std::size_t mark;
    NaiveBindings reference;
    std::vector<VarId> roots;
  };
  std::vector<Saved> marks;

  for (int step = 0; step < steps; ++step) {
    const int op = static_cast<int>(random() % 100);
    const auto owner = static_cast<ConstraintOwner>(random() % 5);
    if (op < 8) {
      if (reference.allowed.size() < max_nodes) {
        ASSERT_NO_FATAL_FAILURE(add_variable());
      }
    } else if (op < 50) {
      const auto [a, b] = pick_pair();
      SCOPED_TRACE(testing::Message() << "codesignate " << a << " " << b);
      ASSERT_EQ(cd.codesignate(a, b, owner), reference.codesignate(a, b, owner));
    } else if (op < 70) {
      const auto [a, b] = pick_pair();
      SCOPED_TRACE(testing::Message() << "separate " << a << " " << b);
      ASSERT_EQ(cd.separate(a, b, owner), reference.separate(a, b, owner));
    } else if (op < 73) {
      cd.withdraw(owner);
      reference.withdraw(owner);
    } else if (op < 83) {
      std::vector<VarId> roots;
      for (VarId v = 0; v < cd.node_count(); ++v) roots.push_back(cd.find(v));
      marks.push_back({cd.mark(), reference, std::move(roots)});
    } else if (!marks.empty() && chance(60)) {
      std::size_t back = 0;
      while (back + 1 < marks.size() && chance(40)) ++back;
      const std::size_t keep = marks.size() - 1 - back;
      cd.undo_to(marks[keep].mark);
      reference = marks[keep].reference;
      ASSERT_EQ(cd.mark(), marks[keep].mark);
      // Exact: the same roots, not merely the same partition.
      for (VarId v = 0; v < cd.node_count(); ++v) ASSERT_EQ(cd.find(v), marks[keep].roots[v]);
      marks.resize(chance(50) ? keep + 1 : keep);
    }
    SCOPED_TRACE(testing::Message() << "seed " << seed << " step " << step);
    ASSERT_NO_FATAL_FAILURE(expect_same(cd, reference));
  }
  cd.undo_to(0);
  ASSERT_EQ(cd.node_count(), object_count);
  ASSERT_EQ(cd.constraint_count(), 0u);
}

TEST(CodesignationProperty, RandomSequencesMatchNaiveClasses) {
  for (unsigned seed : {1u, 2u, 3u}) run_random_binding_sequence(seed, 1500, 15, 60);
}

TEST(CodesignationProperty, ManyObjectsAcrossWords) {
  // 130 objects: three words per domain set.
  run_random_binding_sequence(9, 400, 130, 170);
}

TEST(CodesignationProperty, ConcurrentReadersSeeTheSameAnswers) {
  World w;
  Codesignation cd(w.domain, w.problem);
  std::mt19937 random(6);
  const std::vector<TypeId> types{0, w.location, w.vehicle, w.truck, w.boat};
  for (int i = 0; i < 60; ++i) cd.add_variable(World::of({types[random() % types.size()]}));
  const auto n = static_cast<VarId>(cd.node_count());
  for (int i = 0; i < 80; ++i) {
    const VarId a = random() % n;
    const VarId b = random() % n;
    if (random() % 3 == 0)
      cd.separate(a, b);
    else
      cd.codesignate(a, b);
  }
  auto answers = [&cd, n] {
    std::vector<std::size_t> result;
    for (VarId a = 0; a < n; ++a) {
      for (VarId b = 0; b < n; ++b) {
        result.push_back(cd.possibly_codesignate(a, b));
        result.push_back(cd.necessarily_codesignate(a, b));
        result.push_back(cd.separated(a, b));
      }
      result.push_back(cd.domain(a).size());
      result.push_back(cd.domain_size(a));
    }
    return result;
  };
  const std::vector<std::size_t> expected = answers();
  std::vector<std::vector<std::size_t>> seen(4);
  std::vector<std::thread> readers;
  for (auto& out : seen) readers.emplace_back([&out, &answers] { out = answers(); });
  for (auto& reader : readers) reader.join();
  for (const auto& out : seen) EXPECT_EQ(out, expected);
}

}  // namespace
}  // namespace ipem::blackboard

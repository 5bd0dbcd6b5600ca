// Property tests of the codesignation store (blackboard/codesignation.h)
// against a naive reference: the list of accepted constraints, with classes
// recomputed by breadth-first search over the equalities and consistency
// checked on the whole constraint set after each post. Random sequences of
// bindings, separations, withdrawals and undos; many objects; concurrent
// readers.

#include "blackboard/codesignation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "tests/blackboard/codesignation_support.h"

namespace ipem::blackboard {
namespace {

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

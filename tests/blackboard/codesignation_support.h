#pragma once
// The hand-built world and the fixture the codesignation tests share
// (codesignation_test.cc, codesignation_domain_test.cc,
// codesignation_property_test.cc). Named, not anonymous: the tests of the
// fixture's suite sit in several files, and GoogleTest wants one fixture
// class for them all.

#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "blackboard/codesignation.h"

namespace ipem::blackboard {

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

}  // namespace ipem::blackboard

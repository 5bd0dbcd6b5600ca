#include <gtest/gtest.h>

#include <vector>

#include "pddl/reader.h"
#include "test_support.h"

namespace ipem::pddl {
namespace {

namespace bb = ipem::blackboard;
using testing::domain_error;
using testing::example;
using testing::name_of;

bb::TypeId type_id(const bb::Domain& d, const std::string& name) {
  for (bb::TypeId t = 0; t < d.types.size(); ++t)
    if (name_of(d, d.types[t].name) == name) return t;
  ADD_FAILURE() << "no type " << name;
  return 0;
}

TEST(DomainReader, ReadsTheBlocksExampleExactly) {
  const bb::Domain d = read_domain_file(example("blocks/domain.pddl"));
  EXPECT_EQ(d.name, "blocks");
  EXPECT_EQ(d.location.line, 5u);
  EXPECT_EQ(
      d.requirements.declared,
      (std::vector<std::string>{":strips", ":typing", ":negative-preconditions", ":equality"}));
  EXPECT_TRUE(d.requirements.strips && d.requirements.typing &&
              d.requirements.negative_preconditions && d.requirements.equality);
  EXPECT_FALSE(d.requirements.hierarchy);

  ASSERT_EQ(d.types.size(), 4u);
  EXPECT_EQ(name_of(d, d.types[0].name), "object");
  EXPECT_TRUE(d.types[0].parents.empty());
  const bb::TypeId block = type_id(d, "block");
  const bb::TypeId location = type_id(d, "location");
  const bb::TypeId place = type_id(d, "place");
  EXPECT_EQ(d.types[block].parents, std::vector<bb::TypeId>{place});
  EXPECT_EQ(d.types[place].parents, std::vector<bb::TypeId>{0});
  EXPECT_TRUE(d.is_subtype(block, place));
  EXPECT_TRUE(d.is_subtype(location, 0));
  EXPECT_FALSE(d.is_subtype(block, location));
  EXPECT_FALSE(d.is_subtype(place, block));

  ASSERT_EQ(d.predicates.size(), 2u);
  EXPECT_EQ(name_of(d, d.predicates[0].name), "on");
  ASSERT_EQ(d.predicates[0].parameters.size(), 2u);
  EXPECT_EQ(d.predicates[0].parameters[0].type.alternatives, std::vector<bb::TypeId>{block});
  EXPECT_EQ(d.predicates[0].parameters[1].type.alternatives, std::vector<bb::TypeId>{place});

  ASSERT_EQ(d.actions.size(), 1u);
  const bb::ActionSchema& move = d.actions[0];
  EXPECT_EQ(name_of(d, move.name), "move");
  EXPECT_EQ(move.location.line, 12u);
  ASSERT_EQ(move.parameters.size(), 3u);
  EXPECT_EQ(name_of(d, move.parameters[1].name), "from");
  const bb::PredicateId on = 0, clear = 1;
  using T = bb::Term;
  EXPECT_EQ(move.precondition.literals,
            (std::vector<bb::Literal>{{{on, {T::parameter(0), T::parameter(1)}}, true},
                                      {{clear, {T::parameter(0)}}, true},
                                      {{clear, {T::parameter(2)}}, true}}));
  EXPECT_EQ(move.precondition.equalities,
            (std::vector<bb::Equality>{{T::parameter(0), T::parameter(2), false},
                                       {T::parameter(1), T::parameter(2), false}}));
  EXPECT_EQ(move.effects,
            (std::vector<bb::Literal>{{{on, {T::parameter(0), T::parameter(2)}}, true},
                                      {{clear, {T::parameter(1)}}, true},
                                      {{on, {T::parameter(0), T::parameter(1)}}, false},
                                      {{clear, {T::parameter(2)}}, false}}));
  EXPECT_TRUE(move.ivars.empty());
  EXPECT_FALSE(d.is_hierarchical());
}

TEST(DomainReader, PutsEverythingUnderObjectInUntypedDomains) {
  const bb::Domain d = read_domain(R"(
    (define (domain gripper)
      (:predicates (at ?b ?r) (free ?g))
      (:action drop :parameters (?b ?r ?g)
        :precondition (free ?g) :effect (and (at ?b ?r) (not (free ?g)))))
  )");
  ASSERT_EQ(d.types.size(), 1u);
  EXPECT_TRUE(d.requirements.declared.empty());
  for (const auto& p : d.actions[0].parameters)
    EXPECT_EQ(p.type.alternatives, std::vector<bb::TypeId>{0});
  for (const auto& p : d.predicates[0].parameters)
    EXPECT_EQ(p.type.alternatives, std::vector<bb::TypeId>{0});
}

TEST(DomainReader, DeclaresParentTypesImplicitlyAndAcceptsEither) {
  const bb::Domain d = read_domain(R"(
    (define (domain t)
      (:types package - locatable truck - (either locatable vehicle)
              locatable - object object)
      (:predicates (at ?x - (either package truck) ?y)))
  )");
  const bb::TypeId locatable = type_id(d, "locatable");
  const bb::TypeId vehicle = type_id(d, "vehicle");
  const bb::TypeId truck = type_id(d, "truck");
  EXPECT_EQ(d.types[truck].parents, (std::vector<bb::TypeId>{locatable, vehicle}));
  EXPECT_EQ(d.types[vehicle].parents, std::vector<bb::TypeId>{0});
  EXPECT_TRUE(d.is_subtype(truck, vehicle));
  EXPECT_EQ(d.predicates[0].parameters[0].type.alternatives,
            (std::vector<bb::TypeId>{type_id(d, "package"), truck}));
}

TEST(DomainReader, ReadsConstantsAndChecksThemInBodies) {
  const bb::Domain d = read_domain(R"(
    (define (domain c)
      (:requirements :typing)
      (:types place block - object)
      (:constants table floor - place)
      (:predicates (on ?b - block ?p - place))
      (:action to-table :parameters (?b - block)
        :precondition () :effect (on ?b TABLE)))
  )");
  ASSERT_EQ(d.constants.size(), 2u);
  EXPECT_EQ(name_of(d, d.constants[1].name), "floor");
  EXPECT_EQ(d.constants[1].types, std::vector<bb::TypeId>{type_id(d, "place")});
  EXPECT_EQ(d.actions[0].effects[0].atom.args[1], bb::Term::constant(0));
  EXPECT_TRUE(d.actions[0].precondition.literals.empty());
  EXPECT_EQ(domain_error(R"((define (domain c) (:types place block)
      (:constants b1 - block) (:predicates (on ?b - block ?p - place))
      (:action a :parameters () :effect (on b1 b1))))"),
            "d.pddl:3:48: constant 'b1' of type 'block' does not fit parameter 2 of 'on' "
            "(expected 'place')");
}

TEST(DomainReader, IsCaseInsensitiveAndToleratesUndeclaredSupportedRequirements) {
  // Only :strips is declared, yet typing, negation and equality are used.
  const bb::Domain d = read_domain(R"(
    (DEFINE (DOMAIN Sloppy) (:REQUIREMENTS :STRIPS)
      (:TYPES Block)
      (:PREDICATES (On ?X - Block ?Y - Block))
      (:ACTION Swap :PARAMETERS (?A ?B - BLOCK)
        :PRECONDITION (AND (on ?a ?B) (NOT (= ?A ?b)) (not (ON ?b ?a)))
        :EFFECT (AND (NOT (on ?A ?b)) (On ?B ?A))))
  )");
  // Read case-insensitively, printed as declared.
  EXPECT_EQ(d.name, "Sloppy");
  EXPECT_EQ(name_of(d, d.actions[0].name), "Swap");
  EXPECT_EQ(d.name_of(d.predicates[0]), "On");
  EXPECT_EQ(d.name_of(d.types[1]), "Block");
  EXPECT_EQ(d.actions[0].precondition.literals.size(), 2u);
  EXPECT_FALSE(d.actions[0].precondition.literals[1].positive);
  EXPECT_EQ(d.actions[0].precondition.equalities.size(), 1u);
  EXPECT_FALSE(d.requirements.typing);  // not declared, still accepted
}

TEST(DomainReader, AcceptsEmptyFormsAndSectionsInAnyOrder) {
  const bb::Domain d = read_domain(R"(
    (define (domain e)
      (:action noop :parameters () :precondition ( ) :effect (and))
      (:predicates (p))
      (:requirements))
  )");
  EXPECT_EQ(d.actions.size(), 1u);
  EXPECT_TRUE(d.actions[0].effects.empty());
  EXPECT_TRUE(d.requirements.declared.empty());
}

TEST(DomainReader, TypesAndPredicatesMayShareANameButNotRepeatTheirOwn) {
  EXPECT_EQ(domain_error("(define (domain d)\n (:types block)\n (:predicates (block ?x)\n"
                         "  (block ?y)))"),
            "d.pddl:4:4: duplicate predicate 'block' (first defined at 3:16)");
}

TEST(DomainReader, WarnsAboutRepeatedPredicateParameterNames) {
  std::vector<Diagnostic> warnings;
  const bb::Domain d =
      read_domain("(define (domain l) (:predicates (in ?obj ?obj)))", "l.pddl", {false, &warnings});
  EXPECT_EQ(d.predicates[0].parameters.size(), 2u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].str(),
            "l.pddl:1:42: duplicate parameter '?obj' (harmless in a predicate declaration)");
}

TEST(DomainReader, ReadsIvarsAsAscendingParameterIndices) {
  const bb::Domain d = read_domain(R"(
    (define (domain s) (:types person food)
      (:predicates (likes ?p - person ?f - food) (near ?p - person ?q - person))
      (:action sense :parameters (?p - person ?f - food ?q - person)
        :ivars (?q ?f)
        :precondition (and (near ?p ?q) (= ?f ?f) (not (= ?q ?p)))
        :effect (likes ?p ?f)))
  )");
  EXPECT_EQ(d.actions[0].ivars, (std::vector<std::uint32_t>{1, 2}));
  EXPECT_EQ(d.actions[0].precondition.equalities.size(), 2u);
}

TEST(DomainReader, AllowsIvarsToDifferFromConstants) {
  // Only `(= ?ivar constant)` binds an Ivar; `(not (= ...))` does not.
  const bb::Domain d = read_domain(R"(
    (define (domain s) (:types food) (:constants poison - food)
      (:predicates (tasted ?f - food))
      (:action taste :parameters (?f - food) :ivars (?f)
        :precondition (not (= ?f poison)) :effect (tasted ?f)))
  )");
  EXPECT_EQ(d.actions[0].ivars, std::vector<std::uint32_t>{0});
  EXPECT_EQ(domain_error(R"((define (domain s) (:types food) (:constants poison - food)
      (:predicates (tasted ?f - food))
      (:action taste :parameters (?f - food) :ivars (?f)
        :precondition (= poison ?f) :effect (tasted ?f))))"),
            "d.pddl:4:23: ivar '?f' of action 'taste' may not be equated with the constant "
            "'poison'");
}

TEST(DomainReader, IvarsMustFollowParameters) {
  EXPECT_EQ(domain_error(R"((define (domain s) (:predicates (p ?x))
      (:action a :ivars (?x) :parameters (?x) :effect (p ?x))))"),
            "d.pddl:2:18: expected ':parameters', found ':ivars'");
  EXPECT_EQ(domain_error(R"((define (domain s) (:predicates (p ?x))
      (:action a :parameters (?x) :ivars ?x :effect (p ?x))))"),
            "d.pddl:2:42: expected a list of variables after ':ivars', found '?x'");
}

}  // namespace
}  // namespace ipem::pddl

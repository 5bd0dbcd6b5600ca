// What the reader accepts although a strict reading of the grammar would
// not, because competition files are written that way (docs/language.md,
// "Read leniently"): names in any case (kept as declared for output), a
// variable written against the name before it, a type under several
// parents, a problem naming another domain.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pddl/lexer.h"
#include "pddl/reader.h"
#include "test_support.h"

namespace ipem::pddl {
namespace {

namespace bb = ipem::blackboard;
using testing::domain_error;
using testing::example;
using testing::problem_error;

std::vector<std::string> atoms_of(std::string_view text) {
  Lexer lexer(text, "t.pddl");
  std::vector<std::string> atoms;
  for (Token t = lexer.next(); t.kind != Token::Kind::kEnd; t = lexer.next())
    atoms.emplace_back(t.text);
  return atoms;
}

bb::TypeId type_id(const bb::Domain& d, const std::string& name) {
  for (bb::TypeId t = 0; t < d.types.size(); ++t)
    if (d.symbols.key(d.types[t].name) == bb::SymbolTable::fold(name)) return t;
  ADD_FAILURE() << "no type " << name;
  return 0;
}

TEST(NameSpacing, AQuestionMarkStartsAVariable) {
  EXPECT_EQ(atoms_of("(aircraft?a)"), (std::vector<std::string>{"(", "aircraft", "?a", ")"}));
  EXPECT_EQ(atoms_of("(at?a?from)"), (std::vector<std::string>{"(", "at", "?a", "?from", ")"}));
  EXPECT_EQ(atoms_of("??x :parameters?y"),
            (std::vector<std::string>{"?", "?x", ":parameters", "?y"}));
  // A quoted word (a scenario's file name) is no name: it keeps its '?'.
  EXPECT_EQ(atoms_of("\"what?.pddl\""), (std::vector<std::string>{"\"what?.pddl\""}));
  Lexer lexer("(on?x ?y)", "t.pddl");
  lexer.next();
  lexer.next();
  const Token variable = lexer.next();
  EXPECT_EQ(variable.text, "?x");
  EXPECT_EQ(variable.position.column, 4u);
}

TEST(NameSpacing, TheSpacingExampleReadsAsIfSpaced) {
  const bb::PlanningTask task =
      read_files(example("spacing/domain.pddl"), example("spacing/taxi.pddl"));
  const bb::Domain& d = task.domain;
  ASSERT_EQ(d.predicates.size(), 4u);
  EXPECT_EQ(d.name_of(d.predicates[0]), "aircraft");
  EXPECT_EQ(d.predicates[2].parameters.size(), 2u);  // (at?a?p)
  ASSERT_EQ(d.actions.size(), 1u);
  EXPECT_EQ(d.actions[0].parameters.size(), 3u);  // (?a?from ?to)
  EXPECT_EQ(d.actions[0].precondition.literals.size(), 5u);
  EXPECT_EQ(d.actions[0].effects.size(), 2u);
  EXPECT_EQ(task.problem.goal_parameters.size(), 1u);  // (exists (?x)(at?x runway))
}

TEST(NameSpacing, AQuestionMarkWithoutANameIsRefusedWhereItStands) {
  EXPECT_EQ(domain_error("(define (domain d) (:predicates (p?)))"),
            "d.pddl:1:35: expected a variable name after '?'");
  EXPECT_EQ(domain_error("(define (domain d) (:predicates (p ?x))\n"
                         "  (:action a :parameters (?x) :precondition (p ?) :effect ()))"),
            "d.pddl:2:48: expected a variable name after '?'");
}

TEST(Spelling, NamesAreReadInAnyCaseAndKeepTheirDeclaredSpelling) {
  const bb::PlanningTask task =
      read_files(example("courier/domain.hddl"), example("courier/ordered.hddl"));
  const bb::Domain& d = task.domain;
  EXPECT_EQ(d.name, "Courier");
  EXPECT_EQ(task.problem.name, "ThreeParcels");
  EXPECT_EQ(d.name_of(d.types[type_id(d, "parcel")]), "Parcel");
  EXPECT_EQ(d.name_of(d.predicates[1]), "ParcelAt");
  EXPECT_EQ(d.name_of(d.tasks[1]), "GoTo");
  EXPECT_EQ(d.name_of(d.methods[0]), "M-Deliver");
  EXPECT_EQ(d.name_of(d.actions[1]), "PickUp");
  std::vector<std::string> objects;
  for (const bb::Object& o : task.problem.objects) objects.push_back(d.name_of(o));
  EXPECT_EQ(objects, (std::vector<std::string>{"Depot", "ParcelA", "ParcelB", "ParcelC",
                                               "GroundStation2", "Market", "Van1"}));
  // The symbol table agrees, so output that only has a symbol spells it too.
  EXPECT_EQ(d.symbols.name(task.problem.objects[4].name), "GroundStation2");
  EXPECT_EQ(d.symbols.key(task.problem.objects[4].name), "groundstation2");
}

TEST(Spelling, EachDeclarationKeepsItsOwnSpelling) {
  // The type `Truck`, the object `truck` and the variable `?TRUCK` are one
  // folded name; each prints as its own declaration wrote it.
  const bb::PlanningTask task = read_strings(
      "(define (domain d) (:types Truck) (:predicates (parked ?TRUCK - truck))"
      " (:action Park :parameters (?TRUCK - TRUCK) :effect (PARKED ?truck)))",
      "(define (problem p) (:domain D) (:objects truck - Truck) (:init) (:goal (Parked truck)))");
  const bb::Domain& d = task.domain;
  EXPECT_EQ(d.name_of(d.types[1]), "Truck");
  EXPECT_EQ(d.name_of(task.problem.objects[0]), "truck");
  EXPECT_EQ(d.name_of(d.actions[0]), "Park");
  EXPECT_EQ(d.name_of(d.predicates[0]), "parked");
  // Uses resolve whatever their case.
  EXPECT_EQ(task.problem.goal.literals.size(), 1u);
}

TEST(Spelling, MessagesSpellNamesAsDeclared) {
  EXPECT_EQ(domain_error("(define (domain d) (:types Block Place)"
                         " (:predicates (On ?b - Block ?p - Place))"
                         " (:action a :parameters (?x - block) :effect (on ?x ?x)))"),
            "d.pddl:1:133: variable '?x' of type 'Block' does not fit parameter 2 of 'On' "
            "(expected 'Place')");
}

TEST(Supertypes, ATypeDeclaredUnderTwoParentsIsBelowBoth) {
  const bb::PlanningTask task =
      read_files(example("supertypes/domain.pddl"), example("supertypes/milk-run.pddl"));
  const bb::Domain& d = task.domain;
  const bb::TypeId van = type_id(d, "Van");
  const bb::TypeId vehicle = type_id(d, "Vehicle");
  const bb::TypeId refrigerated = type_id(d, "Refrigerated");
  const bb::TypeId truck = type_id(d, "Truck");
  const bb::TypeId store = type_id(d, "ColdStore");
  EXPECT_EQ(d.types[van].parents, (std::vector<bb::TypeId>{vehicle, refrigerated}));
  EXPECT_TRUE(d.is_subtype(van, vehicle));
  EXPECT_TRUE(d.is_subtype(van, refrigerated));
  EXPECT_FALSE(d.is_subtype(truck, refrigerated));
  EXPECT_FALSE(d.is_subtype(store, vehicle));
  // The van fits both kinds of parameter; the truck and the store one each.
  const std::vector<bb::Object>& objects = task.problem.objects;
  EXPECT_TRUE(d.fits(objects[0].types, bb::TypeSpec{{vehicle}}));
  EXPECT_TRUE(d.fits(objects[0].types, bb::TypeSpec{{refrigerated}}));
  EXPECT_FALSE(d.fits(objects[1].types, bb::TypeSpec{{refrigerated}}));
  EXPECT_FALSE(d.fits(objects[2].types, bb::TypeSpec{{vehicle}}));
}

TEST(Supertypes, ArgumentChecksFollowTheDag) {
  const std::string types =
      "(define (domain d) (:types vehicle cold place - object van - vehicle van - cold"
      " truck - vehicle) (:predicates (at ?v - vehicle ?p - place) (chilled ?c - cold))";
  // A van is a vehicle and a cold thing: both atoms take it.
  EXPECT_NO_THROW(read_domain(types + " (:action a :parameters (?v - van ?p - place)"
                                      " :precondition (at ?v ?p) :effect (chilled ?v)))"));
  // A truck is a vehicle only.
  EXPECT_EQ(domain_error(types + "\n (:action a :parameters (?t - truck) :effect (chilled ?t)))"),
            "d.pddl:2:55: variable '?t' of type 'truck' does not fit parameter 1 of 'chilled' "
            "(expected 'cold')");
  // A vehicle might be no cold thing, even though vans are.
  EXPECT_EQ(domain_error(types + "\n (:action a :parameters (?v - vehicle) :effect (chilled ?v)))"),
            "d.pddl:2:57: variable '?v' of type 'vehicle' does not fit parameter 1 of 'chilled' "
            "(expected 'cold')");
  EXPECT_EQ(problem_error(types + ")",
                          "(define (problem p) (:domain d) (:objects t - truck) (:init (chilled t))"
                          " (:goal ()))"),
            "p.pddl:1:70: object 't' of type 'truck' does not fit parameter 1 of 'chilled' "
            "(expected 'cold')");
}

TEST(Supertypes, RepeatingAParentOrObjectAddsNothing) {
  const bb::Domain d =
      read_domain("(define (domain d) (:types van - vehicle van - vehicle van vehicle - object))");
  const bb::TypeId van = type_id(d, "van");
  // `van` alone means below `object`, which `vehicle` already is.
  EXPECT_EQ(d.types[van].parents, std::vector<bb::TypeId>{type_id(d, "vehicle")});
  EXPECT_EQ(d.types.size(), 3u);
}

TEST(Supertypes, EitherAndRepeatedDeclarationsCombine) {
  const bb::Domain d =
      read_domain("(define (domain d) (:types a b c - object x - (either a b) x - c))");
  EXPECT_EQ(d.types[type_id(d, "x")].parents,
            (std::vector<bb::TypeId>{type_id(d, "a"), type_id(d, "b"), type_id(d, "c")}));
}

TEST(DomainNames, TheMismatchExampleIsReadWithOneWarning) {
  std::vector<Diagnostic> warnings;
  ReadOptions options;
  options.warnings = &warnings;
  const bb::PlanningTask task =
      read_files(example("courier/domain.hddl"), example("courier/mismatch.hddl"), options);
  EXPECT_EQ(task.problem.domain_name, "courier_htn");
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].str(), example("courier/mismatch.hddl") +
                                   ":5:12: problem is for domain 'courier_htn', but the domain "
                                   "is 'Courier' (read anyway; --strict refuses it)");
}

}  // namespace
}  // namespace ipem::pddl

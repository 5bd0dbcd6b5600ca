#include <gtest/gtest.h>

#include <vector>

#include "pddl/reader.h"
#include "test_support.h"

namespace ipem::pddl {
namespace {

namespace bb = ipem::blackboard;
using testing::example;
using testing::name_of;
using testing::problem_error;
using testing::read_error_of;

TEST(ProblemReader, ReadsTheSussmanAnomaly) {
  const bb::PlanningTask task =
      read_files(example("blocks/domain.pddl"), example("blocks/sussman.pddl"));
  const bb::Domain& d = task.domain;
  const bb::Problem& p = task.problem;
  EXPECT_EQ(p.name, "sussman");
  EXPECT_EQ(p.domain_name, "blocks");
  EXPECT_EQ(p.location.file, example("blocks/sussman.pddl"));
  ASSERT_EQ(p.objects.size(), 6u);
  std::vector<std::string> names;
  for (const auto& o : p.objects) names.push_back(name_of(d, o.name));
  EXPECT_EQ(names, (std::vector<std::string>{"a", "b", "c", "t1", "t2", "t3"}));
  const bb::ObjectId a = 0, b = 1, c = 2, t1 = 3, t2 = 4, t3 = 5;
  const bb::PredicateId on = 0, clear = 1;
  EXPECT_EQ(
      p.init,
      (std::vector<bb::GroundAtom>{
          {on, {a, t1}}, {on, {c, a}}, {on, {b, t2}}, {clear, {c}}, {clear, {b}}, {clear, {t3}}}));
  ASSERT_TRUE(p.has_goal);
  EXPECT_FALSE(p.has_htn);
  using T = bb::Term;
  EXPECT_EQ(p.goal.literals,
            (std::vector<bb::Literal>{{{on, {T::constant(a), T::constant(b)}}, true},
                                      {{on, {T::constant(b), T::constant(c)}}, true}}));
}

constexpr const char* kDomain = R"((define (domain d)
  (:types place block - object)
  (:constants home - place)
  (:predicates (at ?x - block ?p - place) (free ?p - place)))
)";

TEST(ProblemReader, PutsConstantsFirstAndMergesRedeclaredOnes) {
  const bb::PlanningTask task = read_strings(kDomain, R"((define (problem p) (:domain D)
      (:requirements :strips :typing)
      (:objects b1 - block home shed - place)
      (:init (at b1 home) (free shed) (AT B1 HOME))
      (:goal (and (at b1 shed) (not (= home shed)) (not (free home))))))");
  const bb::Problem& p = task.problem;
  ASSERT_EQ(p.objects.size(), 3u);
  EXPECT_EQ(name_of(task.domain, p.objects[0].name), "home");  // the constant keeps ObjectId 0
  EXPECT_EQ(name_of(task.domain, p.objects[1].name), "b1");
  EXPECT_EQ(p.init.size(), 2u);  // the repeated fact is kept once
  EXPECT_EQ(p.goal.literals.size(), 2u);
  EXPECT_FALSE(p.goal.literals[1].positive);
  ASSERT_EQ(p.goal.equalities.size(), 1u);
  EXPECT_EQ(p.goal.equalities[0],
            (bb::Equality{bb::Term::constant(0), bb::Term::constant(2), false}));
  EXPECT_EQ(task.domain.constants.size(), 1u);
}

TEST(ProblemReader, RefusesVariablesInGoalsAndInit) {
  EXPECT_EQ(problem_error(kDomain, R"((define (problem p) (:domain d) (:objects b - block)
      (:init (free home)) (:goal (at b ?where))))"),
            "p.pddl:2:40: variables are not allowed in a goal outside 'exists', found '?where'");
  EXPECT_EQ(problem_error(kDomain, R"((define (problem p) (:domain d)
      (:init (free ?p)) (:goal (free home))))"),
            "p.pddl:2:20: variables are not allowed in ':init', found '?p'");
}

TEST(ProblemReader, RefusesNegativeAndNumericInitialFacts) {
  EXPECT_EQ(problem_error(kDomain, R"((define (problem p) (:domain d)
      (:init (not (free home))) (:goal (free home))))"),
            "p.pddl:2:15: negative literals are not allowed in ':init' (it lists what holds)");
  EXPECT_EQ(problem_error(kDomain, R"((define (problem p) (:domain d)
      (:init (= (cost) 3)) (:goal (free home))))"),
            "p.pddl:2:15: unsupported construct '=' in ':init' (numeric fluents)");
}

TEST(ProblemReader, NeedsInitAndAGoalOrATaskNetwork) {
  EXPECT_EQ(problem_error(kDomain, "(define (problem p) (:domain d) (:init))"),
            "p.pddl:1:40: expected '(:goal ...)' or '(:htn ...)', found ')'");
  EXPECT_EQ(problem_error(kDomain, "(define (problem p) (:domain d) (:goal (free home)))"),
            "p.pddl:1:52: expected '(:init ...)', found ')'");
  EXPECT_EQ(problem_error(kDomain, "(define (problem p) (:init) (:goal (free home)))"),
            "p.pddl:1:9: problem 'p' has no '(:domain NAME)' section");
}

TEST(ProblemReader, SaysWhichFileIsWhichWhenSwapped) {
  EXPECT_EQ(problem_error("(define (problem p) (:domain d) (:init) (:goal ()))", kDomain),
            "d.pddl:1:9: expected '(domain NAME)', found '(problem ...)' (this is a problem "
            "file)");
  EXPECT_EQ(problem_error(kDomain, kDomain),
            "p.pddl:1:9: expected '(problem NAME)', found '(domain ...)' (this is a domain file)");
}

TEST(ProblemReader, DomainNameMismatchIsAWarningUnlessStrict) {
  const std::string problem = "(define (problem p) (:domain Other) (:init) (:goal ()))";
  std::vector<Diagnostic> warnings;
  ReadOptions options;
  options.warnings = &warnings;
  const bb::PlanningTask task = read_strings(kDomain, problem, "d.pddl", "p.pddl", options);
  EXPECT_EQ(task.problem.domain_name, "Other");
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].str(),
            "p.pddl:1:30: problem is for domain 'Other', but the domain is 'd' (read anyway; "
            "--strict refuses it)");
  // Without a place for warnings the pair is read all the same.
  EXPECT_NO_THROW(read_strings(kDomain, problem, "d.pddl", "p.pddl"));

  options.strict_domain_name = true;
  warnings.clear();
  EXPECT_EQ(read_error_of([&] { read_strings(kDomain, problem, "d.pddl", "p.pddl", options); }),
            "p.pddl:1:30: problem is for domain 'Other', but the domain is 'd' (refused under "
            "--strict)");
  EXPECT_TRUE(warnings.empty());
  // Domain names are compared case-insensitively, like every name.
  EXPECT_NO_THROW(read_strings(kDomain, "(define (problem p) (:domain D) (:init) (:goal ()))",
                               "d.pddl", "p.pddl", options));
}

TEST(ProblemReader, ReadsSeveralProblemsForOneDomain) {
  bb::Domain domain = read_domain_file(example("blocks/domain.pddl"));
  const bb::Problem a = read_problem_file(domain, example("blocks/figure1.pddl"));
  const bb::Problem b = read_problem_file(domain, example("blocks/figure1-baby.pddl"));
  EXPECT_EQ(a.objects.size(), 14u);
  EXPECT_EQ(b.objects.size(), 14u);
  EXPECT_NE(a.init, b.init);
  EXPECT_EQ(a.goal.literals.size(), 2u);
}

TEST(ProblemReader, ReportsUnreadableFilesWithoutPosition) {
  const std::string missing = (testing::examples_dir() / "missing.pddl").string();
  EXPECT_EQ(read_error_of([&] { read_files(missing, missing); }),
            missing + ": cannot read file: No such file or directory");
  const std::string dir = testing::examples_dir().string();
  EXPECT_EQ(read_error_of([&] { read_domain_file(dir); }),
            dir + ": cannot read file: Is a directory");
  EXPECT_EQ(read_error_of([&] { read_files(example("blocks/domain.pddl"), missing); }),
            missing + ": cannot read file: No such file or directory");
}

}  // namespace
}  // namespace ipem::pddl

// Everything outside the supported language is refused at its position,
// whether or not a requirement announced it; and malformed forms say what
// was expected and what was found.

#include <gtest/gtest.h>

#include <string>

#include "pddl/reader.h"
#include "test_support.h"

namespace ipem::pddl {
namespace {

using testing::domain_error;
using testing::problem_error;

// "d.pddl:1:COL: " for the first occurrence of `needle` in one-line `text`.
std::string at_first(const std::string& text, const std::string& needle, std::size_t skip = 0) {
  const auto pos = text.find(needle);
  EXPECT_NE(pos, std::string::npos) << needle;
  return "d.pddl:1:" + std::to_string(pos + 1 + skip) + ": ";
}

TEST(Refusal, EveryRequirementOutsideTheSubset) {
  for (const std::string r :
       {":adl", ":conditional-effects", ":universal-preconditions", ":disjunctive-preconditions",
        ":numeric-fluents", ":fluents", ":durative-actions", ":derived-predicates",
        ":timed-initial-literals", ":preferences", ":constraints", ":action-costs",
        ":object-fluents", ":duration-inequalities", ":continuous-effects",
        ":no-such-requirement"}) {
    const std::string text = "(define (domain d) (:requirements :strips " + r + "))";
    EXPECT_EQ(domain_error(text), at_first(text, r) + "unsupported requirement " + r);
  }
  const std::string text = "(define (domain d) (:requirements strips))";
  EXPECT_EQ(domain_error(text),
            at_first(text, "strips") + "expected a requirement such as ':strips', found 'strips'");
}

TEST(Refusal, UnsupportedRequirementInAProblem) {
  EXPECT_EQ(
      problem_error("(define (domain d) (:predicates (p)))",
                    "(define (problem p) (:domain d) (:requirements :adl) (:init) (:goal ()))"),
      "p.pddl:1:48: unsupported requirement :adl");
}

struct Construct {
  std::string word;
  std::string meaning;
};

TEST(Refusal, ConstructsInPreconditions) {
  for (const Construct& c :
       std::initializer_list<Construct>{{"or", "disjunction"},
                                        {"imply", "implication"},
                                        {"forall", "universal quantification"},
                                        {"exists", "existential quantification"},
                                        {"<", "numeric comparison"},
                                        {">=", "numeric comparison"},
                                        {"preference", "preference"},
                                        {"when", "conditional effect"}}) {
    const std::string text =
        "(define (domain d) (:predicates (p)) (:action a :parameters () "
        ":precondition (and (p) (" +
        c.word + " (p) (p))) :effect ()))";
    EXPECT_EQ(domain_error(text), at_first(text, "(" + c.word + " ", 1) +
                                      "unsupported construct '" + c.word + "' (" + c.meaning + ")");
  }
}

TEST(Refusal, ConstructsInEffects) {
  for (const Construct& c : std::initializer_list<Construct>{{"when", "conditional effect"},
                                                             {"forall", "universal quantification"},
                                                             {"increase", "numeric effect"},
                                                             {"decrease", "numeric effect"},
                                                             {"assign", "numeric effect"},
                                                             {"scale-up", "numeric effect"},
                                                             {"scale-down", "numeric effect"},
                                                             {"or", "disjunction"}}) {
    const std::string text =
        "(define (domain d) (:predicates (p)) (:action a :parameters () "
        ":effect (and (p) (" +
        c.word + " (p) (p)))))";
    EXPECT_EQ(domain_error(text), at_first(text, "(" + c.word + " ", 1) +
                                      "unsupported construct '" + c.word + "' (" + c.meaning + ")");
  }
}

TEST(Refusal, ConstructsInGoalsAndConstraints) {
  const std::string domain =
      "(define (domain d) (:requirements :hierarchy) (:types t) (:predicates (p))"
      " (:task top :parameters (?x - t)) (:action a :parameters () :effect (p)))";
  for (const Construct& c : std::initializer_list<Construct>{{"always", "trajectory constraint"},
                                                             {"sometime", "trajectory constraint"},
                                                             {"or", "disjunction"}}) {
    const std::string problem =
        "(define (problem p) (:domain d) (:init) (:goal (and (" + c.word + " (p)))))";
    EXPECT_EQ(problem_error(domain, problem),
              "p.pddl:1:" + std::to_string(problem.find("(" + c.word) + 2) +
                  ": unsupported construct '" + c.word + "' (" + c.meaning + ")");
  }
  const std::string sort =
      "(define (problem p) (:domain d) (:objects o - t) (:htn :parameters (?x - t) :subtasks "
      "(top ?x) :constraints (and (not (sort ?x - t)))) (:init))";
  EXPECT_EQ(problem_error(domain, sort), "p.pddl:1:" + std::to_string(sort.find("(sort") + 2) +
                                             ": unsupported construct 'sort' (type constraint)");
  const std::string causal =
      "(define (problem p) (:domain d) (:objects o - t) (:htn :subtasks "
      "(top o) :causal-links ()) (:init))";
  EXPECT_EQ(problem_error(domain, causal),
            "p.pddl:1:" + std::to_string(causal.find(":causal") + 1) +
                ": unsupported keyword ':causal-links' in ':htn'");
}

TEST(Refusal, NumericTermsAndNestedNegation) {
  const std::string head = "(define (domain d) (:predicates (p ?x)) (:action a :parameters (?x) ";
  std::string text = head + ":precondition (= ?x (f ?x)) :effect ()))";
  EXPECT_EQ(
      domain_error(text),
      at_first(text, "(f ?x)") + "unsupported construct '=' on a function term (numeric fluents)");
  text = head + ":precondition (p 3) :effect ()))";
  EXPECT_EQ(domain_error(text), at_first(text, "3)") + "unsupported number '3' (numeric fluents)");
  text = head + ":precondition (not (and (p ?x) (p ?x))) :effect ()))";
  EXPECT_EQ(domain_error(text), at_first(text, "not (and") +
                                    "unsupported construct 'not' around 'and' (only atoms and "
                                    "'=' can be negated)");
  text = head + ":effect (= ?x ?x)))";
  EXPECT_EQ(domain_error(text),
            at_first(text, "= ?x ?x") + "'=' is a condition and may not appear in an effect");
  text = head + ":effect (not (not (p ?x)))))";
  EXPECT_EQ(domain_error(text),
            at_first(text, "(not (p") + "expected an atom inside 'not', found '(not ...)'");
}

TEST(Refusal, TimedInitialLiterals) {
  EXPECT_EQ(problem_error("(define (domain d) (:predicates (p)))",
                          "(define (problem p) (:domain d) (:init (at 5 (p))) (:goal (p)))"),
            "p.pddl:1:41: unsupported construct 'at' (timed initial literals)");
}

TEST(Refusal, UnknownAndMisplacedKeywordsAndSections) {
  const std::string head = "(define (domain d) (:predicates (p)) ";
  std::string text = head + "(:action a :parameters () :duration 3))";
  EXPECT_EQ(domain_error(text),
            at_first(text, ":duration") + "unsupported keyword ':duration' in ':action'");
  text = head + "(:action a :parameters () :effect (p) :effect (p)))";
  EXPECT_EQ(domain_error(text), at_first(text, ":effect (p) :effect", 12) +
                                    "expected ')', found ':effect' (repeated or out of order)");
  text = head + "(:action a :parameters () :effect (p) :precondition (p)))";
  EXPECT_EQ(domain_error(text),
            at_first(text, ":precondition") +
                "expected ')', found ':precondition' (repeated or out of order)");
  text = head + "(:action a :parameters () :effect))";
  EXPECT_EQ(domain_error(text),
            at_first(text, ":effect))", 7) + "expected a value after ':effect', found ')'");
  text = head + "(:action a :parameters () junk))";
  EXPECT_EQ(domain_error(text),
            at_first(text, "junk") +
                "expected ':ivars', ':precondition', ':effect' or ')', found 'junk'");
  text = head + "(:action a :parameters () :precondition :effect (p)))";
  EXPECT_EQ(domain_error(text),
            at_first(text, ":effect") + "expected a value after ':precondition', found ':effect'");
  text = head + "(:task t :parameters () :precondition (p)))";
  EXPECT_EQ(domain_error(text),
            at_first(text, ":precondition") + "unsupported keyword ':precondition' in ':task'");
  text = head + "(:init (p)))";
  EXPECT_EQ(domain_error(text),
            at_first(text, ":init") + "section ':init' belongs in a problem, not in a domain");
  text = head + "(:predicates (q)))";
  EXPECT_EQ(domain_error(text),
            at_first(text, ":predicates (q)") + "duplicate section ':predicates' (first at 1:20)");
  text = "(define (domain d) (:predicates (and ?x)))";
  EXPECT_EQ(domain_error(text),
            at_first(text, "and") + "'and' is a reserved word and cannot name a predicate");
  text = "(define (domain d) (:types t) (:constants c - (either t object)))";
  EXPECT_EQ(domain_error(text),
            at_first(text, "(either") + "unsupported construct 'either' in an object declaration");
  text = "(define (domain d) (:requirements :hierarchy) (:task go) (:action go :parameters ()))";
  EXPECT_EQ(domain_error(text), at_first(text, "go :parameters") +
                                    "action 'go' has the name of the task defined at 1:54");
  text = "(define (domain d) (:predicates (p ?x - )))";
  EXPECT_EQ(domain_error(text), at_first(text, ")))") + "expected a type after '-', found ')'");
  text = "(define (domain d) (:predicates (p x)))";
  EXPECT_EQ(domain_error(text), at_first(text, "x)") + "expected a variable, found 'x'");
  text = "(define (domain d) (:types object - thing))";
  EXPECT_EQ(domain_error(text), at_first(text, "thing") +
                                    "type 'object' is the root of the hierarchy and has no parent");
  text = "(define (domain d) (:predicates (p)) (:action a :parameters () :effect p))";
  EXPECT_EQ(domain_error(text), at_first(text, ":effect p", 8) + "expected an effect, found 'p'");
  text =
      "(define (domain d) (:predicates (p ?x)) (:action a :parameters (?x ?y) "
      ":precondition (p ?x ?y) :effect ()))";
  EXPECT_EQ(domain_error(text),
            at_first(text, "p ?x ?y") + "predicate 'p' takes 1 argument, found 2");
}

TEST(Refusal, HeadersThatAreNotPddl) {
  EXPECT_EQ(domain_error("(defun f (x) x)"), "d.pddl:1:2: expected 'define', found 'defun'");
  EXPECT_EQ(domain_error("  ; only a comment\n"),
            "d.pddl:2:1: expected '(define', found end of file");
  EXPECT_EQ(domain_error("(define)"), "d.pddl:1:8: expected '(domain NAME)', found ')'");
  EXPECT_EQ(domain_error("(define (domain))"),
            "d.pddl:1:16: expected '(domain NAME)', found '(domain)'");
  EXPECT_EQ(domain_error("(define (domain ?x))"),
            "d.pddl:1:17: expected a domain name, found '?x'");
  EXPECT_EQ(domain_error("(define (domain d) predicates)"),
            "d.pddl:1:20: expected a section such as '(:predicates ...)', found 'predicates'");
}

}  // namespace
}  // namespace ipem::pddl

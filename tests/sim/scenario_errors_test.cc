// Scenario files refused for their files and their structure: missing or
// unreadable files (naming which), files that are not scenarios, sections
// unknown, repeated or missing, parentheses, trailing text. Every refusal is
// a pddl::ReadError at file:line:col. Wrong names and values are in
// scenario_values_test.cc.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "pddl/diagnostic.h"
#include "scenario_test_support.h"
#include "sim/scenario.h"

namespace ipem::sim {
namespace {

using namespace ipem::sim::testing;

std::filesystem::path error_file(const std::string& name) {
  return scenarios_dir() / "errors" / name;
}

std::filesystem::path example_domains() { return scenarios_dir().parent_path() / "domains"; }

// The error reading `file` throws.
pddl::ReadError error_reading(const std::filesystem::path& file) {
  try {
    read_scenario(file);
  } catch (const pddl::ReadError& error) {
    return error;
  }
  throw std::logic_error("accepted " + file.string());
}

TEST(ScenarioErrorsTest, AMissingScenarioFileIsNamedAsTheScenario) {
  const auto file = error_file("no-such.scenario");
  const pddl::ReadError error = error_reading(file);
  EXPECT_EQ(error.diagnostic().file, file.string());
  EXPECT_EQ(error.diagnostic().line, 0u);
  EXPECT_EQ(error.diagnostic().message, "cannot read the scenario file: No such file or directory");
}

TEST(ScenarioErrorsTest, AMissingDomainFileIsReportedAtItsSection) {
  const pddl::ReadError error = error_reading(error_file("missing_domain.scenario"));
  EXPECT_EQ(error.diagnostic().where(), error_file("missing_domain.scenario").string() + ":3:12");
  EXPECT_EQ(error.diagnostic().message, "cannot read the domain file '" +
                                            error_file("no-such-domain.pddl").string() +
                                            "': No such file or directory");
}

TEST(ScenarioErrorsTest, AMissingProblemFileIsReportedAtItsSection) {
  const pddl::ReadError error = error_reading(error_file("missing_problem.scenario"));
  EXPECT_EQ(error.diagnostic().where(), error_file("missing_problem.scenario").string() + ":4:13");
  EXPECT_EQ(error.diagnostic().message,
            "cannot read the problem file '" +
                (example_domains() / "blocks" / "no-such-problem.pddl").string() +
                "': No such file or directory");
}

TEST(ScenarioErrorsTest, ADomainThatFailsToReadPassesItsOwnErrorThrough) {
  const pddl::ReadError error = error_reading(error_file("bad_domain.scenario"));
  EXPECT_EQ(error.diagnostic().file,
            (example_domains() / "errors" / "undefined_predicate.pddl").string());
  EXPECT_EQ(error.diagnostic().line, 9u);
  EXPECT_NE(error.diagnostic().message.find("onn"), std::string::npos) << error.what();
}

TEST(ScenarioErrorsTest, APddlDomainOrProblemIsNotAScenario) {
  const auto domain = example_domains() / "blocks" / "domain.pddl";
  const pddl::ReadError error = error_reading(domain);
  EXPECT_EQ(error.diagnostic().where(), domain.string() + ":5:9");
  EXPECT_NE(error.diagnostic().message.find("this is a PDDL domain, not a scenario"),
            std::string::npos)
      << error.what();
  expect_refused("(define (problem p) (:domain blocks))", "1:9",
                 "this is a PDDL problem, not a scenario");
}

TEST(ScenarioErrorsTest, TextThatIsNotADefineIsRefusedAtItsStart) {
  expect_refused("", "1:1", "expected '(define (scenario NAME) ...)', found end of file");
  expect_refused("; only a comment\n", "2:1", "found end of file");
  expect_refused("hello world", "1:1", "found 'hello'");
  expect_refused("(scenario x)", "1:2", "expected 'define', found 'scenario'");
}

TEST(ScenarioErrorsTest, TheHeaderMustNameTheScenario) {
  expect_refused("(define)", "1:8", "expected '(scenario NAME)' after 'define'");
  expect_refused("(define (scenerio x))", "1:9", "expected '(scenario NAME)', found '(scenerio");
  expect_refused("(define (scenario))", "1:9", "expected one name in '(scenario NAME)'");
  expect_refused("(define (scenario a b))", "1:9", "expected one name in '(scenario NAME)'");
}

TEST(ScenarioErrorsTest, AnUnknownSectionListsTheKnownOnes) {
  expect_refused(
      blocks_scenario("  (:seeds 1)"), "4:3",
      "unknown section '(:seeds ...)'; a scenario has :domain, :problem, "
      ":effectors, :seed, :horizon, :cycle-time, :action, :event, :failure and :random-events");
  expect_refused(blocks_scenario("  seed"), "4:3",
                 "expected a section such as '(:domain \"FILE\")', found 'seed'");
  expect_refused(blocks_scenario("  ()"), "4:3", "expected a section");
}

TEST(ScenarioErrorsTest, ASectionAllowedOnceCannotBeRepeated) {
  expect_refused(blocks_scenario("  (:seed 1)\n  (:seed 2)"), "5:3",
                 "section ':seed' is given twice (first at 4:3)");
  expect_refused(blocks_scenario("  (:domain \"../domains/blocks/domain.pddl\")"), "4:3",
                 "section ':domain' is given twice (first at 2:3)");
  expect_refused(blocks_scenario("  (:random-events :rate 0)\n  (:random-events :rate 0)"), "5:3",
                 "section ':random-events' is given twice");
  expect_refused(blocks_scenario("  (:action move)\n  (:action move)"), "5:3",
                 "a second (:action move ...); the first is at 4:3");
}

TEST(ScenarioErrorsTest, DomainAndProblemAreRequired) {
  expect_refused("(define (scenario t)\n  (:problem \"../domains/blocks/figure1.pddl\"))", "1:1",
                 "the scenario has no (:domain \"FILE\") section");
  expect_refused("(define (scenario t)\n  (:domain \"../domains/blocks/domain.pddl\"))", "1:1",
                 "the scenario has no (:problem \"FILE\") section");
}

TEST(ScenarioErrorsTest, AFileNameIsOneAtom) {
  expect_refused("(define (scenario t)\n  (:domain \"my domain.pddl\"))", "2:12",
                 "a file name cannot contain spaces");
  expect_refused("(define (scenario t)\n  (:domain (domain.pddl)))", "2:12",
                 "expected a file name such as");
  expect_refused("(define (scenario t)\n  (:domain a.pddl b.pddl))", "2:3",
                 "(:domain ...) takes one value, found 2");
  expect_refused("(define (scenario t)\n  (:domain))", "2:3", "takes one value, found 0");
}

TEST(ScenarioErrorsTest, UnbalancedParenthesesAreFound) {
  const pddl::ReadError error = error_reading(error_file("unclosed.scenario"));
  EXPECT_EQ(error.diagnostic().where(), error_file("unclosed.scenario").string() + ":5:3");
  EXPECT_NE(error.diagnostic().message.find("unbalanced parentheses"), std::string::npos)
      << error.what();
  expect_refused(blocks_scenario("  (:seed 1)))"), "4:13", "unbalanced parentheses");
  expect_refused("(define (scenario t)", "1:1", "unbalanced parentheses");
}

TEST(ScenarioErrorsTest, NothingMayFollowTheScenario) {
  expect_refused(blocks_scenario("") + "(:seed 1)\n", "4:1", "but the file goes on at 5:1");
  expect_refused(blocks_scenario("") + "junk", "4:1", "but the file goes on at 5:1");
}

}  // namespace
}  // namespace ipem::sim

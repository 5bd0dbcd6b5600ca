// The template's own tests: fewest-fixes-first ranking agenda tasks, through
// its static library, and the conformance kit's checks on the module ipem
// loads (FEWEST_FIXES_FIRST_MODULE), one GoogleTest test per check.

#include <gtest/gtest.h>

#include <exception>
#include <iostream>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "blackboard/plan.h"
#include "conformance/gtest.h"
#include "fewest_fixes_first.h"
#include "knowledge_sources/plugin_api.h"
#include "pddl/reader.h"

namespace {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;

constexpr std::string_view kDomain = R"(
(define (domain lamps)
  (:requirements :strips)
  (:predicates (lit ?l))
  (:action switch-on :parameters (?l) :effect (lit ?l))))";

constexpr std::string_view kProblem = R"(
(define (problem one-lamp) (:domain lamps)
  (:objects a)
  (:init)
  (:goal (lit a))))";

std::unique_ptr<ks::Strategy> fewest_fixes_first_strategy() {
  const ks::StrategyInfo info = fewest_fixes_first::fewest_fixes_first_info();
  return fewest_fixes_first::fewest_fixes_first_factory()(
      ks::OptionValues::parse("strategy 'fewest-fixes-first'", info.options, {}));
}

// `count` fixes of kind 0.
std::vector<ks::Fix> fixes(std::size_t count) { return std::vector<ks::Fix>(count, ks::Fix{}); }

TEST(FewestFixesFirst, PrefersTheTaskWithFewerFixes) {
  const bb::PlanningTask task = ipem::pddl::read_strings(kDomain, kProblem);
  const bb::Plan plan(task);
  const std::unique_ptr<ks::Strategy> strategy = fewest_fixes_first_strategy();

  // The fix count decides before the class name and the flaw...
  const ks::FixedAgendaEntry forced({0, {7}}, "unsupported-precondition", fixes(1));
  const ks::FixedAgendaEntry choice({0, {2}}, "unresolved-conflict", fixes(3));
  EXPECT_TRUE(strategy->prefer(plan, forced, choice));
  EXPECT_FALSE(strategy->prefer(plan, choice, forced));
  // ... and a dead end (no fix) comes before a forced move.
  const ks::FixedAgendaEntry dead_end({1, {9}}, "unexpanded-action", fixes(0));
  EXPECT_TRUE(strategy->prefer(plan, dead_end, forced));
  // Equal counts: by class name, then by the flaw.
  const ks::FixedAgendaEntry other_choice({0, {1}}, "unsupported-precondition", fixes(3));
  EXPECT_TRUE(strategy->prefer(plan, choice, other_choice));
  const ks::FixedAgendaEntry later_choice({0, {4}}, "unresolved-conflict", fixes(3));
  EXPECT_TRUE(strategy->prefer(plan, choice, later_choice));
  EXPECT_FALSE(strategy->prefer(plan, choice, choice));
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  try {
    // Conformance_ipem_template_fewest_fixes_first.fewest_fixes_first_<check>
    ipem::conformance::register_tests(FEWEST_FIXES_FIRST_MODULE);
  } catch (const std::exception& e) {  // not a plugin: the message says why
    std::cerr << e.what() << '\n';
    return 2;
  }
  return RUN_ALL_TESTS();
}

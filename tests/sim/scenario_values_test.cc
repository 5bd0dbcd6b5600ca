// Scenario files refused for what their sections say: unknown actions,
// objects, predicates, effects and Ivar parameters, wrong arities and types,
// bad times, delays after the duration, bad probabilities, occurrences and
// modes, effector counts. Each refusal points at the offending atom or list.

#include <gtest/gtest.h>

#include "scenario_test_support.h"

namespace ipem::sim {
namespace {

using namespace ipem::sim::testing;

TEST(ScenarioValuesTest, UnknownActionsListTheDomainsActions) {
  expect_refused(blocks_scenario("  (:action mvoe)"), "4:12",
                 "unknown action 'mvoe'; the domain's actions are move");
  expect_refused(blocks_scenario("  (:failure jump :occurrence 1)"), "4:13",
                 "unknown action 'jump'");
  expect_refused(blocks_scenario("  (:action ?move)"), "4:12", "expected an action name");
  expect_refused(blocks_scenario("  (:action)"), "4:3", "expected '(:action NAME ...)'");
}

TEST(ScenarioValuesTest, GroundLiteralsNeedKnownPredicatesAndObjectsOfTheRightType) {
  expect_refused(blocks_scenario("  (:event 1 (on d table))"), "4:19",
                 "unknown object 'table'; the problem's objects are a, b, c");
  expect_refused(blocks_scenario("  (:event 1 (onn d c))"), "4:14",
                 "unknown predicate 'onn'; the domain has on and clear");
  expect_refused(blocks_scenario("  (:event 1 (on r1 d))"), "4:17",
                 "object 'r1' is not a block, as argument 1 of (on ...) requires");
  expect_refused(blocks_scenario("  (:event 1 (clear ?x))"), "4:20",
                 "expected an object name, found '?x' (literals here are ground)");
  expect_refused(blocks_scenario("  (:event 1 (and))"), "4:13",
                 "expected at least one literal in '(and ...)'");
  expect_refused(blocks_scenario("  (:event 1 clear)"), "4:13", "expected a literal such as");
  expect_refused(blocks_scenario("  (:event 1 (not (clear a) (clear b)))"), "4:13",
                 "expected '(not (predicate ...))' with one atom inside");
  expect_refused(
      blocks_scenario("  (:failure move :occurrence 1 :mode side-effects :side-effects (on x c))"),
      "4:69", "unknown object 'x'");
  expect_refused(blocks_scenario("  (:random-events :rate 1 :candidates (clear zz))"), "4:46",
                 "unknown object 'zz'");
}

TEST(ScenarioValuesTest, WrongArityIsReportedForLiteralsAndSections) {
  expect_refused(blocks_scenario("  (:event 1 (on d))"), "4:13",
                 "(on ...) takes 2 arguments, found 1");
  expect_refused(blocks_scenario("  (:event 1 (clear a b))"), "4:13",
                 "(clear ...) takes 1 arguments, found 2");
  expect_refused(blocks_scenario("  (:seed 1 2)"), "4:3", "(:seed ...) takes one value, found 2");
  expect_refused(blocks_scenario("  (:event 1)"), "4:3", "expected '(:event TIME CHANGES)'");
  expect_refused(blocks_scenario("  (:action move :duration)"), "4:26",
                 "':duration' needs 1 value, found ')'");
  expect_refused(blocks_scenario("  (:action move :delay (clear ?from) :duration 2)"), "4:38",
                 "':delay' needs 2 values, found ':duration'");
}

TEST(ScenarioValuesTest, EffectsAreNamedAsWrittenInTheSchema) {
  expect_refused(blocks_scenario("  (:action move :delay (clear ?to) 1)"), "4:24",
                 "action 'move' has no effect written '(clear ...)'; its effects are "
                 "(on ?b ?to), (clear ?from), (not (on ?b ?from)) and (not (clear ?to))");
  expect_refused(blocks_scenario("  (:action move :delay (not (clear ?from)) 1)"), "4:24",
                 "has no effect written '(not ...)'");
  expect_refused(blocks_scenario("  (:failure move :occurrence 1 :mode partial :effects "
                                 "((clear ?from) (on ?x ?to)))"),
                 "4:70", "has no effect written '(on ...)'");
  expect_refused(blocks_scenario("  (:failure move :occurrence 1 :mode partial :effects on)"),
                 "4:55", "expected a list of effects such as '((clear ?from))' or '()'");
  expect_refused(blocks_scenario("  (:action move :delay (clear ?from) 1 :delay (clear ?from) 2)"),
                 "4:47", "a second :delay for (clear ?from); the first is at 4:24");
}

TEST(ScenarioValuesTest, SenseNeedsAnIvarParameterAndAnObjectOfItsType) {
  expect_refused(dinner_scenario("  (:action ask :sense ?food fondue)"), "4:23",
                 "action 'ask' has no parameter '?food'; its parameters are ?p and ?thing");
  expect_refused(dinner_scenario("  (:action ask :sense ?p sandy)"), "4:23",
                 "parameter '?p' of 'ask' is not an Ivar, so the world does not reveal it; "
                 "its Ivars are ?thing");
  expect_refused(dinner_scenario("  (:action go :sense ?to home)"), "4:22", "'go' has no Ivars");
  expect_refused(dinner_scenario("  (:action ask :sense thing fondue)"), "4:23",
                 "expected an Ivar parameter such as '?thing', found 'thing'");
  expect_refused(dinner_scenario("  (:action ask :sense ?thing sandy)"), "4:30",
                 "object 'sandy' is not a food, as parameter '?thing' of 'ask' requires");
  expect_refused(dinner_scenario("  (:action ask :sense ?thing caviar)"), "4:30",
                 "unknown object 'caviar'");
  expect_refused(dinner_scenario("  (:action ask :sense ?thing pizza :sense ?thing sushi)"), "4:43",
                 "a second :sense for '?thing'");
}

TEST(ScenarioValuesTest, OptionsAreKnownAndGivenOnce) {
  expect_refused(blocks_scenario("  (:action move :length 3)"), "4:17",
                 "unknown keyword ':length' in (:action move ...); expected :duration, "
                 ":timeout, :delay or :sense");
  expect_refused(blocks_scenario("  (:action move 3)"), "4:17",
                 "expected a keyword of (:action move ...)");
  expect_refused(blocks_scenario("  (:action move :duration 1 :duration 2)"), "4:29",
                 "':duration' is given twice in (:action move ...) (first at 4:17)");
  expect_refused(blocks_scenario("  (:failure move :occurrence 1 :chance 2)"), "4:32",
                 "unknown keyword ':chance' in (:failure move ...)");
}

TEST(ScenarioValuesTest, TimesAreNonNegativeNumbersAndDurationsPositive) {
  expect_refused(blocks_scenario("  (:action move :duration -1)"), "4:27",
                 "expected the duration of move (a number > 0), found '-1'");
  expect_refused(blocks_scenario("  (:action move :duration four)"), "4:27",
                 "expected the duration of move (a number > 0), found 'four'");
  expect_refused(blocks_scenario("  (:action move :duration 0)"), "4:27", "(a number > 0)");
  expect_refused(blocks_scenario("  (:action move :duration inf)"), "4:27", "found 'inf'");
  expect_refused(blocks_scenario("  (:action move :timeout 0)"), "4:26",
                 "expected the time-out of move (a number > 0)");
  expect_refused(blocks_scenario("  (:action move :delay (clear ?from) -1)"), "4:38",
                 "expected a delay (a number >= 0), found '-1'");
  expect_refused(blocks_scenario("  (:event -0.5 (clear t3))"), "4:11",
                 "expected the time of the event (a number >= 0), found '-0.5'");
  expect_refused(blocks_scenario("  (:event soon (clear t3))"), "4:11", "found 'soon'");
  expect_refused(blocks_scenario("  (:horizon 0)"), "4:13", "expected a horizon (a number > 0)");
  expect_refused(blocks_scenario("  (:random-events :rate -1 :candidates (clear a))"), "4:25",
                 "expected a rate (a number >= 0)");
  expect_refused(blocks_scenario("  (:seed -3)"), "4:10", "expected a seed (a whole number >= 0)");
}

TEST(ScenarioValuesTest, ADelayCannotComeAfterTheDuration) {
  expect_refused(blocks_scenario("  (:action move :duration 2 :delay (clear ?from) 3)"), "4:50",
                 "the delay of (clear ?from) (3) is after the end of 'move' (its duration is 2)");
  expect_refused(blocks_scenario("  (:action move :delay (clear ?from) 1.5)"), "4:38",
                 "(its default duration is 1)");
  // The duration may be given after the failure that needs it.
  expect_refused(blocks_scenario("  (:failure move :occurrence 1 :mode side-effects "
                                 ":side-effect-delay 5)\n  (:action move :duration 4)"),
                 "4:70",
                 "the side-effect delay (5) is after the end of 'move' (its duration is 4)");
}

TEST(ScenarioValuesTest, FailureRulesNeedOneWayToMatchAndAKnownMode) {
  expect_refused(blocks_scenario("  (:failure move :probability 1.5)"), "4:31",
                 "expected a probability (a number in [0, 1]), found '1.5'");
  expect_refused(blocks_scenario("  (:failure move :probability -0.1)"), "4:31",
                 "expected a probability");
  expect_refused(blocks_scenario("  (:failure move :occurrence 0)"), "4:30",
                 "expected which start fails (1 for the first), found '0'");
  expect_refused(blocks_scenario("  (:failure move :occurrence 1.5)"), "4:30",
                 "(a whole number >= 0), found '1.5'");
  expect_refused(blocks_scenario("  (:failure move :occurrence 1 :probability 0.5)"), "4:32",
                 "has both :occurrence and :probability");
  expect_refused(
      blocks_scenario("  (:failure move :mode hang)"), "4:3",
      "(:failure move ...) needs :occurrence N (the n-th start fails) or :probability P");
  expect_refused(blocks_scenario("  (:failure move :occurrence 1 :mode broken)"), "4:38",
                 "unknown failure mode 'broken'; expected nothing, partial, side-effects or hang");
  expect_refused(blocks_scenario("  (:failure move :occurrence 1 :side-effects (on d c))"), "4:32",
                 ":side-effects needs ':mode side-effects' in (:failure move ...)");
  expect_refused(blocks_scenario("  (:failure move :occurrence 1 :mode hang :side-effect-delay 1)"),
                 "4:43", ":side-effect-delay needs ':mode side-effects'");
  expect_refused(blocks_scenario("  (:failure move :occurrence 1 :effects ())"), "4:32",
                 ":effects has no use in mode nothing");
}

TEST(ScenarioValuesTest, EffectorsAndRandomEventsAreChecked) {
  expect_refused(blocks_scenario("  (:effectors 0)"), "4:15",
                 "expected a number of effectors from 1 to 1024, found '0'");
  expect_refused(blocks_scenario("  (:effectors 100000)"), "4:15", "from 1 to 1024");
  expect_refused(blocks_scenario("  (:effectors two)"), "4:15",
                 "expected a number of effectors (a whole number >= 0), found 'two'");
  expect_refused(blocks_scenario("  (:random-events :rate 1)"), "4:3",
                 "(:random-events ...) with a rate > 0 needs :candidates (and ...)");
  expect_refused(blocks_scenario("  (:random-events :candidates (clear a))"), "4:3",
                 "(:random-events ...) needs :rate");
}

}  // namespace
}  // namespace ipem::sim

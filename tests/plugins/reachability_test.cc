// The relaxed reachability behind reduce's prune-unreachable option.

#include "plugins/reduce/reachability.h"

#include <gtest/gtest.h>

#include <thread>

#include "tests/plugins/plugin_test_support.h"

namespace ipem::plugins::testing {
namespace {

using reduce::kNew;

// Rooms r1-r2-r3 in a row; the key to r2 lies in r1, no key opens r3, and
// nothing ever makes (magic) true.
constexpr std::string_view kKeysDomain = R"(
(define (domain keys)
  (:requirements :strips :typing :negative-preconditions :equality)
  (:types room key)
  (:predicates (at ?r - room) (key-at ?k - key ?r - room) (has ?k - key)
               (opens ?k - key ?r - room) (next ?a ?b - room) (lit ?r - room) (magic))
  (:action take :parameters (?k - key ?r - room)
    :precondition (and (at ?r) (key-at ?k ?r)) :effect (has ?k))
  (:action go :parameters (?from ?to - room ?k - key)
    :precondition (and (at ?from) (next ?from ?to) (has ?k) (opens ?k ?to) (not (= ?from ?to)))
    :effect (and (at ?to) (not (at ?from))))
  (:action switch-on :parameters (?r - room)
    :precondition (and (at ?r) (not (lit ?r))) :effect (lit ?r))
  (:action wave :parameters (?r - room)
    :precondition (magic) :effect (lit ?r))
  (:action teleport :parameters (?r - room)
    :precondition (and (lit ?r) (at ?r) (= ?r ?r)) :effect (magic)))
)";

constexpr std::string_view kKeysProblem = R"(
(define (problem dark-end) (:domain keys)
  (:objects r1 r2 r3 - room k1 - key)
  (:init (at r1) (key-at k1 r1) (opens k1 r2) (next r1 r2) (next r2 r3))
  (:goal (lit r3)))
)";

TEST(RelaxedReachability, FollowsAddEffectsToTheFixpoint) {
  const bb::PlanningTask task = read_text(kKeysDomain, kKeysProblem);
  const reduce::RelaxedReachability reachability(task);
  auto atom = [&](const std::string& predicate_name, std::vector<std::string> args) {
    bb::GroundAtom result{predicate(task, predicate_name), {}};
    for (const std::string& arg : args) result.args.push_back(object(task, arg));
    return result;
  };
  EXPECT_TRUE(reachability.reached(atom("has", {"k1"})));
  EXPECT_TRUE(reachability.reached(atom("at", {"r2"})));
  EXPECT_FALSE(reachability.reached(atom("at", {"r3"})));  // no key opens r3
  EXPECT_TRUE(reachability.reached(atom("lit", {"r2"})));
  // switch-on lights a room it reaches; teleport then makes magic, which
  // makes wave applicable: reachability is transitive over the relaxation.
  for (const char* name : {"take", "go", "switch-on", "teleport", "wave"})
    EXPECT_TRUE(reachability.reachable(action(task, name))) << name;
  EXPECT_TRUE(reachability.reached(atom("magic", {})));
  EXPECT_TRUE(reachability.reached(atom("lit", {"r3"})));  // by wave, never in r3
  // init: 5 atoms; then has k1, at r2, lit r1, lit r2, magic, lit r3 (by wave).
  EXPECT_EQ(reachability.reached_count(), 11u);
}

TEST(RelaxedReachability, AnActionWithAnUnreachablePreconditionIsPruned) {
  // Without teleport's magic, wave is dead, and so is anything needing it.
  std::string domain(kKeysDomain);
  const std::size_t teleport = domain.find("  (:action teleport");
  domain = domain.substr(0, teleport) + ")\n";
  const bb::PlanningTask task = read_text(domain, kKeysProblem);
  const reduce::RelaxedReachability reachability(task);
  EXPECT_TRUE(reachability.reachable(action(task, "switch-on")));
  EXPECT_FALSE(reachability.reachable(action(task, "wave")));

  bb::Plan plan(task);
  const ks::Flaw goal = flaw(bb::kEndStep, 0);  // lit(r3)
  const auto pruned = make_reduce();
  EXPECT_EQ(summarize(pruned->fixes(plan, goal)),
            (FixSummary{{kNew, action(task, "switch-on"), 0}}));
  const auto unpruned = make_reduce({"prune-unreachable=false"});
  EXPECT_EQ(summarize(unpruned->fixes(plan, goal)),
            (FixSummary{{kNew, action(task, "switch-on"), 0}, {kNew, action(task, "wave"), 0}}));
}

TEST(ReachabilityCache, ComputesOncePerTaskForEveryThread) {
  const bb::PlanningTask first = read_text(kKeysDomain, kKeysProblem);
  const bb::PlanningTask second = read_example("blocks/domain.pddl", "blocks/sussman.pddl");
  const reduce::ReachabilityCache cache;
  std::vector<std::shared_ptr<const reduce::RelaxedReachability>> seen(8);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < seen.size(); ++i)
    threads.emplace_back([&, i] { seen[i] = cache.get(i % 2 == 0 ? first : second); });
  for (std::thread& thread : threads) thread.join();
  for (std::size_t i = 2; i < seen.size(); ++i) EXPECT_EQ(seen[i], seen[i % 2]);
  EXPECT_NE(seen[0], seen[1]);
  EXPECT_EQ(seen[0]->reached_count(), 11u);
  EXPECT_TRUE(seen[1]->reachable(action(second, "move")));
}

}  // namespace
}  // namespace ipem::plugins::testing

// The default strategy's repair as the search sees it: after the world
// moved something the plan relies on, the partial plan follows the adapted
// guide, and the search refines every plan it rates on that way instead of
// rating the alternatives beside it first. A detour of several steps (a
// letter carried to the other city, which the plan must now fly back) is
// where the difference shows: each step the guide's bridge adds opens new
// preconditions, and a plan rated by those looked worse than its parent.

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "scheduler/executive_test_support.h"  // tests/scheduler

namespace ipem::scheduler {
namespace {

using testing::ExecutiveRun;
using testing::scenario_path;
using Kind = TraceEvent::Kind;

// Two cities, a truck in each and one airplane (examples/domains/logistics).
// Before anything has finished, someone carries the letter from the south
// airport to the north office: the south truck's short trip becomes a
// detour through both cities.
constexpr const char* kLetterCarriedNorth = R"((define (scenario letter-carried-north)
  (:domain "../domains/logistics/domain.pddl")
  (:problem "../domains/logistics/two-cities.pddl")
  (:effectors 2)
  (:horizon 200)
  (:cycle-time 0.001)
  (:action drive :duration 2)
  (:action fly :duration 3)
  (:event 0.5 (and (not (at letter south-airport)) (at letter north-office)))))";

// One arm: c dropped on a while the plan to stack a on b is being made.
// The bridge (unstack c, put it down) goes before pick-up a, whose
// arm-empty from BEGIN the adapted guide gives to put-down c: that range
// is taken back (retract-range) before anything else.
constexpr const char* kBlockDroppedOnTheFirst = R"((define (scenario block-dropped-on-the-first)
  (:domain "../domains/blocks-arm/domain.pddl")
  (:problem "../domains/blocks-arm/stack-two.pddl")
  (:effectors 1)
  (:horizon 100)
  (:cycle-time 0.001)
  (:event 0.007 (and (not (on-table c)) (not (clear a)) (on c a)))))";

// The scheduler's counts from the first observation to the next start.
struct RepairCounts {
  bool repaired = false;
  std::uint64_t expanded = 0;  // plans refined
  std::uint64_t put_back = 0;  // plans rated and put back behind a better one
};

RepairCounts run_to_the_goals(const char* scenario, std::string& trace) {
  ExecutiveRun run(sim::read_scenario_text(scenario, scenario_path("test.scenario")), "best-first");
  bool repairing = false;
  Statistics at_observation;
  RepairCounts repair;
  run.watch = [&](const TraceEvent& event, const blackboard::Plan&) {
    const Statistics& now = run.executive->scheduler().statistics();
    if (event.kind == Kind::kObserved && !repair.repaired && !repairing) {
      repairing = true;
      at_observation = now;
    } else if (repairing && event.kind == Kind::kStarted) {
      repairing = false;
      repair.repaired = true;
      repair.put_back = now.put_back - at_observation.put_back;
      repair.expanded = now.plans_expanded - at_observation.plans_expanded;
    }
  };
  const ExecutionResult& result = run.run();
  trace = run.dump();
  EXPECT_EQ(result.outcome, ExecutionOutcome::kGoalsAchieved) << trace;
  EXPECT_EQ(result.restarts, 0u) << trace;
  return repair;
}

// Each step the guide's bridge adds opens preconditions of its own; the
// plan is no further from the guide for them (the strategy's tie-break
// counts only the open conditions of the steps the guide keeps).
TEST(GuidedRepair, EveryPlanRatedOnTheWayOfABridgeIsRefined) {
  std::string trace;
  const RepairCounts repair = run_to_the_goals(kLetterCarriedNorth, trace);
  ASSERT_TRUE(repair.repaired) << trace;
  EXPECT_GE(repair.expanded, 8u) << trace;  // the detour is a dozen decisions
  EXPECT_EQ(repair.put_back, 0u) << trace;
}

// Of keeping a contested range and taking it back, the one the adapted
// guide agrees with is rated first.
TEST(GuidedRepair, ARangeTheGuideGivesAnotherProducerIsTakenBackFirst) {
  std::string trace;
  const RepairCounts repair = run_to_the_goals(kBlockDroppedOnTheFirst, trace);
  ASSERT_TRUE(repair.repaired) << trace;
  EXPECT_NE(trace.find("contested range"), std::string::npos) << trace;
  EXPECT_EQ(repair.put_back, 0u) << trace;
}

}  // namespace
}  // namespace ipem::scheduler

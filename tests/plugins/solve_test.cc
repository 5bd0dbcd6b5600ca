// The three knowledge sources together solve the examples: a depth-first
// search (search_support.h) over their flaws and fixes, the result checked
// by running its ground actions from the initial state.

#include <gtest/gtest.h>

#include "tests/plugins/plugin_test_support.h"
#include "tests/plugins/search_support.h"

namespace ipem::plugins::testing {
namespace {

std::string joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  return text;
}

// Solves with `sources` in that order of urgency and checks the result.
Simulation solve(bb::Plan& plan, std::vector<SearchSource> sources, int depth) {
  DepthFirstSearch search(std::move(sources), depth, 200000);
  const SearchResult result = search.run(plan);
  EXPECT_TRUE(result.solved) << result.nodes << " nodes";
  EXPECT_TRUE(result.defects.empty()) << joined(result.defects);
  Simulation run = simulate(plan);
  EXPECT_TRUE(run.problems.empty()) << joined(run.problems) << plan.dump();
  return run;
}

TEST(Simulation, RefusesAPlanThatDoesNotReachTheGoal) {
  const bb::PlanningTask task = read_example("blocks/domain.pddl", "blocks/sussman.pddl");
  bb::Plan plan(task);
  EXPECT_EQ(simulate(plan).problems, (std::vector<std::string>{"s1 END: on(a, b) does not hold",
                                                               "s1 END: on(b, c) does not hold"}));
  // A move of a block from where it is not is caught too.
  const bb::StepId move = *plan.add_primitive_step(action(task, "move"));
  const std::vector<std::string> args = {"b", "t1", "c"};
  for (std::size_t i = 0; i < args.size(); ++i)
    ASSERT_TRUE(plan.codesignate(plan.args(move)[i], object(task, args[i])));
  EXPECT_EQ(simulate(plan).problems,
            (std::vector<std::string>{"s2 move(b, t1, c): on(b, t1) does not hold",
                                      "s1 END: on(a, b) does not hold"}));
}

TEST(Solve, TheSussmanAnomalyWithReduceAndLinearize) {
  const bb::PlanningTask task = read_example("blocks/domain.pddl", "blocks/sussman.pddl");
  bb::Plan plan(task);
  const auto reduce = make_reduce();
  const auto linearize = make_linearize();
  const Simulation run = solve(plan, {{linearize.get()}, {reduce.get()}}, 20);
  // c goes off a first and a onto b last, whatever happens in between.
  ASSERT_GE(run.ground_plan.size(), 3u);
  EXPECT_EQ(run.ground_plan.front(), "move(c, a, t3)");
  EXPECT_EQ(run.ground_plan.back(), "move(a, t1, b)");
}

TEST(Solve, FigureOneWithReduceAndLinearize) {
  const bb::PlanningTask task = read_example("blocks/domain.pddl", "blocks/figure1.pddl");
  bb::Plan plan(task);
  const auto reduce = make_reduce();
  const auto linearize = make_linearize();
  const Simulation run = solve(plan, {{linearize.get()}, {reduce.get()}}, 20);
  // The paper's plan: the two moves, unordered.
  EXPECT_EQ(run.ground_plan, (std::vector<std::string>{"move(a, b, c)", "move(u2, t5, r1)"}));
}

TEST(Solve, TheTransportExampleWithAllThree) {
  const bb::PlanningTask task =
      read_example("transport/domain.hddl", "transport/two-packages.hddl");
  bb::Plan plan(task);
  const auto reduce = make_reduce();
  const auto linearize = make_linearize();
  const auto expand = make_expand();
  const Simulation run =
      solve(plan, {{linearize.get()}, {reduce.get(), precondition_ready}, {expand.get()}}, 60);
  // The one truck takes the crate to the harbour by the market, comes back
  // for the barrel and ends at the depot, where the barrel goes.
  EXPECT_EQ(
      run.ground_plan,
      (std::vector<std::string>{"pick-up(truck1, depot, crate)", "drive(truck1, depot, market)",
                                "drive(truck1, market, harbour)", "drop(truck1, harbour, crate)",
                                "drive(truck1, harbour, market)", "pick-up(truck1, market, barrel)",
                                "drive(truck1, market, depot)", "drop(truck1, depot, barrel)"}));
}

}  // namespace
}  // namespace ipem::plugins::testing

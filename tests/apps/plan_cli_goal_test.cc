// `ipem plan` on a goal with variables: the paper's Figure 1 problem, whose
// goal is ((a on c) and (u.x on r.y)), is solved by both strategies with
// the paper's plan, and `ipem validate` accepts what it prints.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/apps/plan_cli_support.h"

namespace ipem::plan_cli_test {
namespace {

const std::string kDomain = "figure1/domain.pddl";
const std::string kProblem = "figure1/problem.pddl";

// The paper's plan (section 4): (move a b c) and u2 from t5 to a place of
// r, in either order.
void expect_papers_plan(const std::string& plan) {
  const std::vector<std::string> lines = lines_of(plan);
  ASSERT_EQ(action_count(plan), 2u) << plan;
  EXPECT_EQ(occurrences(plan, "(move a b c)\n"), 1u) << plan;
  std::size_t u2_moves = 0;
  for (const std::string& line : lines)
    for (const char* place : {"r1", "r2", "r3"})
      u2_moves += line == std::string("(move u2 t5 ") + place + ")";
  EXPECT_EQ(u2_moves, 1u) << plan;
}

TEST(PlanCliGoalVariables, Figure1IsSolvedByThePapersPlanWhichValidates) {
  for (const std::vector<std::string>& strategy : std::vector<std::vector<std::string>>{
           {}, {"--strategy", "ipem"}, {"--strategy-option", "guide=none"}}) {
    SCOPED_TRACE(strategy.empty() ? "best-first" : strategy.back());
    const std::string file = temp_path("figure1.txt");
    std::vector<std::string> args{"plan", example(kDomain), example(kProblem), "-o", file};
    args.insert(args.end(), strategy.begin(), strategy.end());
    const Result planned = ipem(args);
    ASSERT_EQ(planned.exit_code, 0) << planned.err;
    EXPECT_EQ(statistic(planned.err, "status"), "solved (the plan has no flaw left)");
    const std::string plan = test_support::read_whole_file(file);
    expect_papers_plan(plan);

    const Result valid = ipem({"validate", example(kDomain), example(kProblem), file});
    EXPECT_EQ(valid.exit_code, 0) << valid.out << valid.err;
    EXPECT_EQ(valid.out, "valid\n");
    std::filesystem::remove(file);
  }
}

TEST(PlanCliGoalVariables, ValidateRefusesAPlanThatLeavesRAlone) {
  const std::string file = temp_path("figure1-short.txt");
  {
    std::ofstream out(file);
    out << "(move a b c)\n";
  }
  const Result valid = ipem({"validate", example(kDomain), example(kProblem), file});
  EXPECT_EQ(valid.exit_code, 1) << valid.out << valid.err;
  EXPECT_TRUE(
      valid.out.starts_with("plan is not valid: no objects for the goal variables ?x - "
                            "ublock, ?y - rplace make the goal hold"))
      << valid.out;
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace ipem::plan_cli_test

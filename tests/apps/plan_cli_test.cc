// End-to-end tests of `ipem plan` on the example problems: every plan it
// prints is checked by `ipem validate`, the output does not depend on the
// number of threads, budgets and problems without a plan end with exit 1 and
// a status that says why.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "tests/apps/plan_cli_support.h"

namespace ipem::plan_cli_test {
namespace {

struct Problem {
  std::string domain;
  std::string problem;
  bool hierarchical;
};

const std::vector<Problem>& solvable_problems() {
  static const std::vector<Problem> problems{
      {"blocks/domain.pddl", "blocks/sussman.pddl", false},
      {"blocks/domain.pddl", "blocks/figure1.pddl", false},
      {"blocks/domain.pddl", "blocks/figure1-baby.pddl", false},
      {"transport/domain.hddl", "transport/two-packages.hddl", true},
      {"blocks-arm/domain.pddl", "blocks-arm/sussman.pddl", false},
      {"logistics/domain.pddl", "logistics/two-cities.pddl", false},
      {"depot/domain.pddl", "depot/two-crates.pddl", false},
      // Names in mixed case, networks ordered against their writing order.
      {"courier/domain.hddl", "courier/ordered.hddl", true},
      {"spacing/domain.pddl", "spacing/taxi.pddl", false},
      {"supertypes/domain.pddl", "supertypes/milk-run.pddl", false}};
  return problems;
}

// The strategies the build provides: the default (best-first) and the paper's.
const std::vector<std::string>& strategies() {
  static const std::vector<std::string> names{"best-first", "ipem"};
  return names;
}

std::vector<std::string> plan_args(const Problem& p, const std::string& strategy,
                                   std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"plan", example(p.domain), example(p.problem)};
  // The default strategy is tested by leaving the option out.
  if (strategy != "best-first") extra.insert(extra.begin(), {"--strategy", strategy});
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

void expect_ipc_format(const std::string& plan, bool hierarchical) {
  if (hierarchical) {
    EXPECT_TRUE(plan.starts_with("==>\n")) << plan;
    EXPECT_NE(plan.find("\nroot "), std::string::npos) << plan;
    EXPECT_TRUE(plan.ends_with("\n<==\n")) << plan;
    EXPECT_NE(plan.find(" -> "), std::string::npos) << plan;  // the method lines
  } else {
    for (const std::string& line : lines_of(plan))
      EXPECT_TRUE(line.starts_with("(") || line.starts_with(";")) << line;
    EXPECT_NE(plan.find("; cost = " + std::to_string(action_count(plan)) + " (unit cost)\n"),
              std::string::npos)
        << plan;
  }
}

TEST(PlanCli, EveryExampleIsSolvedWithAPlanThatValidates) {
  for (const Problem& p : solvable_problems()) {
    for (const std::string& strategy : strategies()) {
      SCOPED_TRACE(p.problem + " with " + strategy);
      const std::string file = temp_path("plan.txt");
      const Result written = ipem(plan_args(p, strategy, {"-o", file}));
      ASSERT_EQ(written.exit_code, 0) << written.err;
      EXPECT_EQ(written.out, "");  // the plan went to the file
      const std::string plan = test_support::read_whole_file(file);
      ASSERT_FALSE(plan.empty());
      expect_ipc_format(plan, p.hierarchical);

      EXPECT_EQ(statistic(written.err, "status"), "solved (the plan has no flaw left)");
      EXPECT_EQ(statistic(written.err, "strategy"), strategy);
      EXPECT_EQ(statistic(written.err, "plan length"), std::to_string(action_count(plan)));
      EXPECT_GE(action_count(plan), 2u);  // none of these is solved in one step
      EXPECT_GE(count_statistic(written.err, "plans created"), 1);
      EXPECT_GE(count_statistic(written.err, "plans expanded"), 1);
      EXPECT_GE(count_statistic(written.err, "dead ends"), 0);
      EXPECT_GE(count_statistic(written.err, "backtracks"), 0);
      const auto time = statistic(written.err, "time");
      ASSERT_TRUE(time.has_value()) << written.err;
      EXPECT_TRUE(time->ends_with(" s")) << *time;
      EXPECT_GE(std::stod(*time), 0.0);
      const auto memory = statistic(written.err, "peak memory");
      ASSERT_TRUE(memory.has_value()) << written.err;
      EXPECT_TRUE(memory->ends_with(" MiB")) << *memory;
      EXPECT_GT(std::stod(*memory), 0.0);
      // Statistics only: no warning, no message.
      EXPECT_EQ(statistics_lines(written.err), lines_of(written.err));

      // The round trip: read back with names compared as written, as the
      // IPC 2020 verifier reads it, the plan is valid and draws no warning
      // (no name spelled otherwise, no line in an order its network does
      // not allow).
      const Result valid =
          ipem({"validate", "--case-sensitive", example(p.domain), example(p.problem), file});
      EXPECT_EQ(valid.exit_code, 0) << valid.out << valid.err;
      EXPECT_EQ(valid.out, "valid\n");
      EXPECT_EQ(valid.err, "");

      const Result printed = ipem(plan_args(p, strategy));
      EXPECT_EQ(printed.exit_code, 0) << printed.err;
      EXPECT_EQ(printed.out, plan);
      std::filesystem::remove(file);
    }
  }
}

// The IPC 2020 verifier's reading of a plan ipem prints: the root line and
// every method line in an order the network's orderings allow, names as
// declared. IPC 2020's total-order Transport orders its initial tasks
// against their writing order (pfile02: task2 < task1 < task0); its
// partial-order Transport names another domain (`domain_htn`), which is
// read with that one warning. The plans, read back with names compared as
// written, validate without any other warning. Skipped without the shared
// benchmarks.
TEST(PlanCli, SharedTransportPlansListTasksAsTheirNetworksOrderThem) {
  const fs::path hddl = fs::path(IPEM_SHARED_BENCHMARKS) / "hddl";
  if (!fs::is_directory(hddl / "transport-to") || !fs::is_directory(hddl / "transport-po"))
    GTEST_SKIP() << "shared benchmarks not found at " << hddl;
  for (const char* collection : {"transport-to", "transport-po"}) {
    for (const char* name : {"pfile01", "pfile02", "pfile03", "pfile04", "pfile05"}) {
      const std::string stem = name;
      SCOPED_TRACE(std::string(collection) + "/" + stem);
      const std::string domain = (hddl / collection / "domain.hddl").string();
      const std::string problem = (hddl / collection / (stem + ".hddl")).string();
      const std::string file = temp_path(stem + ".plan");
      const Result planned = ipem({"plan", domain, problem, "-o", file, "--time-limit", "60"});
      ASSERT_EQ(planned.exit_code, 0) << planned.err;
      const Result valid = ipem({"validate", "--case-sensitive", domain, problem, file});
      EXPECT_EQ(valid.exit_code, 0) << valid.out << valid.err;
      EXPECT_EQ(valid.out, "valid\n");
      const std::size_t mismatch = std::string(collection) == "transport-po" ? 1 : 0;
      EXPECT_EQ(occurrences(valid.err, "warning:"), mismatch) << valid.err;
      EXPECT_EQ(occurrences(valid.err, "problem is for domain"), mismatch) << valid.err;
      std::filesystem::remove(file);
    }
  }
}

// ThreeParcels orders its deliveries task2 < task1 < task0 and M-Deliver
// its subtasks Leg1 < Grab < Leg2 < Drop, both against their writing order;
// the plan lists them in those orders, with every name as declared.
TEST(PlanCli, TheCourierPlanListsTasksInNetworkOrderWithDeclaredNames) {
  const Result r = ipem({"plan", example("courier/domain.hddl"), example("courier/ordered.hddl")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::map<std::string, std::string> task_of;  // id -> "name args" of its line
  std::vector<std::string> roots;
  std::vector<std::pair<std::string, std::vector<std::string>>> deliveries;
  for (const std::string& line : lines_of(r.out)) {
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string word; words >> word;) w.push_back(word);
    if (w.empty() || w[0] == "==>" || w[0] == "<==") continue;
    if (w[0] == "root") {
      roots.assign(w.begin() + 1, w.end());
      continue;
    }
    const auto arrow = std::find(w.begin(), w.end(), "->");
    std::string call;
    for (auto it = w.begin() + 1; it != arrow; ++it) call += (call.empty() ? "" : " ") + *it;
    task_of[w[0]] = call;
    if (arrow != w.end() && arrow + 1 != w.end() && *(arrow + 1) == "M-Deliver")
      deliveries.push_back({w[0], std::vector<std::string>(arrow + 2, w.end())});
  }
  std::vector<std::string> root_tasks;
  for (const std::string& id : roots) root_tasks.push_back(task_of[id]);
  EXPECT_EQ(root_tasks, (std::vector<std::string>{"Deliver ParcelC Depot", "Deliver ParcelB Market",
                                                  "Deliver ParcelA GroundStation2"}))
      << r.out;
  ASSERT_EQ(deliveries.size(), 3u) << r.out;
  for (const auto& [id, children] : deliveries) {
    std::vector<std::string> heads;
    for (const std::string& child : children)
      heads.push_back(task_of[child].substr(0, task_of[child].find(' ')));
    EXPECT_EQ(heads, (std::vector<std::string>{"GoTo", "PickUp", "GoTo", "DropOff"}))
        << task_of[id] << "\n"
        << r.out;
  }
  // Compound ids are numbered depth-first in the order listed.
  EXPECT_EQ(roots.front(), std::to_string(action_count(r.out))) << r.out;
}

// The validation above means something: the same plan without its last
// action is refused.
TEST(PlanCli, APlanCutShortDoesNotValidate) {
  const Problem& sussman = solvable_problems()[0];
  const Result r = ipem(plan_args(sussman, "best-first"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 4u) << r.out;  // three moves and the cost
  const std::string file = temp_path("short.txt");
  std::ofstream(file) << lines[0] << "\n" << lines[1] << "\n";
  const Result valid = ipem({"validate", example(sussman.domain), example(sussman.problem), file});
  EXPECT_EQ(valid.exit_code, 1) << valid.out << valid.err;
  EXPECT_TRUE(valid.out.starts_with("plan is not valid: ")) << valid.out;
  std::filesystem::remove(file);
}

TEST(PlanCli, TheStrategyOptionChoosesTheSearch) {
  // Only the paper's depth-first regime has a step bound.
  const Problem& sussman = solvable_problems()[0];
  const Result best = ipem(plan_args(sussman, "best-first"));
  const Result paper = ipem(plan_args(sussman, "ipem"));
  ASSERT_EQ(best.exit_code, 0) << best.err;
  ASSERT_EQ(paper.exit_code, 0) << paper.err;
  EXPECT_FALSE(statistic(best.err, "step bound").has_value()) << best.err;
  EXPECT_EQ(statistic(paper.err, "step bound"), "4 (iteration 1)") << paper.err;
  // Strategy options reach the strategy: a first bound of 2 is too small
  // for the Sussman anomaly, so a second iteration runs; without growth the
  // run ends there.
  const Result grown =
      ipem(plan_args(sussman, "ipem", {"--strategy-option", "initial-step-bound=2"}));
  ASSERT_EQ(grown.exit_code, 0) << grown.err;
  EXPECT_EQ(statistic(grown.err, "step bound"), "4 (iteration 2)") << grown.err;
  const Result capped = ipem(plan_args(sussman, "ipem",
                                       {"--strategy-option", "initial-step-bound=2",
                                        "--strategy-option", "step-bound-increment=0"}));
  EXPECT_EQ(capped.exit_code, 1) << capped.err;
  EXPECT_EQ(capped.out, "");
  EXPECT_EQ(statistic(capped.err, "status"), "no solution (no plan of at most 2 steps exists)");
}

// An option given twice takes its last value (scripts append overrides to
// their defaults, bench/run_planning_bench.sh does), in either spelling.
TEST(PlanCli, ALaterOptionOverridesAnEarlierOne) {
  const Problem& sussman = solvable_problems()[0];
  const Result r = ipem(
      plan_args(sussman, "annealing", {"--strategy=ipem", "--time-limit", "0", "--time-limit=60"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(statistic(r.err, "strategy"), "ipem") << r.err;
}

TEST(PlanCli, DinnerNeedsSensingAndSaysSo) {
  // Sandy's meal is an Ivar: only executing `ask` binds it, so planning
  // alone exhausts its search; the note says why instead of leaving "no
  // plan" alone.
  for (const std::string& strategy : strategies()) {
    SCOPED_TRACE(strategy);
    const Result r = ipem(plan_args({"dinner/domain.hddl", "dinner/sandy.hddl", true}, strategy));
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_TRUE(statistic(r.err, "status").value_or("").starts_with("no solution (")) << r.err;
    EXPECT_FALSE(statistic(r.err, "plan length").has_value());
    EXPECT_TRUE(r.err.ends_with(
        "ipem plan: note: the domain has information-gathering actions ('ask') whose Ivars only "
        "executing them binds; a problem that needs their answers cannot be planned for without "
        "executing\n"))
        << r.err;
  }
}

TEST(PlanCli, OneOrTwoThreadsGiveTheSamePlanAndStatistics) {
  for (const Problem& p : solvable_problems()) {
    for (const std::string& strategy : strategies()) {
      SCOPED_TRACE(p.problem + " with " + strategy);
      const Result one = ipem(plan_args(p, strategy, {"--threads", "1"}));
      const Result two = ipem(plan_args(p, strategy, {"--threads=2"}));
      ASSERT_EQ(one.exit_code, 0) << one.err;
      ASSERT_EQ(two.exit_code, 0) << two.err;
      EXPECT_EQ(one.out, two.out);
      const std::vector<std::string> stats = search_statistics(one.err);
      EXPECT_EQ(stats, search_statistics(two.err));
      // Everything but time and memory was compared.
      EXPECT_EQ(stats.size() + 2, statistics_lines(one.err).size()) << one.err;
    }
  }
}

TEST(PlanCli, AStepLimitEndsTheRunWithExit1) {
  const Problem& sussman = solvable_problems()[0];
  for (const std::string& strategy : strategies()) {
    SCOPED_TRACE(strategy);
    // Unbounded, the Sussman anomaly takes more than one cycle.
    const Result full = ipem(plan_args(sussman, strategy));
    ASSERT_EQ(full.exit_code, 0) << full.err;
    ASSERT_GT(count_statistic(full.err, "plans expanded"), 1);

    // A run without a plan leaves what FILE held (an earlier plan) alone
    // and leaves no temporary file behind.
    const std::string file = temp_path("limited.txt");
    { std::ofstream(file) << "(an earlier plan)\n"; }
    const Result r = ipem(plan_args(sussman, strategy, {"--step-limit", "1", "-o", file}));
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(statistic(r.err, "status"), "step limit (the step limit of 1 cycles ran out)");
    EXPECT_EQ(count_statistic(r.err, "plans expanded"), 1);
    EXPECT_FALSE(statistic(r.err, "plan length").has_value());
    EXPECT_TRUE(r.err.ends_with("ipem plan: no plan found: the step limit of 1 cycles ran out\n"))
        << r.err;
    EXPECT_EQ(test_support::read_whole_file(file), "(an earlier plan)\n");
    EXPECT_FALSE(std::filesystem::exists(file + ".ipem-tmp"));
    std::filesystem::remove(file);

    // A limit the search does not reach changes nothing.
    const Result roomy = ipem(plan_args(sussman, strategy, {"--step-limit", "100000"}));
    EXPECT_EQ(roomy.exit_code, 0) << roomy.err;
    EXPECT_EQ(roomy.out, full.out);
  }
}

TEST(PlanCli, ATimeLimitOfZeroEndsTheRunWithExit1) {
  for (const std::string& strategy : strategies()) {
    SCOPED_TRACE(strategy);
    const Result r = ipem(plan_args(solvable_problems()[3], strategy, {"--time-limit", "0"}));
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(r.out, "");
    const std::string status = statistic(r.err, "status").value_or("");
    EXPECT_TRUE(status.starts_with("time limit (the time limit of ")) << r.err;
    EXPECT_EQ(count_statistic(r.err, "plans expanded"), 0);
    EXPECT_NE(r.err.find("ipem plan: no plan found: the time limit of "), std::string::npos)
        << r.err;
  }
}

TEST(PlanCli, ProblemsWithoutAPlanEndWithNoSolution) {
  for (const std::string& problem :
       std::vector<std::string>{"unsolvable/unpainted.pddl", "unsolvable/locked-vault.pddl"}) {
    for (const std::string& strategy : strategies()) {
      SCOPED_TRACE(std::string(problem) + " with " + strategy);
      const Result r = ipem(plan_args({"unsolvable/domain.pddl", problem, false}, strategy));
      EXPECT_EQ(r.exit_code, 1) << r.err;
      EXPECT_EQ(r.out, "");
      EXPECT_EQ(statistic(r.err, "status"),
                "no solution (the search space is exhausted: the problem has no plan)");
      EXPECT_EQ(statistic(r.err, "strategy"), strategy);
      EXPECT_FALSE(statistic(r.err, "plan length").has_value());
      // The domain has no Ivar, so no note about sensing.
      EXPECT_TRUE(r.err.ends_with(
          "ipem plan: no plan found: the search space is exhausted: the problem has no plan\n"))
          << r.err;
    }
  }
}

TEST(PlanCli, HelpListsAndDescribesPlan) {
  const Result top = ipem({"--help"});
  EXPECT_EQ(top.exit_code, 0);
  bool listed = false;
  for (const std::string& line : lines_of(top.out))
    if (line.starts_with("  plan ") &&
        line.ends_with("Find a plan for a problem and print it in the IPC format"))
      listed = true;
  EXPECT_TRUE(listed) << top.out;

  for (const auto& args :
       std::vector<std::vector<std::string>>{{"plan", "--help"}, {"help", "plan"}}) {
    const Result r = ipem(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    EXPECT_TRUE(r.out.starts_with(
        "Usage: ipem plan DOMAIN PROBLEM [-o FILE] [--strategy NAME] [options]\n"))
        << r.out;
    for (const std::string& option : std::vector<std::string>{
             "-o [ --output ] FILE", "--strategy NAME", "--strategy-option K=V",
             "--ks-option SOURCE.K=V", "--knowledge-sources A,B", "--threads N",
             "--time-limit SECONDS", "--step-limit N", "--memory-limit MIB",
             "--on-plugin-failure P", "--plugins DIR", "--strict", "--allow-domain-mismatch"})
      EXPECT_NE(r.out.find("\n  " + option + " "), std::string::npos) << option;
  }
}

}  // namespace
}  // namespace ipem::plan_cli_test

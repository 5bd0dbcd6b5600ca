// End-to-end tests of `ipem demo`, `ipem run` and `ipem replay` on good
// input: the real binary with the build's plugins. The demo must tell the
// paper's Figure 1 story in order; the dinner scenario must succeed; traces
// must be JSON lines that replay to the same events; --dot, --interactive
// and the limits (horizon, budget, an unreachable goal) must do what
// docs/running.md says.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/apps/run_cli_support.h"

namespace ipem::run_cli_test {
namespace {

// One expected line of the demo's trace: every fragment must be on it.
struct ExpectedLine {
  std::string what;  // for the failure message
  std::vector<std::string> fragments;
};

// Finds each expected line after the one found for the previous, so that the
// order is checked without pinning cycle numbers, times or step names that a
// change of the search may shift.
void expect_in_order(const std::string& out, const std::vector<ExpectedLine>& expected) {
  const std::vector<std::string> lines = lines_of(out);
  std::size_t next = 0;
  for (const ExpectedLine& line : expected) {
    bool found = false;
    for (; next < lines.size() && !found; ++next) {
      found = true;
      for (const std::string& fragment : line.fragments)
        found = found && contains(lines[next], fragment);
    }
    ASSERT_TRUE(found) << "no line for '" << line.what << "' after the previous expected one in:\n"
                       << out;
  }
}

TEST(RunCli, DemoTellsFigure1InOrder) {
  const Result r = ipem({"demo"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.starts_with("ipem demo: the paper's Figure 1 (")) << r.out;
  const std::string excise_range = "unsupported-range unsupported range";
  expect_in_order(
      r.out,
      {
          // Figure 1:ii: d lands on r1, so u2 cannot go there.
          {"r1 taken: excise", {"commitment", excise_range, "clear(r1)", "-> excise"}},
          {"u2 goes to another place of r", {"decision", "clear(", "-> prior"}},
          // Figure 1:iii: a moves onto u2, breaking both moves.
          {"a left b: excise", {"commitment", excise_range, "-> excise"}},
          {"u2 covered: excise", {"commitment", excise_range, "-> excise"}},
          {"moving a clears u2", {"decision", "clear(u2)", "-> parallel"}},
          {"the range from the execution extended", {"decision", "unextended-range", "-> extend"}},
          // Figure 1:iv: the move fails with side effects and times out.
          {"the failed move excised", {"commitment", "timed-out-action", "-> excise"}},
          {"new steps for what the failure undid", {"decision", "-> new"}},
          {"the end", {"done        goals achieved"}},
      });
  EXPECT_EQ(outcome_line(r.err).rfind("goals achieved", 0), 0u) << r.err;
}

TEST(RunCli, DinnerScenarioSucceeds) {
  const Result r = ipem({"run", scenario("dinner.scenario")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "sensed")) << r.out;  // asking Sandy revealed ?thing
  EXPECT_TRUE(contains(r.out, "done        goals achieved")) << r.out;
  EXPECT_EQ(outcome_line(r.err).rfind("goals achieved", 0), 0u) << r.err;
}

TEST(RunCli, PapersStrategySucceedsOnBoth) {
  Result r = ipem({"demo", "--strategy", "ipem"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "done        goals achieved")) << r.out;
  r = ipem({"run", scenario("dinner.scenario"), "--strategy", "ipem"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "done        goals achieved")) << r.out;
}

TEST(RunCli, QuietPrintsNoEvents) {
  const Result r = ipem({"run", scenario("dinner.scenario"), "-q"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(outcome_line(r.err).rfind("goals achieved", 0), 0u) << r.err;
}

// Header first, result last, every event with its type, time and cycle.
void expect_well_formed_trace(const std::vector<json>& trace, const std::string& scenario_file) {
  ASSERT_GE(trace.size(), 3u);
  const json& header = trace.front();
  ASSERT_TRUE(header.is_object());
  EXPECT_EQ(header.value("type", ""), "run");
  EXPECT_EQ(header.value("trace", 0), 1);
  EXPECT_TRUE(header.contains("ipem"));
  EXPECT_EQ(fs::path(header.value("scenario", "")), fs::absolute(scenario_file));
  EXPECT_TRUE(header["arguments"].is_array());
  const json& result = trace.back();
  EXPECT_EQ(result.value("type", ""), "result");
  EXPECT_TRUE(result.contains("outcome"));
  for (std::size_t i = 1; i + 1 < trace.size(); ++i) {
    const json& event = trace[i];
    ASSERT_TRUE(event.is_object()) << "line " << i + 1;
    ASSERT_TRUE(event.contains("type") && event["type"].is_string()) << event.dump();
    if (event["type"] == "inject" || event["type"] == "fail") continue;  // no time: the prompt's
    EXPECT_TRUE(event.contains("time") && event["time"].is_number()) << event.dump();
    EXPECT_TRUE(event.contains("cycle") && event["cycle"].is_number_unsigned()) << event.dump();
    EXPECT_TRUE(event.contains("text") && event["text"].is_string()) << event.dump();
  }
}

TEST(RunCli, TraceIsJsonLinesAndReplaysTheSame) {
  const std::string trace_file = temp_path("figure1.jsonl");
  const Result r = ipem({"run", scenario("figure1.scenario"), "--trace", trace_file, "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<json> trace = read_trace(trace_file);
  expect_well_formed_trace(trace, scenario("figure1.scenario"));
  if (HasFatalFailure()) return;
  EXPECT_EQ(trace.back().value("outcome", ""), "goals achieved");
  // The kinds the Figure 1 story needs are all there.
  for (const std::string kind :
       {"decision", "commitment", "started", "observed", "failed", "timed-out", "done"}) {
    bool seen = false;
    for (const json& event : trace) seen = seen || event.value("type", "") == kind;
    EXPECT_TRUE(seen) << "no '" << kind << "' event";
  }

  const Result replay = ipem({"replay", trace_file});
  EXPECT_EQ(replay.exit_code, 0) << replay.out << replay.err;
  EXPECT_TRUE(contains(replay.out, "the same")) << replay.out;
  fs::remove(trace_file);
}

// execute reads conflicts as linearize does (plugins/common/threats.h):
// best-first reads them with possible codesignation, so fondue-party waits
// until the conflict it possibly makes is resolved; the user's necessary
// reading for linearize is execute's too, and then it starts at once.
TEST(RunCli, ExecuteReadsConflictsAsLinearizeIsToldTo) {
  const auto party_start = [](const std::string& out) {
    for (const std::string& line : lines_of(out))
      if (contains(line, "started     (fondue-party)")) return line;
    return std::string();
  };
  const Result strategy_reading =
      ipem({"run", scenario("party.scenario"), "--strategy-option", "serendipity=true"});
  ASSERT_EQ(strategy_reading.exit_code, 0) << strategy_reading.out << strategy_reading.err;
  const std::size_t resolved = strategy_reading.out.find("unresolved-conflict");
  ASSERT_NE(resolved, std::string::npos) << strategy_reading.out;
  EXPECT_LT(resolved, strategy_reading.out.find("started     (fondue-party)"))
      << strategy_reading.out;

  const Result users_reading =
      ipem({"run", scenario("party.scenario"), "--strategy-option", "serendipity=true",
            "--ks-option", "linearize.codesignation=necessary"});
  ASSERT_EQ(users_reading.exit_code, 0) << users_reading.out << users_reading.err;
  EXPECT_FALSE(contains(users_reading.out, "unresolved-conflict")) << users_reading.out;
  EXPECT_TRUE(party_start(users_reading.out).starts_with("[    0.000]")) << users_reading.out;
}

TEST(RunCli, TraceRecordsTheReplayableArguments) {
  const std::string trace_file = temp_path("dinner.jsonl");
  const Result r = ipem({"run", scenario("dinner.scenario"), "--strategy", "ipem", "--trace",
                         trace_file, "--effectors", "1", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<json> trace = read_trace(trace_file);
  expect_well_formed_trace(trace, scenario("dinner.scenario"));
  if (HasFatalFailure()) return;
  // What decides the run is recorded; where its output goes is not.
  const json& arguments = trace.front()["arguments"];
  EXPECT_EQ(arguments, json({"--strategy", "ipem", "--effectors", "1"})) << arguments.dump();

  const Result replay = ipem({"replay", trace_file});
  EXPECT_EQ(replay.exit_code, 0) << replay.out << replay.err;
  EXPECT_TRUE(contains(replay.out, "the same")) << replay.out;
  fs::remove(trace_file);
}

TEST(RunCli, DotWritesOneGraphPerCycle) {
  const std::string dot_dir = temp_path("dot");
  const Result r = ipem({"run", scenario("dinner.scenario"), "--dot", dot_dir, "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::size_t graphs = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(dot_dir)) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name.starts_with("cycle-") && name.ends_with(".dot")) << name;
    EXPECT_TRUE(test_support::read_whole_file(entry.path()).starts_with("digraph")) << name;
    ++graphs;
  }
  EXPECT_GT(graphs, 1u);
  EXPECT_TRUE(fs::exists(fs::path(dot_dir) / "cycle-00001.dot"));
  fs::remove_all(dot_dir);
}

TEST(RunCli, InteractiveChangesAreRecordedAndReplayed) {
  const std::string trace_file = temp_path("interactive.jsonl");
  // A change to the world at the first prompt, a line that is not a
  // command, then no more questions.
  const Result r = ipem({"demo", "--interactive", "--trace", trace_file},
                        "add (clear r1)\nfrobnicate\ncontinue\n");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "-- before cycle 1")) << r.out;
  EXPECT_TRUE(contains(r.out, "ipem> ")) << r.out;
  EXPECT_TRUE(contains(r.out, "commands: step")) << r.out;  // the unknown command got help
  EXPECT_TRUE(contains(r.out, "done        goals achieved")) << r.out;
  const std::vector<json> trace = read_trace(trace_file);
  expect_well_formed_trace(trace, scenario("figure1.scenario"));
  bool injected = false;
  for (const json& line : trace)
    if (line.value("type", "") == "inject") {
      injected = true;
      EXPECT_EQ(line.value("cycle", 0), 1) << line.dump();
      EXPECT_EQ(line["changes"], json::parse(R"([{"fact":["clear","r1"],"added":true}])"))
          << line.dump();
    }
  EXPECT_TRUE(injected) << test_support::read_whole_file(trace_file);

  const Result replay = ipem({"replay", trace_file});
  EXPECT_EQ(replay.exit_code, 0) << replay.out << replay.err;
  EXPECT_TRUE(contains(replay.out, "the same")) << replay.out;
  fs::remove(trace_file);
}

TEST(RunCli, InteractiveRunEndsWhenStdinEnds) {
  // No `continue`: the end of input lets the run finish on its own.
  const Result r = ipem({"run", scenario("dinner.scenario"), "--interactive"}, "step\n\n");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "-- before cycle 3")) << r.out;
  EXPECT_TRUE(contains(r.out, "done        goals achieved")) << r.out;
}

TEST(RunCli, HorizonEndsTheRunWithExit1) {
  const Result r = ipem({"run", scenario("figure1.scenario"), "--horizon", "1", "-q"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(outcome_line(r.err).rfind("horizon", 0), 0u) << r.err;
  EXPECT_TRUE(contains(r.err, "ipem run: the goals were not reached")) << r.err;
}

TEST(RunCli, StepLimitEndsTheRunWithExit1) {
  const Result r = ipem({"demo", "--step-limit", "3", "-q"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(outcome_line(r.err).rfind("budget", 0), 0u) << r.err;
  EXPECT_TRUE(contains(r.err, "cycles: 3\n")) << r.err;
}

TEST(RunCli, UnreachableGoalEndsTheRunWithExit1) {
  const Result r = ipem({"run", scenario("unreachable.scenario")});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(outcome_line(r.err).rfind("unreachable", 0), 0u) << r.err;
  EXPECT_TRUE(contains(r.out, "done        unreachable")) << r.out;
  // Nothing was executed: the search was exhausted before any commitment.
  EXPECT_TRUE(contains(r.err, "executions: 0\n")) << r.err;
}

TEST(RunCli, HelpPrintsTheUsage) {
  for (const auto& args :
       std::vector<std::vector<std::string>>{{"help", "run"}, {"run", "--help"}}) {
    const Result r = ipem(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(r.out.starts_with("Usage: ipem run SCENARIO [options]\n")) << r.out;
    EXPECT_TRUE(contains(r.out, "--trace FILE")) << r.out;
    EXPECT_TRUE(contains(r.out, "--interactive")) << r.out;
  }
  Result r = ipem({"help", "demo"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.starts_with("Usage: ipem demo [options]\n")) << r.out;
  r = ipem({"replay", "--help"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.starts_with("Usage: ipem replay TRACE\n")) << r.out;
}

// --world is split into words as a shell would split it: a quoted path
// with a space in it stays one argument of the world program. The trace
// records the command as given, and the replay splits it the same way.
TEST(RunCli, AWorldCommandIsSplitWithShellQuoting) {
  const fs::path dir = temp_path("my world");
  fs::create_directories(dir);
  const fs::path figure1 = fs::path(IPEM_SOURCE_DIR) / "examples" / "domains" / "figure1";
  fs::copy_file(figure1 / "domain.pddl", dir / "domain.pddl");
  fs::copy_file(figure1 / "problem.pddl", dir / "problem.pddl");
  const std::string world = std::string(IPEM_SIM_WORLD) + " '" + (dir / "domain.pddl").string() +
                            "' \"" + (dir / "problem.pddl").string() + "\"";
  const std::string trace = temp_path("quoted-world.jsonl");
  const Result r =
      ipem({"run", scenario("figure1.scenario"), "-q", "--world", world, "--trace", trace});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(outcome_line(r.err),
            "goals achieved (the goals hold in the world and the plan is done)")
      << r.err;
  const std::vector<json> lines = read_trace(trace);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.front()["arguments"], json::array({"--world", world})) << lines.front().dump();
  const Result replay = ipem({"replay", trace});
  EXPECT_EQ(replay.exit_code, 0) << replay.out << replay.err;
  EXPECT_TRUE(contains(replay.out, "replay: the same")) << replay.out;
  fs::remove_all(dir);
  fs::remove(trace);
}

}  // namespace
}  // namespace ipem::run_cli_test

// End-to-end tests of `ipem run`, `ipem demo` and `ipem replay` on bad
// input: every kind exits 2 with a message naming the file (and the place in
// it) or the option, and never crashes. A trace edited after the run makes
// the replay exit 1 naming the first event that differs.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/apps/run_cli_support.h"

namespace ipem::run_cli_test {
namespace {

// Refused before anything runs: exit 2, no event printed, no outcome.
void expect_refused(const Result& r) {
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  EXPECT_FALSE(contains(r.out, "] #")) << r.out;
  EXPECT_EQ(outcome_line(r.err), "") << r.err;
  EXPECT_FALSE(contains(r.err, "internal error")) << r.err;
}

// A usage mistake: the message, then the command's usage lines.
void expect_usage_error(const Result& r, const std::string& command, const std::string& message) {
  expect_refused(r);
  EXPECT_TRUE(r.err.starts_with("ipem: " + command + ": " + message + "\nUsage: ipem " + command))
      << r.err;
}

TEST(RunCliErrors, MissingScenarioFileIsNamed) {
  const std::string missing = scenario("no-such.scenario");
  const Result r = ipem({"run", missing});
  expect_refused(r);
  EXPECT_EQ(r.err, missing + ": error: cannot read the scenario file: No such file or directory\n");
}

TEST(RunCliErrors, MalformedScenarioIsReportedAtItsPlace) {
  const std::string unclosed = scenario("errors/unclosed.scenario");
  const Result r = ipem({"run", unclosed});
  expect_refused(r);
  EXPECT_TRUE(r.err.starts_with(unclosed + ":5:3: error: unbalanced parentheses")) << r.err;
}

TEST(RunCliErrors, DomainThatFailsToReadIsReportedWithItsOwnFile) {
  Result r = ipem({"run", scenario("errors/bad_domain.scenario")});
  expect_refused(r);
  // The scenario names the domain relative to its folder; the error names
  // the domain file, at the domain's own place.
  EXPECT_TRUE(contains(r.err, "undefined_predicate.pddl:9:19: error: undefined predicate 'onn'"))
      << r.err;

  const std::string missing_domain = scenario("errors/missing_domain.scenario");
  r = ipem({"run", missing_domain});
  expect_refused(r);
  EXPECT_TRUE(r.err.starts_with(missing_domain + ":3:12: error: cannot read the domain file"))
      << r.err;
  EXPECT_TRUE(contains(r.err, "no-such-domain.pddl")) << r.err;

  const std::string missing_problem = scenario("errors/missing_problem.scenario");
  r = ipem({"run", missing_problem});
  expect_refused(r);
  EXPECT_TRUE(r.err.starts_with(missing_problem + ":")) << r.err;
  EXPECT_TRUE(contains(r.err, "no-such-problem.pddl")) << r.err;
}

TEST(RunCliErrors, ScenarioWithAMistakeInItsTextIsReportedAtItsPlace) {
  const std::string file = temp_path("bad_seed.scenario");
  const std::string domains = (fs::path(IPEM_SOURCE_DIR) / "examples" / "domains").string();
  std::ofstream(file) << "(define (scenario bad)\n"
                         "  (:domain \""
                      << domains
                      << "/blocks/domain.pddl\")\n"
                         "  (:problem \""
                      << domains
                      << "/blocks/sussman.pddl\")\n"
                         "  (:effectors 0))\n";
  const Result r = ipem({"run", file});
  expect_refused(r);
  EXPECT_TRUE(r.err.starts_with(file + ":4:15: error: expected a number of effectors")) << r.err;
  fs::remove(file);
}

TEST(RunCliErrors, UnknownOptionIsAUsageError) {
  expect_usage_error(ipem({"run", scenario("dinner.scenario"), "--frobnicate"}), "run",
                     "unknown option '--frobnicate'");
  expect_usage_error(ipem({"demo", "--realtime=yes"}), "demo", "--realtime takes no value");
}

TEST(RunCliErrors, BadOptionValuesNameTheOption) {
  expect_usage_error(ipem({"demo", "--policy", "bogus"}), "demo",
                     "--policy takes 'carry-on' or 'afresh', not 'bogus'");
  expect_usage_error(ipem({"demo", "--effectors", "0"}), "demo",
                     "--effectors needs a whole number from 1 to 1000000, not '0'");
  expect_usage_error(ipem({"demo", "--seed", "-1"}), "demo",
                     "--seed needs a whole number from 0 to 18446744073709551615, not '-1'");
  expect_usage_error(ipem({"demo", "--horizon"}), "demo", "--horizon needs a value");
  expect_usage_error(ipem({"demo", "--repair-cycles", "some"}), "demo",
                     "--repair-cycles needs a whole number from 0 to 18446744073709551615, not "
                     "'some'");
  const Result r = ipem({"demo", "--cycle-time", "soon"});
  expect_refused(r);
  EXPECT_TRUE(r.err.starts_with("ipem: demo: --cycle-time ")) << r.err;
  const Result strategy = ipem({"demo", "--strategy", "annealing"});
  expect_refused(strategy);
  EXPECT_TRUE(contains(strategy.err, "unknown strategy 'annealing'")) << strategy.err;
}

// execute and linearize must read conflicts alike: given two readings,
// the run is refused, naming both settings.
TEST(RunCliErrors, ExecuteAndLinearizeGivenDifferentReadingsAreRefused) {
  const Result r =
      ipem({"run", scenario("party.scenario"), "--ks-option", "execute.codesignation=necessary",
            "--ks-option", "linearize.codesignation=possible"});
  expect_refused(r);
  EXPECT_TRUE(contains(r.err,
                       "ipem run: --ks-option 'execute.codesignation=necessary' and "
                       "'linearize.codesignation=possible' disagree: options that agree on "
                       "'conflict-reading'"))
      << r.err;
}

TEST(RunCliErrors, WrongNumberOfFilesIsAUsageError) {
  expect_usage_error(ipem({"demo", "extra-arg"}), "demo",
                     "'ipem demo' takes no file, found 'extra-arg'");
  expect_usage_error(ipem({"run"}), "run", "expected one SCENARIO file, found 0");
  expect_usage_error(ipem({"run", scenario("dinner.scenario"), scenario("figure1.scenario")}),
                     "run", "expected one SCENARIO file, found 2");
  expect_usage_error(ipem({"replay"}), "replay", "expected one TRACE file");
}

// A trace of the dinner run, written once for the replay tests below.
std::vector<json> dinner_trace() {
  const std::string file = temp_path("dinner.jsonl");
  const Result r = ipem({"run", scenario("dinner.scenario"), "--trace", file, "-q"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::vector<json> trace = read_trace(file);
  fs::remove(file);
  return trace;
}

TEST(RunCliErrors, EditedDecisionMakesTheReplayDiffer) {
  std::vector<json> trace = dinner_trace();
  std::size_t edited = 0;  // 1-based among the events, as replay counts them
  for (std::size_t i = 1; i + 1 < trace.size() && edited == 0; ++i)
    if (trace[i].value("type", "") == "decision") {
      trace[i]["decision"]["fix"] = "edited-by-the-test";
      edited = i;  // the header is line 1, so line i + 1 is event i
    }
  ASSERT_NE(edited, 0u) << "the trace has no decision";
  const std::string file = temp_path("edited.jsonl");
  write_lines(file, trace);
  const Result r = ipem({"replay", file});
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_TRUE(r.out.starts_with("replay differs at event " + std::to_string(edited) + ":\n"))
      << r.out;
  EXPECT_TRUE(contains(r.out, "edited-by-the-test")) << r.out;
  fs::remove(file);
}

TEST(RunCliErrors, TruncatedTraceMakesTheReplayDiffer) {
  std::vector<json> trace = dinner_trace();
  ASSERT_GT(trace.size(), 4u);
  // Drop the last event before the result: the replay has one more.
  trace.erase(trace.end() - 2);
  const std::string file = temp_path("short.jsonl");
  write_lines(file, trace);
  const Result r = ipem({"replay", file});
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_TRUE(r.out.starts_with("replay differs: the trace has ")) << r.out;
  fs::remove(file);
}

TEST(RunCliErrors, MalformedTracesExitWith2AtTheirLine) {
  const std::vector<json> trace = dinner_trace();
  ASSERT_GT(trace.size(), 3u);

  const std::string not_json = temp_path("not_json.jsonl");
  {
    std::ofstream out(not_json);
    out << trace[0].dump() << "\n" << trace[1].dump() << "\n{\"type\": \"decision\",\n";
  }
  Result r = ipem({"replay", not_json});
  expect_refused(r);
  EXPECT_TRUE(r.err.starts_with(not_json + ":3: error: not a trace line")) << r.err;

  const std::string no_type = temp_path("no_type.jsonl");
  std::ofstream(no_type) << trace[0].dump() << "\n[1, 2, 3]\n";
  r = ipem({"replay", no_type});
  expect_refused(r);
  EXPECT_TRUE(r.err.starts_with(no_type + ":2: error: not a trace line")) << r.err;

  const std::string headless = temp_path("headless.jsonl");
  write_lines(headless, std::vector<json>(trace.begin() + 1, trace.end()));
  r = ipem({"replay", headless});
  expect_refused(r);
  EXPECT_TRUE(r.err.starts_with(headless + ":1: error: a trace starts with its \"run\" header"))
      << r.err;

  const std::string empty = temp_path("empty.jsonl");
  std::ofstream{empty};
  r = ipem({"replay", empty});
  expect_refused(r);
  EXPECT_TRUE(r.err.starts_with(empty + ": error: the trace is empty")) << r.err;

  const std::string missing = temp_path("missing.jsonl");
  r = ipem({"replay", missing});
  expect_refused(r);
  EXPECT_TRUE(contains(r.err, missing)) << r.err;

  for (const std::string& file : {not_json, no_type, headless, empty}) fs::remove(file);
}

TEST(RunCliErrors, TraceWhoseScenarioIsGoneIsReported) {
  std::vector<json> trace = dinner_trace();
  ASSERT_FALSE(trace.empty());
  const std::string gone = temp_path("gone.scenario");
  trace[0]["scenario"] = gone;
  const std::string file = temp_path("gone.jsonl");
  write_lines(file, trace);
  const Result r = ipem({"replay", file});
  expect_refused(r);
  EXPECT_TRUE(r.err.starts_with(gone + ": error: cannot read the scenario file")) << r.err;
  fs::remove(file);
}

TEST(RunCliErrors, UnwritableOutputsAreReported) {
  const std::string nowhere = temp_path("no-such-dir") + "/trace.jsonl";
  Result r = ipem({"run", scenario("dinner.scenario"), "--trace", nowhere});
  expect_refused(r);
  EXPECT_TRUE(contains(r.err, "cannot write the trace " + nowhere)) << r.err;

  // --dot needs a folder; a file in the way cannot become one.
  const std::string file = temp_path("a-file");
  std::ofstream(file) << "in the way\n";
  r = ipem({"run", scenario("dinner.scenario"), "--dot", file + "/plans"});
  expect_refused(r);
  EXPECT_TRUE(contains(r.err, "cannot make " + file + "/plans")) << r.err;
  fs::remove(file);
}

// A knowledge source that throws stops the run cleanly, named, exit 2;
// the trace written so far stays (nothing observed is lost).
TEST(RunCliErrors, AThrowingPluginStopsTheRunNamingPluginAndCall) {
  const std::string trace = temp_path("throwing.jsonl");
  const Result r = ipem({"run", scenario("figure1.scenario"), "--plugins", IPEM_THROWING_PLUGIN,
                         "--ks-option", "throwing.throw-in=detect", "--trace", trace});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(contains(r.err,
                       "ipem run: stopped: plugin 'ipem-test-throwing', knowledge source "
                       "'throwing', detect: deliberate failure in detect"))
      << r.err;
  EXPECT_FALSE(contains(r.err, "internal error")) << r.err;
  const std::vector<json> lines = read_trace(trace);
  ASSERT_GE(lines.size(), 2u);
  EXPECT_EQ(lines.back()["type"], "result");
  EXPECT_EQ(lines.back()["outcome"], "stopped");
  fs::remove(trace);
}

// An external world that cannot be started: a clear error naming it.
TEST(RunCliErrors, AWorldProgramThatCannotStartIsNamed) {
  const Result r =
      ipem({"run", scenario("figure1.scenario"), "--world", "/nonexistent/ipem-world"});
  expect_refused(r);
  EXPECT_TRUE(contains(r.err, "ipem run: cannot start '/nonexistent/ipem-world'")) << r.err;
}

// A world command that cannot be split into words is a usage error naming
// --world: an unclosed quote (which Boost's split_unix would let pass), an
// escape at the end, or nothing but quotes.
TEST(RunCliErrors, AWorldCommandThatCannotBeSplitIsAUsageError) {
  expect_usage_error(
      ipem({"run", scenario("figure1.scenario"), "--world", "python3 'my world.py --seed 3"}),
      "run", "--world has an unclosed quote: python3 'my world.py --seed 3");
  expect_usage_error(ipem({"demo", "--world", "world \"a b"}), "demo",
                     "--world has an unclosed quote: world \"a b");
  expect_usage_error(ipem({"demo", "--world", "world a\\"}), "demo",
                     "--world cannot be split into words (cannot end with escape): world a\\");
  expect_usage_error(ipem({"demo", "--world", "'' \"\""}), "demo", "--world needs a command");
}

// The reference external world runs Figure 1 to the goals.
TEST(RunCli, TheReferenceWorldProgramCanBeTheWorld) {
  const std::string domain = std::string(IPEM_SOURCE_DIR) + "/examples/domains/figure1/domain.pddl";
  const std::string problem =
      std::string(IPEM_SOURCE_DIR) + "/examples/domains/figure1/problem.pddl";
  const Result r = ipem({"run", scenario("figure1.scenario"), "-q", "--world",
                         std::string(IPEM_SIM_WORLD) + " " + domain + " " + problem});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(outcome_line(r.err),
            "goals achieved (the goals hold in the world and the plan is done)")
      << r.err;
}

}  // namespace
}  // namespace ipem::run_cli_test

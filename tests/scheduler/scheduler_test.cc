// The control loop end to end with the real knowledge sources and both
// shipped strategies linked statically: solving the project's examples
// (every result extracted and validated), budgets, exhaustion, backtracking,
// iterative deepening, thread-count independence and plugin failures.

#include "scheduler/scheduler.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "blackboard/method_preconditions.h"
#include "knowledge_sources/registry.h"
#include "pddl/reader.h"
#include "solution/extract.h"
#include "solution/plan_writer.h"
#include "solution/validator.h"

IPEM_DECLARE_STATIC_PLUGIN(reduce);
IPEM_DECLARE_STATIC_PLUGIN(linearize);
IPEM_DECLARE_STATIC_PLUGIN(expand);
IPEM_DECLARE_STATIC_PLUGIN(ipem_strategy);
IPEM_DECLARE_STATIC_PLUGIN(best_first);
IPEM_DECLARE_STATIC_PLUGIN(test_throwing);

namespace ipem::scheduler {
namespace {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;

std::filesystem::path example(const std::string& relative) {
  return std::filesystem::path(IPEM_SOURCE_DIR) / "examples" / "domains" / relative;
}

constexpr std::string_view kUnsolvableDomain = R"(
(define (domain locks)
  (:requirements :strips)
  (:predicates (open) (has-key) (inside))
  (:action unlock :parameters () :precondition (has-key) :effect (open))
  (:action enter :parameters () :precondition (open) :effect (inside)))
)";
constexpr std::string_view kUnsolvableProblem = R"(
(define (problem locked-out) (:domain locks)
  (:init)
  (:goal (inside)))
)";

// Five blocks in two towers to be rebuilt as one: large enough that the
// searches branch and detection spans more than one block of steps.
constexpr std::string_view kFiveBlocksProblem = R"(
(define (problem five) (:domain blocks)
  (:objects a b c d e - block t1 t2 t3 t4 t5 - location)
  (:init (on a t1) (on b a) (on c t2) (on d c) (on e t3)
         (clear b) (clear d) (clear e) (clear t4) (clear t5))
  (:goal (and (on a b) (on b c) (on c d))))
)";

// One tower of ten to be rebuilt on three other places: each precondition
// has several producers to choose from.
constexpr std::string_view kTenBlocksProblem = R"(
(define (problem ten) (:domain blocks)
  (:objects b1 b2 b3 b4 b5 b6 b7 b8 b9 b10 - block t1 t2 t3 t4 - location)
  (:init (on b8 t1) (on b2 b8) (on b9 b2) (on b5 b9) (on b10 b5) (on b4 b10) (on b7 b4)
         (on b1 b7) (on b3 b1) (on b6 b3) (clear b6) (clear t2) (clear t3) (clear t4))
  (:goal (and (on b7 t1) (on b3 t3) (on b10 t2) (on b9 b10) (on b2 b9) (on b5 b2) (on b8 b5)
              (on b4 b8) (on b6 b4) (on b1 b6))))
)";

struct Outcome {
  RunStatus status = RunStatus::kRunning;
  Statistics statistics;
  std::string message;
  std::string plan_text;  // the validated IPC plan when solved
  std::string dump;       // the final partial plan
  std::vector<std::string> decisions;
};

// Everything one run needs: the task as the planner prepares it, the
// registry of the statically linked plugins, the plan and the scheduler.
class PlannerRun {
 public:
  explicit PlannerRun(bb::PlanningTask task) : task_(std::move(task)) {
    blackboard::prepare_hierarchical_task(task_);
    registry_.register_static(IPEM_STATIC_PLUGIN_INFO(reduce)());
    registry_.register_static(IPEM_STATIC_PLUGIN_INFO(linearize)());
    registry_.register_static(IPEM_STATIC_PLUGIN_INFO(expand)());
    registry_.register_static(IPEM_STATIC_PLUGIN_INFO(ipem_strategy)());
    registry_.register_static(IPEM_STATIC_PLUGIN_INFO(best_first)());
    registry_.register_static(IPEM_STATIC_PLUGIN_INFO(test_throwing)());
    plan_ = std::make_unique<bb::Plan>(task_);
  }

  static PlannerRun example_run(const std::string& domain, const std::string& problem) {
    return PlannerRun(pddl::read_files(example(domain), example(problem)));
  }

  // Builds the scheduler with `strategy` (its options `strategy_settings`)
  // over reduce, linearize, expand and `extra` knowledge sources.
  Scheduler& start(const std::string& strategy, std::vector<std::string> strategy_settings = {},
                   int threads = 2, std::vector<std::string> extra = {},
                   ks::OnPluginFailure policy = ks::OnPluginFailure::kStop,
                   std::shared_ptr<const ks::Strategy> custom = nullptr) {
    std::shared_ptr<const ks::Strategy> chosen = custom;
    if (!chosen)
      chosen = registry_.create_strategy(*registry_.find_strategy(strategy), strategy_settings);
    const ks::SearchSettings settings = chosen->search_settings();
    std::vector<ks::GuardedKnowledgeSource> sources;
    std::vector<std::string> names = {"reduce", "linearize", "expand"};
    names.insert(names.end(), extra.begin(), extra.end());
    for (const std::string& name : names) {
      std::vector<std::string> own;
      for (const std::string& setting : settings.knowledge_source_settings)
        if (setting.rfind(name + ".", 0) == 0) own.push_back(setting.substr(name.size() + 1));
      if (name == "throwing") own = throwing_settings_;
      sources.push_back(ks::make_guarded_knowledge_source(
          registry_, *registry_.find_knowledge_source(name), own));
    }
    SchedulerOptions options;
    options.threads = threads;
    options.on_plugin_failure = policy;
    options.accept_solution = [this](const bb::Plan& plan, std::string& reason) {
      if (reject_all_) {
        reason = "refused by the test";
        return false;
      }
      const solution::SolutionPlan extracted = solution::extract_solution(plan);
      const solution::Verdict verdict = solution::validate(task_, extracted);
      reason = verdict.reason;
      if (verdict.valid) plan_text_ = solution::plan_text(task_, extracted);
      return verdict.valid;
    };
    options.on_decision = [this](const DecisionRecord& d) {
      decisions_.push_back(d.knowledge_source + " " + d.fix_kind + " " + d.flaw);
    };
    scheduler_ = std::make_unique<Scheduler>(*plan_, std::move(sources),
                                             StrategyHandle{chosen, strategy, "test"}, options);
    return *scheduler_;
  }

  Outcome finish(const Budget& budget = {}) {
    Outcome out;
    out.status = scheduler_->run(budget);
    out.statistics = scheduler_->statistics();
    out.message = scheduler_->status_message();
    out.plan_text = plan_text_;
    out.dump = plan_->dump();
    out.decisions = decisions_;
    return out;
  }

  bb::Plan& plan() { return *plan_; }
  void reject_all() { reject_all_ = true; }
  void throwing_settings(std::vector<std::string> settings) { throwing_settings_ = settings; }

 private:
  bb::PlanningTask task_;
  ks::Registry registry_;
  std::unique_ptr<bb::Plan> plan_;
  std::unique_ptr<Scheduler> scheduler_;
  std::string plan_text_;
  std::vector<std::string> decisions_;
  bool reject_all_ = false;
  std::vector<std::string> throwing_settings_;
};

Budget generous() {
  Budget budget;
  budget.cycles = 200'000;  // a bound on a broken search, far above what these need
  return budget;
}

struct Example {
  std::string domain;
  std::string problem;
};

const std::vector<Example>& examples() {
  static const std::vector<Example> list = {
      {"blocks/domain.pddl", "blocks/sussman.pddl"},
      {"blocks/domain.pddl", "blocks/figure1.pddl"},
      {"transport/domain.hddl", "transport/two-packages.hddl"},
  };
  return list;
}

class SolvesExamples : public testing::TestWithParam<std::string> {};

TEST_P(SolvesExamples, EveryExampleWithAValidatedPlan) {
  for (const Example& e : examples()) {
    SCOPED_TRACE(e.problem);
    PlannerRun run = PlannerRun::example_run(e.domain, e.problem);
    run.start(GetParam());
    const Outcome out = run.finish(generous());
    ASSERT_EQ(out.status, RunStatus::kSolved) << out.message;
    EXPECT_FALSE(out.plan_text.empty());
    EXPECT_GT(out.statistics.plans_created, 0u);
    EXPECT_EQ(out.decisions.size(), out.statistics.plans_created);
    std::uint64_t fixed = 0;
    for (const auto& [flaw_class, count] : out.statistics.fixed_by_class) fixed += count;
    EXPECT_EQ(fixed, out.statistics.plans_created);
    EXPECT_EQ(out.statistics.plugin_failures, 0u);
  }
}

INSTANTIATE_TEST_SUITE_P(Strategies, SolvesExamples, testing::Values("ipem", "best-first"),
                         [](const auto& info) {
                           return info.param == "ipem" ? std::string("Ipem")
                                                       : std::string("BestFirst");
                         });

TEST(Scheduler, FiveBlocksWithBothStrategies) {
  for (const std::string strategy : {"ipem", "best-first"}) {
    SCOPED_TRACE(strategy);
    PlannerRun run(pddl::read_strings(
        [] {
          std::ifstream in(example("blocks/domain.pddl"));
          return std::string(std::istreambuf_iterator<char>(in), {});
        }(),
        kFiveBlocksProblem));
    run.start(strategy);
    const Outcome out = run.finish(generous());
    ASSERT_EQ(out.status, RunStatus::kSolved) << out.message;
    EXPECT_NE(out.plan_text.find("(move"), std::string::npos);
  }
}

// The state-space guide changes which plans come first, never what is
// accepted: with and without it every example is solved and validated, and
// following it the search expands fewer partial plans.
TEST(Scheduler, BestFirstSolvesWithAndWithoutItsGuide) {
  const std::string domain = [] {
    std::ifstream in(example("blocks/domain.pddl"));
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  Outcome guided, unguided;
  for (const std::string guide : {"state-space", "none"}) {
    SCOPED_TRACE(guide);
    for (const Example& e : examples()) {
      SCOPED_TRACE(e.problem);
      PlannerRun run = PlannerRun::example_run(e.domain, e.problem);
      run.start("best-first", {"guide=" + guide});
      const Outcome out = run.finish(generous());
      ASSERT_EQ(out.status, RunStatus::kSolved) << out.message;
      EXPECT_FALSE(out.plan_text.empty());
    }
    PlannerRun run(pddl::read_strings(domain, kFiveBlocksProblem));
    run.start("best-first", {"guide=" + guide});
    (guide == "none" ? unguided : guided) = run.finish(generous());
    ASSERT_EQ((guide == "none" ? unguided : guided).status, RunStatus::kSolved);
  }
  EXPECT_LT(guided.statistics.plans_expanded, unguided.statistics.plans_expanded);
}

// Least cost flaw repair on the default evaluation, rating each child when
// it is made or, deferred, when it is taken from the open list; counts the
// plans it rates.
class CountingEvaluations final : public ks::Strategy {
 public:
  explicit CountingEvaluations(bool deferred) : deferred_(deferred) {}
  ks::SearchSettings search_settings() const override {
    ks::SearchSettings settings;
    settings.deferred_evaluation = deferred_;
    return settings;
  }
  bool prefer(const bb::Plan&, const ks::AgendaEntry& a, const ks::AgendaEntry& b) const override {
    if (a.fixes().size() != b.fixes().size()) return a.fixes().size() < b.fixes().size();
    return a.flaw() < b.flaw();
  }
  double evaluate(const bb::Plan& plan,
                  std::span<const ks::AgendaEntry* const> agenda) const override {
    ++evaluations;
    return ks::Strategy::evaluate(plan, agenda);
  }
  mutable std::uint64_t evaluations = 0;

 private:
  bool deferred_;
};

// Deferred evaluation changes which plans are rated, never what is
// accepted: both solve and validate, and deferred rates only the plans it
// takes from the open list, far fewer than it makes.
TEST(Scheduler, DeferredEvaluationRatesOnlyThePlansItTakes) {
  for (const std::string problem : {"blocks/sussman.pddl", "blocks/figure1.pddl"}) {
    SCOPED_TRACE(problem);
    std::uint64_t rated[2] = {0, 0};
    for (const bool deferred : {false, true}) {
      PlannerRun run = PlannerRun::example_run("blocks/domain.pddl", problem);
      const auto strategy = std::make_shared<CountingEvaluations>(deferred);
      run.start("counting", {}, 2, {}, ks::OnPluginFailure::kStop, strategy);
      const Outcome out = run.finish(generous());
      ASSERT_EQ(out.status, RunStatus::kSolved) << out.message;
      EXPECT_FALSE(out.plan_text.empty());
      rated[deferred] = strategy->evaluations;
      if (deferred) {
        // Every plan rated was taken: expanded, or put back behind a better one.
        EXPECT_LE(strategy->evaluations, out.statistics.plans_expanded * 2);
        EXPECT_LT(strategy->evaluations, out.statistics.plans_created);
      } else {
        EXPECT_EQ(strategy->evaluations, out.statistics.plans_created);
      }
    }
    EXPECT_LT(rated[1], rated[0]);
  }
  // The default strategy's option: both settings solve every example.
  for (const std::string evaluation : {"eager", "deferred"})
    for (const Example& e : examples()) {
      SCOPED_TRACE(evaluation + " " + e.problem);
      PlannerRun run = PlannerRun::example_run(e.domain, e.problem);
      run.start("best-first", {"evaluation=" + evaluation});
      const Outcome out = run.finish(generous());
      ASSERT_EQ(out.status, RunStatus::kSolved) << out.message;
    }
}

// With deferred evaluation the default strategy names the fix that makes
// the guide's link first, so the plans it takes are the ones it refines:
// hardly a cycle goes to a child put back behind a better plan.
TEST(Scheduler, DeferredBestFirstTakesTheGuidesFixFirst) {
  const std::string domain = [] {
    std::ifstream in(example("blocks/domain.pddl"));
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  PlannerRun run(pddl::read_strings(domain, kTenBlocksProblem));
  run.start("best-first");
  const Outcome out = run.finish(generous());
  ASSERT_EQ(out.status, RunStatus::kSolved) << out.message;
  EXPECT_LE(out.statistics.cycles,
            out.statistics.plans_expanded + out.statistics.plans_expanded / 10);
  EXPECT_GT(out.statistics.plans_created, 2 * out.statistics.cycles);
}

// A guide search stopped by its own limit leaves the strategy without a
// guide: the plain search still solves the problem.
TEST(Scheduler, BestFirstWithoutRoomForItsGuideSearchesAlone) {
  PlannerRun run = PlannerRun::example_run("blocks/domain.pddl", "blocks/sussman.pddl");
  run.start("best-first", {"guide-expansions=0"});
  const Outcome out = run.finish(generous());
  ASSERT_EQ(out.status, RunStatus::kSolved) << out.message;
}

// The same decisions, statistics and final plan for 1 and 2 detection
// threads (and for a block size that splits the plans into many blocks).
TEST(Scheduler, ThreadCountChangesNothing) {
  for (const std::string strategy : {"ipem", "best-first"}) {
    for (const Example& e : examples()) {
      SCOPED_TRACE(strategy + " " + e.problem);
      std::vector<Outcome> outcomes;
      for (int threads : {1, 2, 4}) {
        PlannerRun run = PlannerRun::example_run(e.domain, e.problem);
        run.start(strategy, {}, threads);
        outcomes.push_back(run.finish(generous()));
      }
      for (const Outcome& out : outcomes) {
        EXPECT_EQ(out.status, outcomes[0].status);
        EXPECT_EQ(out.plan_text, outcomes[0].plan_text);
        EXPECT_EQ(out.dump, outcomes[0].dump);
        EXPECT_EQ(out.decisions, outcomes[0].decisions);
        EXPECT_EQ(out.statistics.plans_created, outcomes[0].statistics.plans_created);
        EXPECT_EQ(out.statistics.plans_expanded, outcomes[0].statistics.plans_expanded);
        EXPECT_EQ(out.statistics.backtracks, outcomes[0].statistics.backtracks);
        EXPECT_EQ(out.statistics.fixed_by_class, outcomes[0].statistics.fixed_by_class);
      }
    }
  }
}

TEST(Scheduler, StepBudgetStopsAndTheRunResumes) {
  for (const std::string strategy : {"ipem", "best-first"}) {
    SCOPED_TRACE(strategy);
    PlannerRun run = PlannerRun::example_run("blocks/domain.pddl", "blocks/sussman.pddl");
    run.start(strategy);
    Budget one;
    one.cycles = 1;
    const Outcome stopped = run.finish(one);
    EXPECT_EQ(stopped.status, RunStatus::kStepLimit);
    EXPECT_EQ(stopped.statistics.cycles, 1u);
    EXPECT_EQ(stopped.message, "the step limit of 1 cycles ran out");
    const Outcome resumed = run.finish(generous());
    EXPECT_EQ(resumed.status, RunStatus::kSolved) << resumed.message;
  }
}

TEST(Scheduler, TimeBudgetOfZeroStopsBeforeAnyCycle) {
  PlannerRun run = PlannerRun::example_run("blocks/domain.pddl", "blocks/sussman.pddl");
  run.start("best-first");
  Budget none;
  none.time = std::chrono::duration<double>(0);
  const Outcome out = run.finish(none);
  EXPECT_EQ(out.status, RunStatus::kTimeLimit);
  EXPECT_EQ(out.statistics.cycles, 0u);
}

TEST(Scheduler, MemoryBudgetBelowTheProcessSizeStops) {
  PlannerRun run = PlannerRun::example_run("blocks/domain.pddl", "blocks/sussman.pddl");
  run.start("best-first");
  Budget tiny;
  tiny.memory_bytes = 1;
  EXPECT_EQ(run.finish(tiny).status, RunStatus::kMemoryLimit);
}

TEST(Scheduler, ProvesThatAnUnsolvableProblemHasNoPlan) {
  for (const std::string strategy : {"ipem", "best-first"}) {
    SCOPED_TRACE(strategy);
    PlannerRun run(pddl::read_strings(kUnsolvableDomain, kUnsolvableProblem));
    run.start(strategy);
    const Outcome out = run.finish(generous());
    EXPECT_EQ(out.status, RunStatus::kNoSolution) << out.message;
    EXPECT_TRUE(out.plan_text.empty());
  }
}

TEST(Scheduler, DepthFirstBoundTooSmallSaysSoAndDeepeningFindsThePlan) {
  {
    PlannerRun run = PlannerRun::example_run("blocks/domain.pddl", "blocks/sussman.pddl");
    run.start("ipem", {"initial-step-bound=1", "step-bound-increment=0"});
    const Outcome out = run.finish(generous());
    EXPECT_EQ(out.status, RunStatus::kNoSolution);
    EXPECT_EQ(out.message, "no plan of at most 1 steps exists");
    EXPECT_GT(out.statistics.backtracks, 0u);
  }
  PlannerRun run = PlannerRun::example_run("blocks/domain.pddl", "blocks/sussman.pddl");
  run.start("ipem", {"initial-step-bound=1", "step-bound-increment=1"});
  const Outcome out = run.finish(generous());
  ASSERT_EQ(out.status, RunStatus::kSolved) << out.message;
  EXPECT_GE(out.statistics.step_bound, 3u);  // Sussman needs three moves
  EXPECT_GT(out.statistics.iterations, 1u);
}

TEST(Scheduler, RefusedSolutionsAreDeadEndsUntilTheSpaceIsExhausted) {
  for (const std::string strategy : {"ipem", "best-first"}) {
    SCOPED_TRACE(strategy);
    PlannerRun run = PlannerRun::example_run("blocks/domain.pddl", "blocks/figure1.pddl");
    run.reject_all();
    run.start(strategy, strategy == "ipem" ? std::vector<std::string>{"initial-step-bound=2",
                                                                      "step-bound-increment=0"}
                                           : std::vector<std::string>{});
    Budget budget;
    budget.cycles = 3000;
    const Outcome out = run.finish(budget);
    EXPECT_NE(out.status, RunStatus::kSolved);
    EXPECT_GT(out.statistics.rejected_solutions, 0u);
  }
}

TEST(Scheduler, BacktrackingRestoresThePlanExactly) {
  PlannerRun run = PlannerRun::example_run("blocks/domain.pddl", "blocks/sussman.pddl");
  const std::string root = run.plan().dump();
  run.start("ipem", {"initial-step-bound=2", "step-bound-increment=0"});
  const Outcome out = run.finish(generous());
  ASSERT_EQ(out.status, RunStatus::kNoSolution);
  EXPECT_EQ(run.plan().dump(), root);  // every decision taken back
}

class ThrowingStrategy final : public ks::Strategy {
 public:
  ks::SearchSettings search_settings() const override { return {}; }
  bool prefer(const bb::Plan&, const ks::AgendaEntry&, const ks::AgendaEntry&) const override {
    throw std::runtime_error("no preference today");
  }
};

// Depth-first over the flaws in key order; notes the deadline of each run.
class DeadlineRecorder final : public ks::Strategy {
 public:
  ks::SearchSettings search_settings() const override { return {}; }
  void begin_run(std::optional<std::chrono::steady_clock::time_point> deadline) const override {
    deadlines.push_back(deadline);
  }
  bool prefer(const bb::Plan&, const ks::AgendaEntry& a, const ks::AgendaEntry& b) const override {
    return a.flaw() < b.flaw();
  }
  mutable std::vector<std::optional<std::chrono::steady_clock::time_point>> deadlines;
};

TEST(Scheduler, EveryRunTellsTheStrategyItsDeadline) {
  PlannerRun run = PlannerRun::example_run("blocks/domain.pddl", "blocks/sussman.pddl");
  const auto recorder = std::make_shared<DeadlineRecorder>();
  run.start("recorder", {}, 2, {}, ks::OnPluginFailure::kStop, recorder);
  Budget one;
  one.cycles = 1;
  run.finish(one);  // no time limit
  Budget timed = generous();
  timed.time = std::chrono::seconds(30);
  const auto before = std::chrono::steady_clock::now();
  run.finish(timed);
  ASSERT_EQ(recorder->deadlines.size(), 2u);
  EXPECT_FALSE(recorder->deadlines[0].has_value());
  ASSERT_TRUE(recorder->deadlines[1].has_value());
  EXPECT_GE(*recorder->deadlines[1], before + std::chrono::seconds(30));
  EXPECT_LE(*recorder->deadlines[1], std::chrono::steady_clock::now() + std::chrono::seconds(30));
}

TEST(Scheduler, AThrowingStrategyStopsTheRunWithItsMessage) {
  PlannerRun run = PlannerRun::example_run("blocks/domain.pddl", "blocks/sussman.pddl");
  run.start("thrower", {}, 2, {}, ks::OnPluginFailure::kSkipFix,
            std::make_shared<ThrowingStrategy>());
  const Outcome out = run.finish(generous());
  EXPECT_EQ(out.status, RunStatus::kStopped);
  EXPECT_EQ(out.message, "plugin 'test', strategy 'thrower', prefer: no preference today");
}

// A strategy whose begin_run throws: the run stops before any cycle, with
// the plan untouched and the message naming the plugin and the call.
class ThrowingAtStart final : public ks::Strategy {
 public:
  ks::SearchSettings search_settings() const override { return {}; }
  void begin_run(std::optional<std::chrono::steady_clock::time_point>) const override {
    throw std::runtime_error("no clock here");
  }
  bool prefer(const bb::Plan&, const ks::AgendaEntry& a, const ks::AgendaEntry& b) const override {
    return a.flaw() < b.flaw();
  }
};

TEST(Scheduler, AStrategyThrowingAtTheStartOfARunStopsItBeforeAnyCycle) {
  PlannerRun run = PlannerRun::example_run("blocks/domain.pddl", "blocks/sussman.pddl");
  const std::string before = run.plan().dump();
  run.start("starter", {}, 2, {}, ks::OnPluginFailure::kSkipFix,
            std::make_shared<ThrowingAtStart>());
  const Outcome out = run.finish(generous());
  EXPECT_EQ(out.status, RunStatus::kStopped);
  EXPECT_EQ(out.message, "plugin 'test', strategy 'starter', begin_run: no clock here");
  EXPECT_EQ(out.statistics.cycles, 0u);
  EXPECT_EQ(out.dump, before);
}

TEST(Scheduler, AThrowingKnowledgeSourceStopsOrIsSkippedByPolicy) {
  {
    PlannerRun run = PlannerRun::example_run("blocks/domain.pddl", "blocks/sussman.pddl");
    run.throwing_settings({"throw-in=fixes"});
    run.start("best-first", {}, 2, {"throwing"}, ks::OnPluginFailure::kStop);
    const Outcome out = run.finish(generous());
    ASSERT_EQ(out.status, RunStatus::kStopped);
    EXPECT_NE(out.message.find("knowledge source 'throwing'"), std::string::npos) << out.message;
    EXPECT_NE(out.message.find("deliberate failure in fixes"), std::string::npos) << out.message;
  }
  // Skipped: a task whose fixes cannot be built has none, so every plan with
  // a primitive step (all of them need one) is a dead end: no plan.
  PlannerRun run = PlannerRun::example_run("blocks/domain.pddl", "blocks/sussman.pddl");
  run.throwing_settings({"throw-in=fixes"});
  run.start("best-first", {}, 2, {"throwing"}, ks::OnPluginFailure::kSkipFix);
  const Outcome out = run.finish(generous());
  EXPECT_EQ(out.status, RunStatus::kNoSolution) << out.message;
  EXPECT_GT(out.statistics.plugin_failures, 0u);
}

TEST(Scheduler, RefusesAKnowledgeSourceGivenTwice) {
  PlannerRun run = PlannerRun::example_run("blocks/domain.pddl", "blocks/sussman.pddl");
  EXPECT_THROW(run.start("best-first", {}, 2, {"reduce"}), std::invalid_argument);
}

}  // namespace
}  // namespace ipem::scheduler

// The scheduler's verification mode (SchedulerOptions::verify_detection,
// or IPEM_VERIFY_DETECTION in the environment): on every cycle of the test
// suite's planning and execution scenarios the flaws kept between cycles
// are those of a full detection, for every shipped strategy and thread
// count; and a knowledge source whose anchors fall short is caught, loudly.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "blackboard/method_preconditions.h"
#include "knowledge_sources/flaw_classes.h"
#include "knowledge_sources/registry.h"
#include "pddl/reader.h"
#include "plugins/builtin/builtin_plugins.h"
#include "scheduler/scheduler.h"
#include "tests/scheduler/executive_test_support.h"

namespace ipem::scheduler {
namespace {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;

std::filesystem::path example(const std::string& relative) {
  return std::filesystem::path(IPEM_SOURCE_DIR) / "examples" / "domains" / relative;
}

struct Planning {
  bb::PlanningTask task;
  ks::Registry registry;
  std::unique_ptr<bb::Plan> plan;
  std::unique_ptr<Scheduler> scheduler;

  // `all_sources`: the execution ones too, as the executive has them.
  Planning(const std::string& domain, const std::string& problem, const std::string& strategy,
           const std::vector<std::string>& strategy_settings, bool all_sources, int threads,
           std::vector<ks::GuardedKnowledgeSource> extra = {}, bool verify = true)
      : task(pddl::read_files(example(domain), example(problem))) {
    blackboard::prepare_hierarchical_task(task);
    plugins::register_builtin_plugins(registry);
    const std::shared_ptr<const ks::Strategy> chosen =
        registry.create_strategy(*registry.find_strategy(strategy), strategy_settings);
    std::vector<ks::GuardedKnowledgeSource> sources;
    for (ks::GuardedKnowledgeSource& source : ks::make_guarded_knowledge_sources(
             registry, chosen->search_settings().knowledge_source_settings))
      if (all_sources || !knowledge_sources::is_execution_class(source.info().flaw_class))
        sources.push_back(std::move(source));
    for (ks::GuardedKnowledgeSource& source : extra) sources.push_back(std::move(source));
    plan = std::make_unique<bb::Plan>(task);
    SchedulerOptions options;
    options.threads = threads;
    options.verify_detection = verify;
    scheduler = std::make_unique<Scheduler>(*plan, std::move(sources),
                                            StrategyHandle{chosen, strategy, "test"}, options);
  }
};

struct PlanningCase {
  const char* domain;
  const char* problem;
};

class PlanWithVerification : public ::testing::TestWithParam<PlanningCase> {};

TEST_P(PlanWithVerification, EveryCycleAgreesWithAFullDetection) {
  struct Strategy {
    const char* name;
    std::vector<std::string> settings;
  };
  const std::vector<Strategy> strategies = {
      {"best-first", {}}, {"best-first", {"guide=none"}}, {"ipem", {}}};
  for (const Strategy& strategy : strategies)
    for (bool all_sources : {false, true})
      for (int threads : {1, 2}) {
        SCOPED_TRACE(std::string(strategy.name) + (strategy.settings.empty() ? "" : " guide=none") +
                     (all_sources ? ", every source" : ", planning sources") + ", " +
                     std::to_string(threads) + " threads");
        Planning run(GetParam().domain, GetParam().problem, strategy.name, strategy.settings,
                     all_sources, threads);
        Budget budget;
        budget.cycles = 1500;
        EXPECT_NO_THROW(run.scheduler->run(budget));
        EXPECT_GT(run.scheduler->statistics().cycles, 0u);
      }
}

INSTANTIATE_TEST_SUITE_P(
    Examples, PlanWithVerification,
    ::testing::Values(PlanningCase{"blocks/domain.pddl", "blocks/sussman.pddl"},
                      PlanningCase{"blocks/domain.pddl", "blocks/figure1.pddl"},
                      PlanningCase{"blocks/domain.pddl", "blocks/figure1-baby.pddl"},
                      PlanningCase{"blocks-arm/domain.pddl", "blocks-arm/sussman.pddl"},
                      PlanningCase{"figure1/domain.pddl", "figure1/problem.pddl"},
                      PlanningCase{"dinner/domain.hddl", "dinner/sandy.hddl"},
                      PlanningCase{"transport/domain.hddl", "transport/two-packages.hddl"},
                      PlanningCase{"unsolvable/domain.pddl", "unsolvable/locked-vault.pddl"}));

struct ScenarioCase {
  const char* scenario;
  const char* strategy;
};

class RunWithVerification : public ::testing::TestWithParam<ScenarioCase> {};

TEST_P(RunWithVerification, EveryCycleAgreesWithAFullDetection) {
  for (BacktrackPolicy policy : {BacktrackPolicy::kCarryOn, BacktrackPolicy::kAfresh}) {
    ExecutiveOptions options;
    options.scheduler.verify_detection = true;
    options.policy = policy;
    options.budget.cycles = 3000;
    testing::ExecutiveRun run(sim::read_scenario(testing::scenario_path(GetParam().scenario)),
                              GetParam().strategy, {}, options);
    EXPECT_NO_THROW(run.run()) << run.dump();
  }
}

INSTANTIATE_TEST_SUITE_P(Scenarios, RunWithVerification,
                         ::testing::Values(ScenarioCase{"figure1.scenario", "best-first"},
                                           ScenarioCase{"figure1.scenario", "ipem"},
                                           ScenarioCase{"dinner.scenario", "best-first"},
                                           ScenarioCase{"dinner.scenario", "ipem"},
                                           ScenarioCase{"random-baby.scenario", "best-first"},
                                           ScenarioCase{"random-baby.scenario", "ipem"},
                                           ScenarioCase{"unreachable.scenario", "best-first"}));

// Declares anchored detection of one flaw per live range (at its consumer)
// but names only the steps changed themselves: a range added to an old
// step is missed.
class ShortAnchors final : public ks::KnowledgeSource {
 public:
  ShortAnchors() {
    info_ = ks::KnowledgeSourceInfo{"short-anchors",
                                    "1",
                                    "Misses ranges.",
                                    "range-count",
                                    bb::EventKind::kRangeAdded | bb::EventKind::kRangeRemoved,
                                    {},
                                    {"none"}};
    info_.detection = ks::DetectionScope::kAnchors;
  }
  const ks::KnowledgeSourceInfo& info() const override { return info_; }
  void detect(const bb::Plan& plan, ks::StepRange steps,
              std::vector<ks::Flaw>& out) const override {
    for (bb::StepId s = steps.first; s < steps.last && s < plan.step_count(); ++s)
      for (bb::RangeId r : plan.ranges_consumed_by(s))
        if (plan.range_alive(r)) out.push_back(ks::Flaw{0, {s, r, 0, 0}});
  }
  void affected_anchors(const bb::Plan&, const bb::PlanChanges& changes, std::span<const ks::Flaw>,
                        ks::AnchorSet& anchors) const override {
    anchors.add(changes.changed_steps().ids());
  }
  std::vector<ks::Fix> fixes(const bb::Plan&, const ks::Flaw&) const override { return {}; }
  bool apply(bb::Plan&, const ks::Flaw&, const ks::Fix&) const override { return false; }
  std::string describe(const bb::Plan&, const ks::Flaw& flaw) const override {
    return "range r" + std::to_string(flaw.key[1]);
  }

 private:
  ks::KnowledgeSourceInfo info_;
};

std::vector<ks::GuardedKnowledgeSource> short_anchors() {
  std::vector<ks::GuardedKnowledgeSource> extra;
  extra.emplace_back(std::make_shared<ShortAnchors>(), "test", 1000);
  return extra;
}

TEST(Verification, CatchesASourceWhoseAnchorsFallShort) {
  Planning run("blocks/domain.pddl", "blocks/sussman.pddl", "best-first", {}, false, 1,
               short_anchors());
  Budget budget;
  budget.cycles = 200;
  try {
    run.scheduler->run(budget);
    FAIL() << "the difference went unnoticed";
  } catch (const std::logic_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("incremental detection differs from a full detection"), std::string::npos)
        << what;
    EXPECT_NE(what.find("knowledge source 'short-anchors'"), std::string::npos) << what;
    EXPECT_NE(what.find("missing {"), std::string::npos) << what;
    EXPECT_NE(what.find("RangeAdded"), std::string::npos) << what;
  }
}

TEST(Verification, TheEnvironmentSwitchesItOn) {
  const char* before = std::getenv("IPEM_VERIFY_DETECTION");
  const std::string saved = before ? before : "";
  ::setenv("IPEM_VERIFY_DETECTION", "1", 1);
  Planning on("blocks/domain.pddl", "blocks/sussman.pddl", "best-first", {}, false, 1,
              short_anchors(), /*verify=*/false);
  ::setenv("IPEM_VERIFY_DETECTION", "0", 1);
  Planning off("blocks/domain.pddl", "blocks/sussman.pddl", "best-first", {}, false, 1,
               short_anchors(), /*verify=*/false);
  if (before)
    ::setenv("IPEM_VERIFY_DETECTION", saved.c_str(), 1);
  else
    ::unsetenv("IPEM_VERIFY_DETECTION");
  Budget budget;
  budget.cycles = 200;
  EXPECT_THROW(on.scheduler->run(budget), std::logic_error);
  EXPECT_NO_THROW(off.scheduler->run(budget));
}

}  // namespace
}  // namespace ipem::scheduler

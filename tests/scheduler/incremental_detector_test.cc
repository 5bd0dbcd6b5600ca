// Detection driven by events (scheduler/incremental_detector.h): on random
// walks of fixes and undos over the project's tasks, with every built-in
// knowledge source (and each option that changes what they detect), the
// kept flaws are those of a full detection after every step; undo restores
// them without detecting anything; sources are woken only by their
// triggers; a source that breaks its anchoring promise is detected whole.

#include "scheduler/incremental_detector.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "blackboard/method_preconditions.h"
#include "knowledge_sources/registry.h"
#include "pddl/reader.h"
#include "plugins/builtin/builtin_plugins.h"
#include "scheduler/flaw_detector.h"

namespace ipem::scheduler {
namespace {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;

std::filesystem::path example(const std::string& relative) {
  return std::filesystem::path(IPEM_SOURCE_DIR) / "examples" / "domains" / relative;
}

struct Fixture {
  bb::PlanningTask task;
  ks::Registry registry;
  std::vector<ks::GuardedKnowledgeSource> sources;
  std::vector<const ks::GuardedKnowledgeSource*> list;
  std::unique_ptr<bb::Plan> plan;

  Fixture(const std::string& domain, const std::string& problem,
          const std::vector<std::string>& settings = {})
      : task(pddl::read_files(example(domain), example(problem))) {
    blackboard::prepare_hierarchical_task(task);
    plugins::register_builtin_plugins(registry);
    sources = ks::make_guarded_knowledge_sources(registry, settings);
    for (const ks::GuardedKnowledgeSource& source : sources) list.push_back(&source);
    plan = std::make_unique<bb::Plan>(task);
  }
};

std::string text(const std::vector<ks::Flaw>& flaws) {
  std::string out;
  for (const ks::Flaw& f : flaws)
    out += std::to_string(f.source) + ":" + std::to_string(f.key[0]) + "," +
           std::to_string(f.key[1]) + "," + std::to_string(f.key[2]) + " ";
  return out;
}

// A walk: apply a fix of a random flaw (any source, execution ones too),
// now and then the world's change or an undo to an earlier mark; after
// each move the incremental detector must agree with a full detection.
void random_walk(Fixture& fixture, unsigned seed, int moves, int threads) {
  FlawDetector full(threads, 4);  // small blocks: more than one on small plans
  FlawDetector used(threads, 4);
  IncrementalDetector incremental(*fixture.plan, fixture.list, used);
  bb::Plan& plan = *fixture.plan;
  std::mt19937 random(seed);
  std::vector<std::size_t> marks{plan.mark()};
  for (int move = 0; move < moves; ++move) {
    const DetectionResult expected = full.detect(plan, fixture.list);
    const DetectionResult got = incremental.detect();
    ASSERT_EQ(text(got.flaws), text(expected.flaws))
        << "seed " << seed << ", move " << move << ", mark " << plan.mark();
    ASSERT_EQ(got.failures.size(), expected.failures.size());
    const unsigned roll = random() % 10;
    if (roll < 2 && marks.size() > 1) {
      marks.resize(1 + random() % (marks.size() - 1));
      plan.undo_to(marks.back());
      continue;
    }
    if (roll == 2 && plan.cwd_slot_count() > 0) {
      // The world takes a fact away, or puts back one it took.
      const bb::CwdFactId fact = random() % plan.cwd_slot_count();
      const bb::GroundAtom atom = plan.cwd_fact(fact);
      if (plan.cwd_fact_alive(fact))
        plan.remove_cwd_fact(atom);
      else
        plan.add_cwd_fact(atom);
      marks.push_back(plan.mark());
      continue;
    }
    if (expected.flaws.empty()) break;
    const ks::Flaw flaw = expected.flaws[random() % expected.flaws.size()];
    const ks::GuardedKnowledgeSource* source = nullptr;
    for (const ks::GuardedKnowledgeSource& s : fixture.sources)
      if (s.source_index() == flaw.source) source = &s;
    ASSERT_NE(source, nullptr);
    const ks::FixesOutcome fixes = source->fixes(plan, flaw);
    if (fixes.fixes.empty()) continue;
    if (source->apply(plan, flaw, fixes.fixes[random() % fixes.fixes.size()]).status ==
        ks::ApplyStatus::kApplied)
      marks.push_back(plan.mark());
  }
}

struct WalkCase {
  const char* domain;
  const char* problem;
  std::vector<std::string> settings;
};

class RandomWalk : public ::testing::TestWithParam<WalkCase> {};

TEST_P(RandomWalk, KeptFlawsAreThoseOfAFullDetection) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    Fixture fixture(GetParam().domain, GetParam().problem, GetParam().settings);
    random_walk(fixture, seed, 120, seed % 2 == 0 ? 2 : 1);
    if (::testing::Test::HasFatalFailure()) return;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Examples, RandomWalk,
    ::testing::Values(
        WalkCase{"blocks/domain.pddl", "blocks/sussman.pddl", {}},
        WalkCase{"blocks/domain.pddl", "blocks/figure1.pddl", {}},
        WalkCase{"blocks/domain.pddl",
                 "blocks/figure1.pddl",
                 {"linearize.codesignation=possible", "execute.codesignation=possible",
                  "extend-range.serendipitous=true"}},
        WalkCase{"blocks-arm/domain.pddl", "blocks-arm/sussman.pddl", {}},
        WalkCase{
            "figure1/domain.pddl", "figure1/problem.pddl", {"linearize.codesignation=possible"}},
        WalkCase{"dinner/domain.hddl", "dinner/sandy.hddl", {}},
        WalkCase{"transport/domain.hddl", "transport/two-packages.hddl", {}},
        WalkCase{
            "transport/domain.hddl", "transport/two-packages.hddl", {"reduce.new-in-htn=true"}}));

TEST(IncrementalDetector, UndoRestoresTheKeptFlawsWithoutDetecting) {
  Fixture fixture("blocks/domain.pddl", "blocks/figure1.pddl");
  FlawDetector detector(1);
  IncrementalDetector incremental(*fixture.plan, fixture.list, detector);
  const DetectionResult first = incremental.detect();
  ASSERT_FALSE(first.flaws.empty());
  EXPECT_EQ(incremental.counters().full_detections, 1u);
  const std::size_t mark = fixture.plan->mark();
  // reduce's first fix of its first flaw: a range, perhaps with a step.
  const ks::GuardedKnowledgeSource& reduce = fixture.sources[0];
  ASSERT_EQ(reduce.info().name, "reduce");
  const ks::Flaw flaw = first.flaws.front();
  ASSERT_EQ(flaw.source, reduce.source_index());
  ASSERT_EQ(
      reduce.apply(*fixture.plan, flaw, reduce.fixes(*fixture.plan, flaw).fixes.front()).status,
      ks::ApplyStatus::kApplied);
  const DetectionResult second = incremental.detect();
  EXPECT_NE(text(second.flaws), text(first.flaws));
  const IncrementalDetector::Counters after_fix = incremental.counters();
  EXPECT_EQ(after_fix.full_detections, 1u);
  EXPECT_GT(after_fix.steps_detected, 0u);

  fixture.plan->undo_to(mark);
  const DetectionResult third = incremental.detect();
  EXPECT_EQ(text(third.flaws), text(first.flaws));
  EXPECT_EQ(incremental.counters().steps_detected, after_fix.steps_detected);
  EXPECT_EQ(incremental.counters().sources_woken, after_fix.sources_woken);
  EXPECT_EQ(incremental.counters().full_detections, 1u);
}

// A test source that counts live steps: whole-plan detection (the default),
// woken only by StepAdded and StepRemoved.
class StepCounter final : public ks::KnowledgeSource {
 public:
  explicit StepCounter(ks::DetectionScope scope, bool reversed = false) : reversed_(reversed) {
    info_ = ks::KnowledgeSourceInfo{"step-counter",
                                    "1",
                                    "Counts steps.",
                                    "counted-step",
                                    bb::EventKind::kStepAdded | bb::EventKind::kStepRemoved,
                                    {},
                                    {"none"}};
    info_.detection = scope;
  }
  const ks::KnowledgeSourceInfo& info() const override { return info_; }
  // One flaw per live step; `reversed` reports a block's steps backwards,
  // which breaks the anchoring promise.
  void detect(const bb::Plan& plan, ks::StepRange steps,
              std::vector<ks::Flaw>& out) const override {
    for (bb::StepId s = steps.first; s < steps.last && s < plan.step_count(); ++s) {
      const bb::StepId step = reversed_ ? steps.last - 1 - (s - steps.first) : s;
      if (step < plan.step_count() && plan.alive(step)) out.push_back(ks::Flaw{0, {step, 0, 0, 0}});
    }
  }
  void affected_anchors(const bb::Plan&, const bb::PlanChanges& changes, std::span<const ks::Flaw>,
                        ks::AnchorSet& anchors) const override {
    anchors.add(changes.changed_steps().ids());
  }
  std::vector<ks::Fix> fixes(const bb::Plan&, const ks::Flaw&) const override { return {}; }
  bool apply(bb::Plan&, const ks::Flaw&, const ks::Fix&) const override { return false; }
  std::string describe(const bb::Plan&, const ks::Flaw&) const override { return "step"; }

 private:
  ks::KnowledgeSourceInfo info_;
  bool reversed_;
};

TEST(IncrementalDetector, WakesASourceOnlyOnItsTriggers) {
  Fixture fixture("blocks/domain.pddl", "blocks/sussman.pddl");
  const ks::GuardedKnowledgeSource counter(
      std::make_shared<StepCounter>(ks::DetectionScope::kWholePlan), "test", 99);
  const std::vector<const ks::GuardedKnowledgeSource*> list = {&counter};
  FlawDetector detector(1);
  IncrementalDetector incremental(*fixture.plan, list, detector);
  incremental.detect();
  // A CWD fact is no trigger of it.
  const bb::GroundAtom atom = fixture.plan->cwd_fact(0);
  fixture.plan->remove_cwd_fact(atom);
  incremental.detect();
  EXPECT_EQ(incremental.counters().sources_woken, 0u);
  // A step is, and a whole-plan source is detected over every step.
  fixture.plan->add_primitive_step(0);
  const DetectionResult result = incremental.detect();
  EXPECT_EQ(incremental.counters().sources_woken, 1u);
  EXPECT_EQ(incremental.counters().sources_whole, 1u);
  EXPECT_EQ(result.flaws.size(), fixture.plan->live_steps().size());
}

TEST(IncrementalDetector, ASourceBreakingItsAnchoringIsDetectedWhole) {
  Fixture fixture("blocks/domain.pddl", "blocks/sussman.pddl");
  const ks::GuardedKnowledgeSource counter(
      std::make_shared<StepCounter>(ks::DetectionScope::kAnchors, /*reversed=*/true), "test", 99);
  const std::vector<const ks::GuardedKnowledgeSource*> list = {&counter};
  FlawDetector detector(1, 4);
  FlawDetector full(1, 4);
  IncrementalDetector incremental(*fixture.plan, list, detector);
  for (int i = 0; i < 6; ++i) {
    fixture.plan->add_primitive_step(0);
    EXPECT_EQ(text(incremental.detect().flaws), text(full.detect(*fixture.plan, list).flaws))
        << "step " << i;
  }
}

}  // namespace
}  // namespace ipem::scheduler

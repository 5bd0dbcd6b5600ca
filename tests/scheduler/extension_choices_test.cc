// The choices range extension (paper 3.3.4) gives the search, as the
// scheduler runs them. A serendipitous extension is a choice the search may
// decline (extend-range's keep fix): here taking it leads to a dead end,
// and the plan is found only by keeping the range as it is. Before keep
// existed the extension was the flaw's only fix, so the search was forced
// into it and the space below the world's change was exhausted. And a range
// from an unexecuted step moves to an executing step that produces the
// same, so the unexecuted one goes as redundant.

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "knowledge_sources/registry.h"
#include "pddl/reader.h"
#include "scheduler/scheduler.h"

IPEM_DECLARE_STATIC_PLUGIN(reduce);
IPEM_DECLARE_STATIC_PLUGIN(linearize);
IPEM_DECLARE_STATIC_PLUGIN(extend_range);
IPEM_DECLARE_STATIC_PLUGIN(excise_redundant);
IPEM_DECLARE_STATIC_PLUGIN(ipem_strategy);
IPEM_DECLARE_STATIC_PLUGIN(best_first);

namespace ipem::scheduler {
namespace {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;

// `use` needs (p) and (r); the only way to (r) destroys (p). So (p) must
// come from make-p after make-r: a range for (p) from BEGIN can never
// survive make-r, which must come before use.
constexpr std::string_view kDomain = R"(
(define (domain spoil) (:requirements :strips)
  (:predicates (p) (r) (goal))
  (:action make-p :parameters () :precondition (and) :effect (p))
  (:action make-r :parameters () :precondition (and) :effect (and (r) (not (p))))
  (:action use :parameters () :precondition (and (p) (r)) :effect (goal))))";
constexpr std::string_view kProblem = R"(
(define (problem p) (:domain spoil) (:init) (:goal (goal))))";

class ExtensionChoices : public ::testing::TestWithParam<std::string> {
 protected:
  ExtensionChoices() : task_(pddl::read_strings(kDomain, kProblem, "spoil.pddl", "p.pddl")) {
    for (const ks::PluginInfo& info :
         {IPEM_STATIC_PLUGIN_INFO(reduce)(), IPEM_STATIC_PLUGIN_INFO(linearize)(),
          IPEM_STATIC_PLUGIN_INFO(extend_range)(), IPEM_STATIC_PLUGIN_INFO(excise_redundant)(),
          IPEM_STATIC_PLUGIN_INFO(ipem_strategy)(), IPEM_STATIC_PLUGIN_INFO(best_first)()})
      registry_.register_static(info);
    plan_ = std::make_unique<bb::Plan>(task_);
  }

  bb::PredicateId predicate(std::string_view name) const {
    for (bb::PredicateId p = 0; p < task_.domain.predicates.size(); ++p)
      if (task_.domain.symbols.name(task_.domain.predicates[p].name) == name) return p;
    ADD_FAILURE() << "no predicate " << name;
    return 0;
  }

  bb::ActionId action(std::string_view name) const {
    for (bb::ActionId a = 0; a < task_.domain.actions.size(); ++a)
      if (task_.domain.symbols.name(task_.domain.actions[a].name) == name) return a;
    ADD_FAILURE() << "no action " << name;
    return 0;
  }

  // The plan so far: use, for END's goal, with (p) from a new make-p and
  // (r) still open; then the world makes (p) true, so the range for (p)
  // could start at BEGIN (serendipity).
  void plan_then_world_adds_p() {
    use_ = *plan_->add_primitive_step(action("use"));
    make_p_ = *plan_->add_primitive_step(action("make-p"));
    ASSERT_TRUE(plan_->add_range(use_, 0, bb::kEndStep, 0));
    p_range_ = *plan_->add_range(make_p_, 0, use_, 0);
    ASSERT_TRUE(plan_->add_cwd_fact(bb::GroundAtom{predicate("p"), {}}));
  }

  Scheduler& start() {
    // The strategy's settings turn serendipity on (extend-range.serendipitous).
    const std::vector<std::string> serendipity{"serendipity=true"};
    std::shared_ptr<ks::Strategy> strategy =
        registry_.create_strategy(*registry_.find_strategy(GetParam()), serendipity);
    std::vector<ks::GuardedKnowledgeSource> sources = ks::make_guarded_knowledge_sources(
        registry_, strategy->search_settings().knowledge_source_settings);
    SchedulerOptions options;
    options.threads = 1;
    options.describe_decisions = true;
    options.on_decision = [this](const DecisionRecord& record) {
      decisions_.push_back(record.flaw_class + " -> " + record.fix_kind);
    };
    scheduler_ = std::make_unique<Scheduler>(*plan_, std::move(sources),
                                             StrategyHandle{strategy, GetParam(), "test"}, options);
    return *scheduler_;
  }

  bb::PlanningTask task_;  // a test may read another task before making plan_
  ks::Registry registry_;
  std::unique_ptr<bb::Plan> plan_;
  std::unique_ptr<Scheduler> scheduler_;
  std::vector<std::string> decisions_;
  bb::StepId use_ = 0, make_p_ = 0;
  bb::RangeId p_range_ = 0;
};

TEST_P(ExtensionChoices, TheSearchKeepsTheRangeWhenExtendingItLeadsNowhere) {
  plan_then_world_adds_p();
  Scheduler& scheduler = start();
  Budget budget;
  budget.cycles = 500;
  ASSERT_EQ(scheduler.run(budget), RunStatus::kSolved) << scheduler.status_message();
  const bb::Plan& plan = scheduler.plan();
  // The extension was tried (and undone) or weighed, and keep won.
  std::string all;
  for (const std::string& d : decisions_) all += d + "\n";
  EXPECT_NE(all.find("unextended-range -> keep"), std::string::npos) << all;
  // The solution keeps make-p and its range, made again never: (p) comes
  // from make-p, and make-r is ordered before it.
  ASSERT_TRUE(plan.alive(make_p_));
  ASSERT_TRUE(plan.range_alive(p_range_)) << plan.dump();
  EXPECT_NE(plan.range_news_after(p_range_), 0u);
  bb::StepId make_r = bb::kNoStep;
  for (bb::StepId s : plan.live_steps())
    if (s > 1 && plan.schema(s) == action("make-r")) make_r = s;
  ASSERT_NE(make_r, bb::kNoStep) << plan.dump();
  EXPECT_TRUE(plan.necessarily_before(make_r, make_p_));
}

// make-both, executing, will also produce (l), which use takes from
// make-l: the range moves to make-both and make-l goes.
constexpr std::string_view kBothDomain = R"(
(define (domain both) (:requirements :strips)
  (:predicates (l) (g1) (g2))
  (:action make-l :parameters () :precondition (and) :effect (l))
  (:action make-both :parameters () :precondition (and) :effect (and (l) (g2)))
  (:action use :parameters () :precondition (l) :effect (g1))))";
constexpr std::string_view kBothProblem = R"(
(define (problem p) (:domain both) (:init) (:goal (and (g1) (g2)))))";

TEST_P(ExtensionChoices, ARangeMovesToAnExecutingStepAndItsOldProducerGoes) {
  task_ = pddl::read_strings(kBothDomain, kBothProblem, "both.pddl", "p.pddl");
  plan_ = std::make_unique<bb::Plan>(task_);
  const bb::StepId use = *plan_->add_primitive_step(action("use"));
  const bb::StepId make_l = *plan_->add_primitive_step(action("make-l"));
  const bb::StepId make_both = *plan_->add_primitive_step(action("make-both"));
  ASSERT_TRUE(plan_->add_range(use, 0, bb::kEndStep, 0));
  ASSERT_TRUE(plan_->add_range(make_both, 1, bb::kEndStep, 1));
  ASSERT_TRUE(plan_->add_range(make_l, 0, use, 0));
  // make-both starts (execution orders every parallel step after it).
  ASSERT_TRUE(plan_->add_order(make_both, make_l));
  ASSERT_TRUE(plan_->add_order(make_both, use));
  ASSERT_TRUE(plan_->set_step_state(make_both, bb::StepState::kExecuting));
  Scheduler& scheduler = start();
  Budget budget;
  budget.cycles = 100;
  ASSERT_EQ(scheduler.run(budget), RunStatus::kSolved) << scheduler.status_message();
  std::string all;
  for (const std::string& d : decisions_) all += d + "\n";
  EXPECT_NE(all.find("unextended-range -> extend"), std::string::npos) << all;
  // Best-first weighs both children, and which one it goes on with is its
  // evaluation's business (it counts the redundant step the extension
  // leaves as one more flaw until it is excised); the paper's strategy
  // takes the extension first, and it succeeds.
  if (GetParam() != "ipem") return;
  EXPECT_NE(all.find("redundant-action -> excise"), std::string::npos) << all;
  const bb::Plan& plan = scheduler.plan();
  EXPECT_FALSE(plan.alive(make_l)) << plan.dump();
  ASSERT_EQ(plan.ranges_consumed_by(use).size(), 1u);
  EXPECT_EQ(plan.range(plan.ranges_consumed_by(use)[0]).producer, make_both);
}

INSTANTIATE_TEST_SUITE_P(BothStrategies, ExtensionChoices, ::testing::Values("ipem", "best-first"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param == "ipem" ? std::string("ipem")
                                                       : std::string("best_first");
                         });

}  // namespace
}  // namespace ipem::scheduler

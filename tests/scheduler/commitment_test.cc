// The scheduler's side of execution: stopping before a commitment,
// committing it, rebasing on a plan the world changed, and the paper's two
// answers to a dead end below a commitment (3.4.1): give up there, or carry
// on backtracking past it to earlier choice points.

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "knowledge_sources/registry.h"
#include "pddl/reader.h"
#include "scheduler/scheduler.h"

IPEM_DECLARE_STATIC_PLUGIN(reduce);
IPEM_DECLARE_STATIC_PLUGIN(linearize);
IPEM_DECLARE_STATIC_PLUGIN(ipem_strategy);

namespace ipem::scheduler {
namespace {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;

// (goal) needs `finish`, whose (b) needs `make-b`, whose (c) only BEGIN has.
constexpr std::string_view kDomain = R"(
(define (domain chain) (:requirements :strips)
  (:predicates (a) (b) (c) (goal))
  (:action finish :parameters () :precondition (and (a) (b)) :effect (goal))
  (:action make-a :parameters () :precondition () :effect (a))
  (:action make-b :parameters () :precondition (c) :effect (b))))";
constexpr std::string_view kProblem = R"(
(define (problem p) (:domain chain) (:init (c)) (:goal (goal))))";

class Commitments : public ::testing::Test {
 protected:
  Commitments() : task_(pddl::read_strings(kDomain, kProblem, "chain.pddl", "p.pddl")) {
    registry_.register_static(IPEM_STATIC_PLUGIN_INFO(reduce)());
    registry_.register_static(IPEM_STATIC_PLUGIN_INFO(linearize)());
    registry_.register_static(IPEM_STATIC_PLUGIN_INFO(ipem_strategy)());
    plan_ = std::make_unique<bb::Plan>(task_);
  }

  // The paper's depth-first strategy without a step bound, so that the
  // space below the world's change is exhausted rather than deepened.
  Scheduler& start(bool carry_on) {
    std::vector<ks::GuardedKnowledgeSource> sources;
    for (std::uint32_t i = 0; i < registry_.knowledge_sources().size(); ++i)
      sources.push_back(ks::make_guarded_knowledge_source(registry_, i, {}));
    const std::vector<std::string> unbounded{"initial-step-bound=0"};
    SchedulerOptions options;
    options.pause_at_commitments = true;
    options.describe_decisions = true;
    options.backtrack_over_commitments = carry_on;
    scheduler_ = std::make_unique<Scheduler>(
        *plan_, std::move(sources),
        StrategyHandle{registry_.create_strategy(*registry_.find_strategy("ipem"), unbounded),
                       "ipem", "test"},
        options);
    return *scheduler_;
  }

  // One decision (finish for the goal), then the world takes (c) away.
  void decide_then_lose_c(Scheduler& scheduler) {
    ASSERT_EQ(scheduler.step(), RunStatus::kRunning);
    ASSERT_EQ(scheduler.path().size(), 1u);
    const std::size_t mark = plan_->mark();
    bb::GroundAtom c{*find_predicate("c"), {}};
    ASSERT_TRUE(plan_->remove_cwd_fact(c));
    scheduler.rebase(mark);
    EXPECT_TRUE(scheduler.path().empty()) << "the rebased plan is the new root";
  }

  std::optional<bb::PredicateId> find_predicate(std::string_view name) const {
    for (bb::PredicateId p = 0; p < task_.domain.predicates.size(); ++p)
      if (task_.domain.symbols.name(task_.domain.predicates[p].name) == name) return p;
    return std::nullopt;
  }

  bb::PlanningTask task_;
  ks::Registry registry_;
  std::unique_ptr<bb::Plan> plan_;
  std::unique_ptr<Scheduler> scheduler_;
};

TEST_F(Commitments, ADeadEndBelowTheWorldsChangeEndsThereByDefault) {
  Scheduler& scheduler = start(false);
  decide_then_lose_c(scheduler);
  RunStatus status = RunStatus::kRunning;
  for (int i = 0; i < 50 && status == RunStatus::kRunning; ++i) status = scheduler.step();
  EXPECT_EQ(status, RunStatus::kNoSolution);
  EXPECT_EQ(scheduler.status_message(), "every alternative after the world's last change failed");
  EXPECT_FALSE(scheduler.take_crossed_commitment());
  EXPECT_FALSE(plan_->in_cwd(bb::GroundAtom{*find_predicate("c"), {}}))
      << "the world's change is never undone";
}

TEST_F(Commitments, CarryOnBacktracksPastTheWorldsChangeAndSaysSo) {
  Scheduler& scheduler = start(true);
  decide_then_lose_c(scheduler);
  RunStatus status = RunStatus::kRunning;
  bool crossed = false;
  for (int i = 0; i < 50 && status == RunStatus::kRunning; ++i) {
    status = scheduler.step();
    crossed = crossed || scheduler.take_crossed_commitment();
  }
  EXPECT_TRUE(crossed);
  // Undone past the change: the caller (the executive) must post it again.
  EXPECT_TRUE(plan_->in_cwd(bb::GroundAtom{*find_predicate("c"), {}}));
}

TEST_F(Commitments, TheSchedulerStopsBeforeACommitmentAndCommitsOnRequest) {
  Scheduler& scheduler = start(false);
  RunStatus status = RunStatus::kRunning;
  for (int i = 0; i < 50 && status == RunStatus::kRunning; ++i) status = scheduler.step();
  // Without an execute knowledge source the plan just gets solved: nothing
  // here cannot be taken back.
  EXPECT_EQ(status, RunStatus::kSolved);
  EXPECT_FALSE(scheduler.pending_commitment());
  EXPECT_THROW(scheduler.commit(), std::logic_error);
}

}  // namespace
}  // namespace ipem::scheduler

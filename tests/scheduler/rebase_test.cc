// Scheduler::rebase under best-first search: a world change that breaks
// nothing keeps the search tree (moved under the root, so every open plan
// sees it) and a pending commitment; one that breaks something drops the
// other open plans. And Strategy::new_root is told of every new root.

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "knowledge_sources/registry.h"
#include "pddl/reader.h"
#include "scheduler/scheduler.h"

IPEM_DECLARE_STATIC_PLUGIN(reduce);
IPEM_DECLARE_STATIC_PLUGIN(linearize);
IPEM_DECLARE_STATIC_PLUGIN(execute);
IPEM_DECLARE_STATIC_PLUGIN(best_first);

namespace ipem::scheduler {
namespace {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;

// (goal) needs `finish`, whose (b) needs `make-b`, whose (c) only BEGIN
// has; (noise) is a fact nothing needs.
constexpr std::string_view kDomain = R"(
(define (domain chain) (:requirements :strips)
  (:predicates (a) (b) (c) (goal) (noise))
  (:action finish :parameters () :precondition (and (a) (b)) :effect (goal))
  (:action make-a :parameters () :precondition () :effect (a))
  (:action make-b :parameters () :precondition (c) :effect (b))))";
constexpr std::string_view kProblem = R"(
(define (problem p) (:domain chain) (:init (c)) (:goal (goal))))";

// The default strategy, recording what new_root is told.
class RecordingStrategy final : public ks::Strategy {
 public:
  explicit RecordingStrategy(std::shared_ptr<ks::Strategy> inner) : inner_(std::move(inner)) {}
  ks::SearchSettings search_settings() const override { return inner_->search_settings(); }
  void begin_run(std::optional<std::chrono::steady_clock::time_point> d) const override {
    inner_->begin_run(d);
  }
  void new_root(const bb::Plan& plan, ks::RootChange change) const override {
    changes.push_back(change);
    inner_->new_root(plan, change);
  }
  bool ready(const bb::Plan& plan, const ks::AgendaEntry& task) const override {
    return inner_->ready(plan, task);
  }
  bool prefer(const bb::Plan& plan, const ks::AgendaEntry& a,
              const ks::AgendaEntry& b) const override {
    return inner_->prefer(plan, a, b);
  }
  void order_fixes(const bb::Plan& plan, const ks::AgendaEntry& task,
                   std::vector<ks::Fix>& fixes) const override {
    inner_->order_fixes(plan, task, fixes);
  }
  double evaluate(const bb::Plan& plan,
                  std::span<const ks::AgendaEntry* const> agenda) const override {
    return inner_->evaluate(plan, agenda);
  }
  mutable std::vector<ks::RootChange> changes;

 private:
  std::shared_ptr<ks::Strategy> inner_;
};

class Rebase : public ::testing::Test {
 protected:
  Rebase() : task_(pddl::read_strings(kDomain, kProblem, "chain.pddl", "p.pddl")) {
    for (const ks::PluginInfo& info :
         {IPEM_STATIC_PLUGIN_INFO(reduce)(), IPEM_STATIC_PLUGIN_INFO(linearize)(),
          IPEM_STATIC_PLUGIN_INFO(execute)(), IPEM_STATIC_PLUGIN_INFO(best_first)()})
      registry_.register_static(info);
    plan_ = std::make_unique<bb::Plan>(task_);
  }

  Scheduler& start() {
    std::vector<ks::GuardedKnowledgeSource> sources;
    for (std::uint32_t i = 0; i < registry_.knowledge_sources().size(); ++i)
      sources.push_back(ks::make_guarded_knowledge_source(registry_, i, {}));
    SchedulerOptions options;
    options.pause_at_commitments = true;
    strategy_ = std::make_shared<RecordingStrategy>(
        registry_.create_strategy(*registry_.find_strategy("best-first"), {}));
    scheduler_ = std::make_unique<Scheduler>(
        *plan_, std::move(sources), StrategyHandle{strategy_, "best-first", "test"}, options);
    return *scheduler_;
  }

  bb::GroundAtom atom(std::string_view name) const {
    for (bb::PredicateId p = 0; p < task_.domain.predicates.size(); ++p)
      if (task_.domain.symbols.name(task_.domain.predicates[p].name) == name) return {p, {}};
    throw std::invalid_argument("no predicate");
  }

  // The steps and ranges of the plan, without the CWD the world changes.
  std::string structure() const {
    const std::string dump = plan_->dump();
    const std::size_t steps = dump.find("steps\n"), cwd = dump.find("cwd\n");
    return dump.substr(steps, cwd - steps);
  }

  RunStatus run_to_commitment(Scheduler& scheduler) {
    RunStatus status = RunStatus::kRunning;
    for (int i = 0; i < 100 && status == RunStatus::kRunning; ++i) status = scheduler.step();
    return status;
  }

  bb::PlanningTask task_;
  ks::Registry registry_;
  std::unique_ptr<bb::Plan> plan_;
  std::shared_ptr<RecordingStrategy> strategy_;
  std::unique_ptr<Scheduler> scheduler_;
};

TEST_F(Rebase, TheStrategyHearsOfEveryNewRoot) {
  Scheduler& scheduler = start();
  EXPECT_EQ(strategy_->changes, std::vector<ks::RootChange>{ks::RootChange::kStart});
  ASSERT_EQ(run_to_commitment(scheduler), RunStatus::kCommitment);
  ASSERT_EQ(scheduler.commit(), RunStatus::kRunning);
  EXPECT_EQ(strategy_->changes.back(), ks::RootChange::kCommitment);
  const std::size_t mark = plan_->mark();
  ASSERT_TRUE(plan_->remove_cwd_fact(atom("c")));
  scheduler.rebase(mark);
  EXPECT_EQ(strategy_->changes.back(), ks::RootChange::kWorldChange);
}

TEST_F(Rebase, AChangeThatBreaksNothingKeepsTheTreeAndThePendingCommitment) {
  Scheduler& scheduler = start();
  ASSERT_EQ(run_to_commitment(scheduler), RunStatus::kCommitment);
  const PendingCommitment pending = *scheduler.pending_commitment();
  const std::string before = structure();
  const std::uint64_t cycles = scheduler.statistics().cycles;

  const std::size_t mark = plan_->mark();
  ASSERT_TRUE(plan_->add_cwd_fact(atom("noise")));
  scheduler.rebase(mark);
  EXPECT_TRUE(scheduler.last_rebase_kept_tree());
  EXPECT_EQ(scheduler.status(), RunStatus::kCommitment);
  ASSERT_TRUE(scheduler.pending_commitment());
  EXPECT_EQ(scheduler.pending_commitment()->flaw, pending.flaw);
  EXPECT_EQ(structure(), before) << "the plan is unchanged";
  EXPECT_TRUE(plan_->in_cwd(atom("noise")));
  EXPECT_EQ(scheduler.step(), RunStatus::kCommitment) << "no search";
  EXPECT_EQ(scheduler.statistics().cycles, cycles);
  // The change now lies under the root: undoing the whole path keeps it.
  EXPECT_FALSE(scheduler.path().empty());
  ASSERT_EQ(scheduler.commit(), RunStatus::kRunning);
  EXPECT_TRUE(plan_->in_cwd(atom("noise")));
}

TEST_F(Rebase, AChangeThatBreaksARangeDropsTheTree) {
  Scheduler& scheduler = start();
  ASSERT_EQ(run_to_commitment(scheduler), RunStatus::kCommitment);
  const std::size_t mark = plan_->mark();
  ASSERT_TRUE(plan_->remove_cwd_fact(atom("c")));  // make-b relies on it
  scheduler.rebase(mark);
  EXPECT_FALSE(scheduler.last_rebase_kept_tree());
  EXPECT_EQ(scheduler.status(), RunStatus::kRunning);
  EXPECT_FALSE(scheduler.pending_commitment());
  EXPECT_TRUE(scheduler.path().empty()) << "the changed plan is the new root";
}

TEST_F(Rebase, AHarmlessChangeDuringTheSearchIsSeenByEveryOpenPlan) {
  Scheduler& scheduler = start();
  ASSERT_EQ(scheduler.step(), RunStatus::kRunning);
  ASSERT_EQ(scheduler.step(), RunStatus::kRunning);
  const std::size_t mark = plan_->mark();
  ASSERT_TRUE(plan_->add_cwd_fact(atom("noise")));
  scheduler.rebase(mark);
  EXPECT_TRUE(scheduler.last_rebase_kept_tree());
  // Whichever plans the search moves through on its way, the fact stays.
  RunStatus status = RunStatus::kRunning;
  for (int i = 0; i < 100 && status == RunStatus::kRunning; ++i) {
    status = scheduler.step();
    EXPECT_TRUE(plan_->in_cwd(atom("noise")));
  }
  EXPECT_EQ(status, RunStatus::kCommitment);
}

}  // namespace
}  // namespace ipem::scheduler

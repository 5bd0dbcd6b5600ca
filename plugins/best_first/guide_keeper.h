#pragma once
// The best-first strategy's guide over a run: which sequence the plans it
// rates should follow, kept across the changes of the plan's root.
//
//   - From scratch (no step to keep yet), and whenever the CWD has changed
//     with no root change to say from which plan (a fresh start), the guide
//     is searched in the state space: greedy h_FF search for PDDL
//     (SearchSpace), progression for HDDL (guides::htn_search).
//   - After a commitment or a change of the world (Strategy::new_root), a
//     PDDL guide is adapted from the root plan itself (plan_adaptation.h):
//     the steps still to come, executing ones first, replayed from the new
//     CWD and mended by a bridge where the world broke them, or replanned
//     when no bridge is found. After a commitment that changed nothing in
//     the world this is a replay of the same steps in their new order (an
//     execution orders the steps parallel to it after it).
// The task's ground search space is built once and kept (extended when the
// world reaches atoms it has not seen), so repairs and fresh starts reuse
// it.
//
// Single-threaded, like the strategy calls that use it.

#include <chrono>
#include <cstddef>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "blackboard/plan.h"
#include "knowledge_sources/strategy.h"
#include "plugins/best_first/plan_adaptation.h"
#include "plugins/best_first/plan_guide.h"
#include "plugins/guides/forward_search.h"
#include "plugins/guides/search_space.h"

namespace ipem::plugins::best_first {

class GuideKeeper {
 public:
  GuideKeeper(guides::ForwardSearchLimits limits, AdaptationLimits adaptation)
      : limits_(limits), adaptation_(adaptation) {}

  void set_deadline(std::optional<std::chrono::steady_clock::time_point> deadline) {
    limits_.deadline = deadline;
    adaptation_.replan.deadline = deadline;
  }

  // The guide for `plan`'s CWD: the one kept since the last root change, or
  // one searched now when the CWD is not the one it was made for; nullptr
  // when none was found.
  const PlanGuide* guide(const blackboard::Plan& plan);

  // The search goes on from `plan` (Strategy::new_root).
  void new_root(const blackboard::Plan& plan, knowledge_sources::RootChange change);

  // What the last adaptation did, for tests and logs.
  struct Statistics {
    std::size_t searched = 0;   // guides searched in the state space
    std::size_t adapted = 0;    // guides adapted from the plan
    std::size_t bridged = 0;    // of those, mended by a bridge
    std::size_t replanned = 0;  // of those, planned again after a failed bridge
  };
  const Statistics& statistics() const { return statistics_; }

 private:
  struct Key {
    const blackboard::PlanningTask* task = nullptr;
    std::size_t cwd_slots = 0;
    std::uint64_t world_epoch = 0;
    friend bool operator==(const Key&, const Key&) = default;
  };
  static Key key_of(const blackboard::Plan& plan);
  // The task's search space, covering the plan's CWD; nullptr when the
  // task has no ground goals to search for (an HTN problem, a goal argument
  // left open) or a goal is unreachable.
  guides::SearchSpace* space_for(const blackboard::Plan& plan);
  std::optional<PlanGuide> search(const blackboard::Plan& plan);
  // The plan's steps still to come and their states: what an adaptation
  // depends on besides the CWD (orders and bindings follow from them).
  using StepsToCome = std::vector<std::pair<blackboard::StepId, blackboard::StepState>>;
  static StepsToCome steps_to_come(const blackboard::Plan& plan);
  std::optional<PlanGuide> adapt(const blackboard::Plan& plan);
  void adapt_now(const blackboard::Plan& plan, bool world_changed);

  guides::ForwardSearchLimits limits_;
  AdaptationLimits adaptation_;
  std::optional<Key> key_;
  std::optional<PlanGuide> guide_;
  StepsToCome adapted_for_;  // steps_to_come of the plan guide_ was adapted from
  std::unique_ptr<guides::SearchSpace> space_;
  const blackboard::PlanningTask* space_task_ = nullptr;
  bool space_failed_ = false;  // no space for space_task_ (see space_for)
  Statistics statistics_;
};

}  // namespace ipem::plugins::best_first

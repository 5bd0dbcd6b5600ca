#pragma once
// Plans of a given size for the detection benchmarks (detection_bench.cc),
// as a planner leaves them near the end: the causal structure of a random
// but valid sequence of moves in the paper's blocks world with indexed
// places (examples/domains/blocks), every precondition supported by a
// range from its last achiever, every threat resolved by an order that
// agrees with the sequence, and nothing more ordered, so towers that do not
// interact stay in parallel. Then a few ranges and threat orders are taken
// away again, leaving open preconditions and unresolved conflicts: the
// flaws whose fixes are the typical one-fix changes timed.

#include <cstddef>
#include <memory>
#include <vector>

#include "blackboard/plan.h"
#include "knowledge_sources/guard.h"
#include "knowledge_sources/registry.h"

namespace ipem::bench {

struct DetectionPlan {
  std::unique_ptr<blackboard::PlanningTask> task;  // the plan points into it
  std::unique_ptr<blackboard::Plan> plan;
  knowledge_sources::Registry registry;                            // the built-in plugins
  std::vector<knowledge_sources::GuardedKnowledgeSource> sources;  // all of them, defaults
  std::vector<const knowledge_sources::GuardedKnowledgeSource*> list;
  // The first fix of each flaw of reduce and linearize on the plan: the
  // changes the incremental benchmark applies and undoes in turn.
  struct Change {
    std::uint32_t source = 0;  // index into `sources`
    knowledge_sources::Flaw flaw;
    knowledge_sources::Fix fix;
  };
  std::vector<Change> changes;
};

// About `steps` steps; deterministic for a given `seed`.
std::unique_ptr<DetectionPlan> make_detection_plan(std::size_t steps, unsigned seed = 1);

}  // namespace ipem::bench

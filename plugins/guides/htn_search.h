#pragma once
// A progression HTN planner the best-first strategy uses as a guide on
// hierarchical problems, as forward_search.h is on PDDL ones: search over
// (state, task network) pairs from the CWD and the problem's initial task
// network (after the progression search of SHOP2 and pandaPI: Nau et al.
// 2003, Höller et al. 2018/2020). A search node's network is progressed by
// taking one of its tasks that no other task must precede: a primitive one
// is applied to the state (its preconditions must hold), a compound one is
// replaced by the subtasks of one of its methods, which inherit its
// orderings. A method with a precondition (prepare_hierarchical_task made
// its `__method_precondition_<method>` action) puts that action, bound to
// the method's parameters, before all of the method's subtasks, as the
// plan space does (plugins/expand). The search succeeds when the network is
// empty and the goals (if the problem has any) hold.
//
// Grounding: decomposition binds a method's parameters to the task's
// arguments, and its other parameters to objects of their types, pruning
// bindings that break the method's equality constraints, whose static
// preconditions (of the method or of its primitive subtasks, over
// predicates no action changes) are false, or whose compound subtasks can
// never be decomposed into primitive steps.
//
// Single-threaded; reads only the task and its arguments. Deterministic: the
// same inputs give the same decomposition.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "blackboard/schema.h"
#include "plugins/guides/forward_search.h"

namespace ipem::plugins::guides {

inline constexpr std::uint32_t kNoNode = std::numeric_limits<std::uint32_t>::max();

// One task of the decomposition found.
struct DecompositionNode {
  bool primitive = true;
  // ActionId (primitive, synthetic method-precondition actions included) or
  // CompoundTaskId.
  std::uint32_t index = 0;
  std::vector<blackboard::ObjectId> args;  // one object per parameter of the action or task
  // Compound nodes: the method, one object per method parameter, the nodes
  // of the method's subtasks in the order the method lists them, and the
  // node of its precondition action (kNoNode when it has none).
  blackboard::MethodId method = 0;
  std::vector<blackboard::ObjectId> method_binding;
  std::vector<std::uint32_t> children;
  std::uint32_t precondition = kNoNode;
  // Primitive nodes: the position in the sequence of primitive steps.
  std::uint32_t position = 0;
};

struct HtnSearchResult {
  ForwardSearchResult::Outcome outcome = ForwardSearchResult::Outcome::kLimit;
  std::vector<DecompositionNode> nodes;
  // The node of each subtask of the problem's initial network, in the order
  // Problem::htn lists them.
  std::vector<std::uint32_t> roots;
  // The primitive nodes in the order they were applied: applicable in turn
  // from the start state, the goals hold after the last.
  std::vector<std::uint32_t> sequence;
  std::size_t expansions = 0;
};

// Searches from `state` (closed world: atoms not listed are false) for a
// decomposition of the problem's initial task network. The initial
// network's own parameters (Problem::htn.parameters) are bound like a
// method's free parameters.
HtnSearchResult htn_search(const blackboard::PlanningTask& task,
                           std::span<const blackboard::GroundAtom> state,
                           std::span<const GroundGoal> goals,
                           const ForwardSearchLimits& limits = {});

}  // namespace ipem::plugins::guides

#pragma once
// The decomposition of a hierarchical SolutionPlan as a checked tree: every
// id defined once, every root and child defined, every task with at most one
// parent, no cycles, every step and task below a root. Each node knows the
// positions of the primitive steps below it, which the ordering and method
// precondition checks of hierarchy_check.h work with.

#include <cstddef>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "blackboard/schema.h"
#include "solution/solution_plan.h"

namespace ipem::solution {

inline constexpr std::size_t kNoTreeNode = std::numeric_limits<std::size_t>::max();

// A primitive step or a decomposed task of the tree.
struct TreeNode {
  TaskId id = 0;
  bool primitive = false;
  std::size_t index = 0;  // into plan.steps (its execution position) or plan.decompositions
  std::vector<std::size_t> children;  // node indices, in the order the plan lists them
  std::size_t parent = kNoTreeNode;
  // The execution positions (0-based) of the first and last step below.
  bool has_steps = false;
  std::size_t first_step = 0;
  std::size_t last_step = 0;
};

struct DecompositionTree {
  // Node i < plan.steps.size() is step i; decompositions follow in order.
  std::vector<TreeNode> nodes;
  std::vector<std::size_t> roots;
  // The decomposition nodes depth-first from the roots, parents first.
  std::vector<std::size_t> preorder;
};

// The tree, or the first structural violation in words.
std::variant<DecompositionTree, std::string> build_decomposition_tree(
    const blackboard::PlanningTask& task, const SolutionPlan& plan);

// `step 3 (drive truck1 depot market) [id 2]` or `task 8 (deliver crate harbour)`.
std::string describe_node(const blackboard::PlanningTask& task, const SolutionPlan& plan,
                          const TreeNode& node);

}  // namespace ipem::solution

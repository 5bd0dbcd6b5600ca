#include "solution/decomposition_tree.h"

#include <unordered_map>

#include "solution/validation_text.h"

namespace ipem::solution {

namespace bb = ipem::blackboard;

namespace {

using Violation = std::optional<std::string>;

// A decomposition that names no task or method, or arguments that do not
// fit its task: what a hand-built plan could get wrong.
Violation check_shape(const bb::PlanningTask& task, const Decomposition& d) {
  const bb::Domain& domain = task.domain;
  const std::string label = "task " + std::to_string(d.id);
  if (d.task >= domain.tasks.size())
    return label + " names no compound task of the domain (task id " + std::to_string(d.task) + ")";
  if (d.method >= domain.methods.size())
    return label + " names no method of the domain (method id " + std::to_string(d.method) + ")";
  const bb::CompoundTask& compound = domain.tasks[d.task];
  const std::string full = label + " " + task_text(task, d);
  if (d.args.size() != compound.parameters.size())
    return full + ": task " + domain.name_of(compound) + " takes " +
           std::to_string(compound.parameters.size()) + " arguments, found " +
           std::to_string(d.args.size());
  const SchemaText text(task, compound.parameters);
  for (std::uint32_t i = 0; i < d.args.size(); ++i) {
    if (d.args[i] >= task.problem.objects.size())
      return full + ": argument " + std::to_string(i + 1) + " is not an object of the problem";
    if (!domain.fits(task.problem.objects[d.args[i]].types, compound.parameters[i].type))
      return full + ": argument " + object_name(task, d.args[i]) + " does not fit " +
             text.parameter(i) + " of task " + domain.name_of(compound);
  }
  return std::nullopt;
}

// Builds the tree in passes, each refusing what the next one relies on.
class TreeBuilder {
 public:
  TreeBuilder(const bb::PlanningTask& task, const SolutionPlan& plan) : task_(task), plan_(plan) {}

  std::variant<DecompositionTree, std::string> build() {
    for (const Decomposition& d : plan_.decompositions)
      if (Violation shape = check_shape(task_, d)) return *shape;
    if (Violation v = number_nodes()) return *v;
    if (Violation v = link()) return *v;
    if (Violation v = check_reachable()) return *v;
    compute_steps();
    return std::move(tree_);
  }

 private:
  std::string describe(std::size_t node) const {
    return describe_node(task_, plan_, tree_.nodes[node]);
  }

  Violation number_nodes() {
    for (std::size_t i = 0; i < plan_.steps.size(); ++i)
      tree_.nodes.push_back({plan_.steps[i].id, true, i, {}, kNoTreeNode, true, i, i});
    for (std::size_t i = 0; i < plan_.decompositions.size(); ++i)
      tree_.nodes.push_back({plan_.decompositions[i].id, false, i, {}, kNoTreeNode, false, 0, 0});
    for (std::size_t n = 0; n < tree_.nodes.size(); ++n) {
      const auto [it, fresh] = node_of_.emplace(tree_.nodes[n].id, n);
      if (!fresh)
        return "id " + std::to_string(tree_.nodes[n].id) + " is used by both " +
               describe(it->second) + " and " + describe(n);
    }
    return std::nullopt;
  }

  // Parent links; a second parent (or a root with a parent) is refused.
  Violation link() {
    std::vector<bool> is_root(tree_.nodes.size(), false);
    for (TaskId root : plan_.roots) {
      const auto it = node_of_.find(root);
      if (it == node_of_.end())
        return "root " + std::to_string(root) + " is not a task of the plan";
      if (is_root[it->second]) return describe(it->second) + " is listed twice among the roots";
      is_root[it->second] = true;
      tree_.roots.push_back(it->second);
    }
    for (std::size_t i = 0; i < plan_.decompositions.size(); ++i) {
      const std::size_t parent = plan_.steps.size() + i;
      for (TaskId child : plan_.decompositions[i].children) {
        const auto it = node_of_.find(child);
        if (it == node_of_.end())
          return describe(parent) + " has child " + std::to_string(child) +
                 ", which is not a task of the plan";
        TreeNode& node = tree_.nodes[it->second];
        if (node.parent == parent)
          return describe(parent) + " lists " + describe(it->second) + " twice";
        if (node.parent != kNoTreeNode)
          return describe(it->second) + " is a child of both " + describe(node.parent) + " and " +
                 describe(parent);
        if (is_root[it->second])
          return describe(it->second) + " is a root and also a child of " + describe(parent);
        node.parent = parent;
        tree_.nodes[parent].children.push_back(it->second);
      }
    }
    return std::nullopt;
  }

  // With at most one parent each, a node that no root reaches either sits
  // on a cycle of parents or hangs below one, or is simply unused.
  Violation check_reachable() {
    std::vector<bool> reached(tree_.nodes.size(), false);
    std::vector<std::size_t> stack(tree_.roots.rbegin(), tree_.roots.rend());
    while (!stack.empty()) {
      const std::size_t n = stack.back();
      stack.pop_back();
      reached[n] = true;
      if (!tree_.nodes[n].primitive) tree_.preorder.push_back(n);
      const std::vector<std::size_t>& children = tree_.nodes[n].children;
      stack.insert(stack.end(), children.rbegin(), children.rend());
    }
    for (std::size_t n = 0; n < tree_.nodes.size(); ++n) {
      if (reached[n]) continue;
      std::vector<bool> seen(tree_.nodes.size(), false);
      for (std::size_t up = n; up != kNoTreeNode; up = tree_.nodes[up].parent) {
        if (seen[up]) return "decomposition cycle: " + describe(up) + " is below itself";
        seen[up] = true;
      }
      if (tree_.nodes[n].primitive) return describe(n) + " belongs to no task of the decomposition";
      return describe(n) + " is not below any root task";
    }
    return std::nullopt;
  }

  // Children come after their parents in preorder, so a reverse sweep
  // sees every child before its parent.
  void compute_steps() {
    for (auto it = tree_.preorder.rbegin(); it != tree_.preorder.rend(); ++it) {
      TreeNode& node = tree_.nodes[*it];
      for (std::size_t c : node.children) {
        const TreeNode& child = tree_.nodes[c];
        if (!child.has_steps) continue;
        node.first_step =
            node.has_steps ? std::min(node.first_step, child.first_step) : child.first_step;
        node.last_step =
            node.has_steps ? std::max(node.last_step, child.last_step) : child.last_step;
        node.has_steps = true;
      }
    }
  }

  const bb::PlanningTask& task_;
  const SolutionPlan& plan_;
  DecompositionTree tree_;
  std::unordered_map<TaskId, std::size_t> node_of_;
};

}  // namespace

std::variant<DecompositionTree, std::string> build_decomposition_tree(const bb::PlanningTask& task,
                                                                      const SolutionPlan& plan) {
  return TreeBuilder(task, plan).build();
}

std::string describe_node(const bb::PlanningTask& task, const SolutionPlan& plan,
                          const TreeNode& node) {
  if (node.primitive)
    return "step " + std::to_string(node.index + 1) + " " +
           step_text(task, plan.steps[node.index]) + " [id " + std::to_string(node.id) + "]";
  return "task " + std::to_string(node.id) + " " + task_text(task, plan.decompositions[node.index]);
}

}  // namespace ipem::solution

#include "solution/hierarchy_check.h"

#include <algorithm>
#include <set>
#include <unordered_map>

#include "solution/network_matcher.h"

namespace ipem::solution {

namespace bb = ipem::blackboard;

namespace {

// Runs the matchers over the tree and answers their questions about tasks
// without steps, remembering every (task, state) it has decided.
class HierarchyChecker {
 public:
  HierarchyChecker(const bb::PlanningTask& task, const SolutionPlan& plan,
                   const DecompositionTree& tree, const StateTimeline& states,
                   std::vector<std::string>* warnings)
      : task_(task),
        plan_(plan),
        tree_(tree),
        states_(states),
        context_{
            task,
            plan,
            tree,
            states,
            [this](std::size_t node, std::size_t state) { return fits_at(node, state); },
            [this](std::size_t node, std::size_t state) { return why_not_at(node, state); },
            [this](std::size_t node, std::size_t state) { return next_candidate(node, state); }},
        warnings_(warnings) {
    const bb::Domain& domain = task.domain;
    roots_spec_ = {"the initial task network", &task.problem.htn.parameters, nullptr, nullptr,
                   &task.problem.htn};
    for (const bb::Method& method : domain.methods)
      method_specs_.push_back({"method " + domain.name_of(method), &method.parameters, &method.task,
                               &method.precondition, &method.network});
  }

  std::optional<std::string> check() {
    if (auto reason = check_roots(std::nullopt)) return reason;
    for (std::size_t node : tree_.preorder)
      if (auto reason = check_node(node, std::nullopt)) return reason;
    const std::size_t end = plan_.steps.size();
    if (auto reason = check_roots(StateWindow{0, end, ""})) return reason;
    for (std::size_t node : tree_.preorder) {
      const TreeNode& n = tree_.nodes[node];
      if (!n.has_steps) continue;  // placed by its parent's check
      const StateWindow window{n.first_step, n.last_step + 1,
                               "before step " + std::to_string(n.first_step + 1)};
      if (auto reason = check_node(node, window)) return reason;
    }
    return std::nullopt;
  }

 private:
  // What the matcher is asked for the roots (node kNoTreeNode) or a node.
  struct Question {
    const NetworkSpec* spec;
    bb::CompoundTaskId task;
    std::span<const bb::ObjectId> args;
    std::span<const std::size_t> children;
  };

  Question question(std::size_t node) const {
    if (node == kNoTreeNode) return {&roots_spec_, 0, {}, tree_.roots};
    const Decomposition& d = plan_.decompositions[tree_.nodes[node].index];
    return {&method_specs_[d.method], d.task, d.args, tree_.nodes[node].children};
  }

  // Nullopt when the node's (or the roots') network matches in `window`,
  // else the reason (without naming the node). The written order is tried
  // first; a match only in another order is valid here but noted for the
  // IPC 2020 verifier, which takes the order as written.
  std::optional<std::string> match_checked(std::size_t node, std::optional<StateWindow> window) {
    const Question q = question(node);
    NetworkMatcher as_written(context_, *q.spec, q.task, q.args, q.children, window,
                              Listing::kAsWritten);
    if (as_written.match()) return std::nullopt;
    NetworkMatcher any_order(context_, *q.spec, q.task, q.args, q.children, std::move(window));
    if (!any_order.match()) return any_order.failure();
    if (warnings_ != nullptr && listing_noted_.insert(node).second) {
      const std::string what = node == kNoTreeNode
                                   ? "the root line lists the initial tasks in an order that "
                                   : describe_node(task_, plan_, tree_.nodes[node]) +
                                         ": its method line lists the children in an order that ";
      warnings_->push_back(what + q.spec->name +
                           " does not allow, which the IPC 2020 verifier rejects (" +
                           as_written.failure() + ")");
    }
    return std::nullopt;
  }

  std::optional<std::string> check_roots(std::optional<StateWindow> window) {
    return match_checked(kNoTreeNode, std::move(window));
  }

  // For placing a node without steps: any order will do here.
  std::optional<std::string> match_node(std::size_t node, std::optional<StateWindow> window) const {
    const Question q = question(node);
    NetworkMatcher matcher(context_, *q.spec, q.task, q.args, q.children, std::move(window));
    if (matcher.match()) return std::nullopt;
    return matcher.failure();
  }

  std::optional<std::string> check_node(std::size_t node, std::optional<StateWindow> window) {
    if (auto reason = match_checked(node, std::move(window)))
      return describe_node(task_, plan_, tree_.nodes[node]) + ": " + *reason;
    return std::nullopt;
  }

  static StateWindow point(std::size_t state) { return {state, state, "in " + state_name(state)}; }

  bool fits_at(std::size_t node, std::size_t state) {
    const std::size_t key = node * (plan_.steps.size() + 1) + state;
    if (const auto it = fits_.find(key); it != fits_.end()) return it->second;
    const bool fits = !match_node(node, point(state));
    fits_.emplace(key, fits);
    return fits;
  }

  std::string why_not_at(std::size_t node, std::size_t state) const {
    return match_node(node, point(state)).value_or("it fits");
  }

  // What the preconditions below a node without steps read: atoms where the
  // task's arguments fix a literal, whole predicates where they do not.
  struct ReadSet {
    std::vector<bb::GroundAtom> atoms;
    std::vector<bb::PredicateId> predicates;
  };

  const ReadSet& read_set(std::size_t node) {
    if (const auto it = read_sets_.find(node); it != read_sets_.end()) return it->second;
    ReadSet reads;
    std::vector<std::size_t> stack{node};
    while (!stack.empty()) {
      const TreeNode& n = tree_.nodes[stack.back()];
      stack.pop_back();
      if (n.primitive) continue;
      stack.insert(stack.end(), n.children.begin(), n.children.end());
      const Decomposition& d = plan_.decompositions[n.index];
      const bb::Method& method = task_.domain.methods[d.method];
      Binding binding(method.parameters.size());
      for (std::size_t i = 0; i < method.task.args.size() && i < d.args.size(); ++i)
        if (method.task.args[i].is_parameter()) binding[method.task.args[i].index] = d.args[i];
      for (const bb::Literal& literal : method.precondition.literals) {
        if (std::optional<bb::GroundAtom> atom = ground_atom(literal.atom, binding))
          reads.atoms.push_back(std::move(*atom));
        else
          reads.predicates.push_back(literal.atom.predicate);
      }
    }
    return read_sets_.emplace(node, std::move(reads)).first->second;
  }

  std::size_t next_candidate(std::size_t node, std::size_t state) {
    const ReadSet& reads = read_set(node);
    std::size_t next = StateTimeline::kNever;
    for (const bb::GroundAtom& atom : reads.atoms)
      next = std::min(next, states_.next_change(atom, state));
    for (bb::PredicateId predicate : reads.predicates)
      next = std::min(next, states_.next_change(predicate, state));
    return next;
  }

  const bb::PlanningTask& task_;
  const SolutionPlan& plan_;
  const DecompositionTree& tree_;
  const StateTimeline& states_;
  MatchContext context_;
  NetworkSpec roots_spec_;
  std::vector<NetworkSpec> method_specs_;
  std::unordered_map<std::size_t, bool> fits_;
  std::unordered_map<std::size_t, ReadSet> read_sets_;
  std::vector<std::string>* warnings_;
  std::set<std::size_t> listing_noted_;  // nodes (kNoTreeNode: the roots) already warned of
};

}  // namespace

std::optional<std::string> check_hierarchy(const bb::PlanningTask& task, const SolutionPlan& plan,
                                           const DecompositionTree& tree,
                                           const StateTimeline& states,
                                           std::vector<std::string>* warnings) {
  return HierarchyChecker(task, plan, tree, states, warnings).check();
}

}  // namespace ipem::solution

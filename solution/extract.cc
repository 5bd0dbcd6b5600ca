#include "solution/extract.h"

#include <algorithm>
#include <optional>
#include <span>
#include <unordered_map>

#include "solution/grounding.h"
#include "solution/linearization.h"
#include "solution/network_order.h"
#include "solution/synthetic_actions.h"

namespace ipem::solution {

namespace bb = ipem::blackboard;

namespace {

std::string step_label(const bb::Plan& plan, bb::StepId step) {
  return "s" + std::to_string(step) + " " + plan.step_name(step);
}

// One extraction: collects the steps and the tree, grounds, numbers.
class Extractor {
 public:
  explicit Extractor(const bb::Plan& plan) : plan_(plan) {}

  SolutionPlan extract() {
    for (bb::StepId step : plan_.live_steps())
      if (plan_.kind(step) == bb::StepKind::kCompound)
        throw ExtractionError("step " + step_label(plan_, step) +
                              " is a compound task that was never expanded");
    const bool hierarchical = plan_.problem().has_htn;
    primitives_ = execution_order(plan_);
    for (std::size_t i = 0; i < primitives_.size(); ++i) position_.emplace(primitives_[i], i);
    if (hierarchical) {
      roots_ = listed(plan_.network_steps(), plan_.problem().htn);
      for (bb::StepId root : roots_) collect_tree(root);
    }

    // Synthetic steps are grounded too, though never printed: their
    // arguments are the method parameters, and a grounding that fits the
    // whole plan keeps every class deterministic.
    std::vector<bb::VarId> nodes;
    for (bb::StepId step : plan_.live_steps())
      if (plan_.kind(step) == bb::StepKind::kPrimitive)
        nodes.insert(nodes.end(), plan_.args(step).begin(), plan_.args(step).end());
    for (bb::StepId step : compounds_)
      nodes.insert(nodes.end(), plan_.args(step).begin(), plan_.args(step).end());
    nodes.insert(nodes.end(), plan_.network_variables().begin(), plan_.network_variables().end());
    values_ = ground_classes(plan_, nodes);

    SolutionPlan solution;
    solution.hierarchical = hierarchical;
    for (std::size_t i = 0; i < primitives_.size(); ++i) {
      id_of_.emplace(primitives_[i], static_cast<TaskId>(i));
      solution.steps.push_back(
          {static_cast<TaskId>(i), plan_.schema(primitives_[i]), ground(primitives_[i])});
    }
    for (std::size_t i = 0; i < compounds_.size(); ++i)
      id_of_.emplace(compounds_[i], static_cast<TaskId>(primitives_.size() + i));
    if (!hierarchical) return solution;
    for (bb::StepId root : roots_) solution.roots.push_back(id_of_.at(root));
    for (bb::StepId step : compounds_) {
      Decomposition d;
      d.id = id_of_.at(step);
      d.task = plan_.schema(step);
      d.args = ground(step);
      d.method = *plan_.expansion_method(step);
      for (bb::StepId child : children_.at(step))
        if (!synthetic(child)) d.children.push_back(id_of_.at(child));
      solution.decompositions.push_back(std::move(d));
    }
    return solution;
  }

 private:
  // The first step below `step` in execution order; nullopt when there is
  // none (a method without subtasks, or only such below).
  std::optional<std::size_t> first_step(bb::StepId step) {
    if (const auto it = first_step_.find(step); it != first_step_.end()) return it->second;
    std::optional<std::size_t> first;
    if (plan_.kind(step) == bb::StepKind::kPrimitive) {
      if (const auto it = position_.find(step); it != position_.end()) first = it->second;
    } else if (plan_.expanded(step)) {
      for (bb::StepId child : plan_.children(step))
        if (const std::optional<std::size_t> below = first_step(child))
          first = first ? std::min(*first, *below) : *below;
    }
    first_step_.emplace(step, first);
    return first;
  }

  // `instances` (instance i of subtask i of `network`) as the plan lists
  // them: in an order the network's orderings allow (network_order.h).
  std::vector<bb::StepId> listed(std::span<const bb::StepId> instances,
                                 const bb::TaskNetwork& network) {
    // Plan::expand lists one instance per subtask; should that ever not
    // hold, the orderings cannot be told apart and the plan's order stays.
    if (instances.size() != network.subtasks.size()) return {instances.begin(), instances.end()};
    std::vector<std::optional<std::size_t>> firsts;
    for (bb::StepId instance : instances) firsts.push_back(first_step(instance));
    std::vector<bb::StepId> order;
    for (std::size_t i : listing_order(instances.size(), network.orderings, firsts))
      order.push_back(instances[i]);
    return order;
  }

  // Depth-first, parents before children, in the order they are listed:
  // the IPC numbering of compounds.
  void collect_tree(bb::StepId root) {
    std::vector<bb::StepId> stack{root};
    while (!stack.empty()) {
      const bb::StepId step = stack.back();
      stack.pop_back();
      if (plan_.kind(step) == bb::StepKind::kPrimitive) {
        if (synthetic(step)) continue;
        if (!plan_.alive(step))
          throw ExtractionError("step " + step_label(plan_, step) +
                                " of the decomposition is no longer in the plan");
        continue;
      }
      if (!plan_.expanded(step))
        throw ExtractionError("compound step " + step_label(plan_, step) +
                              " was removed without being expanded");
      compounds_.push_back(step);
      const std::vector<bb::StepId>& children =
          children_
              .emplace(step, listed(plan_.children(step),
                                    plan_.domain().methods[*plan_.expansion_method(step)].network))
              .first->second;
      stack.insert(stack.end(), children.rbegin(), children.rend());
    }
  }

  // Plan::expand lists only a method's subtasks as children, and expand
  // adds the method-precondition step beside them; a child that is
  // synthetic all the same is left out rather than given an id.
  bool synthetic(bb::StepId step) const {
    return plan_.kind(step) == bb::StepKind::kPrimitive &&
           is_synthetic_action(plan_.domain(), plan_.schema(step));
  }

  std::vector<bb::ObjectId> ground(bb::StepId step) const {
    std::vector<bb::ObjectId> objects;
    for (bb::VarId arg : plan_.args(step))
      objects.push_back(values_.at(plan_.bindings().find(arg)));
    return objects;
  }

  const bb::Plan& plan_;
  std::vector<bb::StepId> primitives_;  // in execution order, synthetic ones left out
  std::vector<bb::StepId> compounds_;   // depth-first from the roots
  std::vector<bb::StepId> roots_;       // as listed
  std::unordered_map<bb::StepId, std::vector<bb::StepId>> children_;  // as listed
  std::unordered_map<bb::StepId, std::size_t> position_;              // in primitives_
  std::unordered_map<bb::StepId, std::optional<std::size_t>> first_step_;
  std::unordered_map<bb::VarId, bb::ObjectId> values_;
  std::unordered_map<bb::StepId, TaskId> id_of_;
};

}  // namespace

SolutionPlan extract_solution(const bb::Plan& plan) { return Extractor(plan).extract(); }

}  // namespace ipem::solution

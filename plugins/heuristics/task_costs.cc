#include "plugins/heuristics/task_costs.h"

#include <functional>
#include <numeric>
#include <queue>
#include <utility>

#include "blackboard/method_preconditions.h"

namespace ipem::plugins::heuristics {

namespace bb = ipem::blackboard;

TaskDecompositionCosts::TaskDecompositionCosts(const bb::PlanningTask& task,
                                               const RelaxedCosts* reachability) {
  const bb::Domain& domain = task.domain;
  action_costs_.resize(domain.actions.size());
  for (bb::ActionId a = 0; a < domain.actions.size(); ++a) {
    action_costs_[a] = is_synthetic_action(domain, a) ? 0.0 : 1.0;
    if (reachability && reachability->schema_cost(a) == kInfiniteCost)
      action_costs_[a] = kInfiniteCost;
  }
  task_costs_.assign(domain.tasks.size(), kInfiniteCost);
  method_costs_.assign(domain.methods.size(), kInfiniteCost);

  // Per method: the cost of its primitive subtasks (and its precondition)
  // and how many compound subtasks are not final yet; per task, every
  // occurrence as a subtask, so that a method is summed up exactly when its
  // last compound subtask becomes final.
  std::vector<double> partial(domain.methods.size(), 0.0);
  std::vector<std::uint32_t> remaining(domain.methods.size(), 0);
  std::vector<std::uint32_t> occurrence_begin(domain.tasks.size() + 1, 0);
  for (bb::MethodId m = 0; m < domain.methods.size(); ++m) {
    const bb::Method& method = domain.methods[m];
    if (reachability) {
      const std::optional<bb::ActionId> check = method_precondition_action(domain, m);
      if (check && reachability->schema_cost(*check) == kInfiniteCost) partial[m] = kInfiniteCost;
    }
    for (const bb::Subtask& subtask : method.network.subtasks) {
      const bb::TaskCall& call = subtask.call;
      if (call.is_primitive()) {
        partial[m] += call.index < action_costs_.size() ? action_costs_[call.index] : kInfiniteCost;
      } else if (call.index < domain.tasks.size()) {
        ++remaining[m];
        ++occurrence_begin[call.index + 1];
      } else {
        partial[m] = kInfiniteCost;
      }
    }
  }
  std::partial_sum(occurrence_begin.begin(), occurrence_begin.end(), occurrence_begin.begin());
  std::vector<bb::MethodId> occurrences(occurrence_begin.back());
  {
    std::vector<std::uint32_t> next(occurrence_begin.begin(), occurrence_begin.end() - 1);
    for (bb::MethodId m = 0; m < domain.methods.size(); ++m)
      for (const bb::Subtask& subtask : domain.methods[m].network.subtasks)
        if (!subtask.call.is_primitive() && subtask.call.index < domain.tasks.size())
          occurrences[next[subtask.call.index]++] = m;
  }

  // Knuth's generalisation of Dijkstra: a method never costs less than any
  // of its subtasks, so a task's cost is final when it leaves the queue.
  using Entry = std::pair<double, bb::CompoundTaskId>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  auto finish_method = [&](bb::MethodId m) {
    method_costs_[m] = partial[m];
    const bb::TaskCall& head = domain.methods[m].task;
    if (head.is_primitive() || head.index >= task_costs_.size()) return;
    if (partial[m] >= task_costs_[head.index]) return;
    task_costs_[head.index] = partial[m];
    queue.emplace(partial[m], head.index);
  };
  for (bb::MethodId m = 0; m < domain.methods.size(); ++m)
    if (remaining[m] == 0) finish_method(m);
  std::vector<bool> final_cost(domain.tasks.size(), false);
  while (!queue.empty()) {
    const auto [cost, t] = queue.top();
    queue.pop();
    if (final_cost[t]) continue;  // a stale, dearer entry
    final_cost[t] = true;
    for (std::uint32_t o = occurrence_begin[t]; o < occurrence_begin[t + 1]; ++o) {
      const bb::MethodId m = occurrences[o];
      partial[m] += cost;
      if (--remaining[m] == 0) finish_method(m);
    }
  }
}

double TaskDecompositionCosts::min_primitive_steps(bb::CompoundTaskId task) const {
  return task < task_costs_.size() ? task_costs_[task] : kInfiniteCost;
}

double TaskDecompositionCosts::method_min_primitive_steps(bb::MethodId method) const {
  return method < method_costs_.size() ? method_costs_[method] : kInfiniteCost;
}

double TaskDecompositionCosts::primitive_steps(bb::ActionId action) const {
  return action < action_costs_.size() ? action_costs_[action] : kInfiniteCost;
}

double TaskDecompositionCosts::call_min_primitive_steps(const bb::TaskCall& call) const {
  return call.is_primitive() ? primitive_steps(call.index) : min_primitive_steps(call.index);
}

double TaskDecompositionCosts::network_min_primitive_steps(const bb::TaskNetwork& network) const {
  double total = 0.0;
  for (const bb::Subtask& subtask : network.subtasks)
    total += call_min_primitive_steps(subtask.call);
  return total;
}

}  // namespace ipem::plugins::heuristics

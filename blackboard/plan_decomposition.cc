// HTN decomposition links (paper 3.2.3, Expand) kept on the plan.
#include <algorithm>

#include "blackboard/plan.h"

namespace ipem::blackboard {

bool Plan::expand(StepId step, MethodId method, std::vector<StepId> children) {
  if (!alive(step) || kind(step) != StepKind::kCompound || method >= domain().methods.size())
    return false;
  const Method& chosen = domain().methods[method];
  if (chosen.task.is_primitive() || chosen.task.index != schema(step) ||
      children.size() != chosen.network.subtasks.size())
    return false;
  for (std::size_t i = 0; i < children.size(); ++i) {
    const StepId child = children[i];
    const TaskCall& call = chosen.network.subtasks[i].call;
    if (!alive(child) || child == step || child == kBeginStep || child == kEndStep ||
        steps_[child].parent != kNoStep || schema(child) != call.index ||
        kind(child) != (call.is_primitive() ? StepKind::kPrimitive : StepKind::kCompound))
      return false;
  }
  std::vector<StepId> sorted = children;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) return false;

  // The children take the compound's place in the order: each inherits
  // every explicit order the compound had (BEGIN/END ones they already have).
  std::vector<std::pair<StepId, StepId>> inherited;
  for (const auto& [before, after] : order_.edges()) {
    if (after == step && before != kBeginStep)
      for (StepId child : children) inherited.emplace_back(before, child);
    if (before == step && after != kEndStep)
      for (StepId child : children) inherited.emplace_back(child, after);
  }
  {
    const UndoRecord probe = begin_record();
    bool acyclic = true;
    for (std::size_t i = 0; acyclic && i < inherited.size(); ++i) {
      const auto [before, after] = inherited[i];
      acyclic = order_.has_edge(before, after) || order_.add_edge(before, after);
    }
    rollback(probe);
    if (!acyclic) return false;
  }
  for (const auto& [before, after] : inherited) add_order(before, after);

  UndoRecord undo = begin_record();
  order_.remove_node(step);
  StepRecord& compound = steps_[step];
  compound.alive = false;
  compound.expanded = true;
  compound.method = method;
  compound.children = std::move(children);
  for (StepId child : compound.children) steps_[child].parent = step;
  Event event;
  event.kind = EventKind::kStepExpanded;
  event.step = step;
  event.method = method;
  record(event, std::move(undo));
  return true;
}

std::optional<MethodId> Plan::expansion_method(StepId step) const {
  if (!steps_[step].expanded) return std::nullopt;
  return steps_[step].method;
}

}  // namespace ipem::blackboard

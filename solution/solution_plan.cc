#include "solution/solution_plan.h"

namespace ipem::solution {

namespace bb = ipem::blackboard;

const std::string& object_name(const bb::PlanningTask& task, bb::ObjectId object) {
  return task.domain.name_of(task.problem.objects[object]);
}

std::string call_words(const bb::PlanningTask& task, bool primitive, std::uint32_t schema,
                       std::span<const bb::ObjectId> args) {
  const bb::Domain& domain = task.domain;
  std::string text;
  if (primitive) {
    text = schema < domain.actions.size() ? domain.name_of(domain.actions[schema])
                                          : "<action " + std::to_string(schema) + ">";
  } else {
    text = schema < domain.tasks.size() ? domain.name_of(domain.tasks[schema])
                                        : "<task " + std::to_string(schema) + ">";
  }
  for (bb::ObjectId arg : args) {
    text += ' ';
    text += arg < task.problem.objects.size() ? object_name(task, arg)
                                              : "<object " + std::to_string(arg) + ">";
  }
  return text;
}

std::string step_text(const bb::PlanningTask& task, const PrimitiveStep& step) {
  return "(" + call_words(task, true, step.action, step.args) + ")";
}

std::string task_text(const bb::PlanningTask& task, const Decomposition& decomposition) {
  return "(" + call_words(task, false, decomposition.task, decomposition.args) + ")";
}

}  // namespace ipem::solution

#include "solution/plan_writer.h"

#include <sstream>

namespace ipem::solution {

namespace bb = ipem::blackboard;

void write_plan(std::ostream& out, const bb::PlanningTask& task, const SolutionPlan& plan) {
  if (!plan.hierarchical) {
    for (const PrimitiveStep& step : plan.steps) out << step_text(task, step) << "\n";
    out << "; cost = " << plan.steps.size() << " (unit cost)\n";
    return;
  }
  out << "==>\n";
  for (const PrimitiveStep& step : plan.steps)
    out << step.id << " " << call_words(task, true, step.action, step.args) << "\n";
  out << "root";
  for (TaskId root : plan.roots) out << " " << root;
  out << "\n";
  for (const Decomposition& d : plan.decompositions) {
    out << d.id << " " << call_words(task, false, d.task, d.args) << " -> ";
    out << (d.method < task.domain.methods.size()
                ? task.domain.name_of(task.domain.methods[d.method])
                : "<method " + std::to_string(d.method) + ">");
    for (TaskId child : d.children) out << " " << child;
    out << "\n";
  }
  out << "<==\n";
}

std::string plan_text(const bb::PlanningTask& task, const SolutionPlan& plan) {
  std::ostringstream out;
  write_plan(out, task, plan);
  return out.str();
}

}  // namespace ipem::solution

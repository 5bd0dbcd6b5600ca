#include "solution/linearization.h"

#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>

#include "solution/synthetic_actions.h"

namespace ipem::solution {

namespace bb = ipem::blackboard;

namespace {

// How plugins::common names the stand-in of a method's precondition
// (kMethodPreconditionPrefix in blackboard/method_preconditions.h): the
// prefix, then the method's name.
constexpr std::string_view kMethodPreconditionPrefix = "__method_precondition_";

// One linearization: Kahn's algorithm over the live steps and their
// explicit orders, with the choice rule of linearization.h.
class Linearizer {
 public:
  explicit Linearizer(const bb::Plan& plan)
      : plan_(plan),
        successors_(plan.step_count()),
        predecessors_(plan.step_count()),
        waiting_(plan.step_count(), 0),
        synthetic_(plan.step_count(), false),
        checked_task_(plan.step_count(), bb::kNoStep) {
    for (const auto& [before, after] : plan.orders().edges()) {
      if (!plan.alive(before) || !plan.alive(after)) continue;
      successors_[before].push_back(after);
      predecessors_[after].push_back(before);
      ++waiting_[after];
    }
    for (bb::StepId step : plan.live_steps())
      synthetic_[step] = plan.kind(step) == bb::StepKind::kPrimitive &&
                         is_synthetic_action(plan.domain(), plan.schema(step));
    find_checked_tasks();
  }

  std::vector<bb::StepId> run() {
    const std::vector<bb::StepId> live = plan_.live_steps();
    for (bb::StepId step : live)
      if (waiting_[step] == 0) make_ready(step);
    std::size_t placed = 0;
    while (!ready_.empty() || !ready_synthetic_.empty()) {
      place(choose());
      ++placed;
    }
    if (placed != live.size())
      throw std::logic_error("execution_order: the plan's orders are cyclic");
    return std::move(order_);
  }

 private:
  // Pairs each stand-in with the expanded task whose method it checks: the
  // stand-in of that method that expand ordered before every child. A task
  // without ordinary steps below it leaves nothing for the order to do.
  void find_checked_tasks() {
    const bb::Domain& domain = plan_.domain();
    std::vector<bool> claimed(plan_.step_count(), false);
    for (bb::StepId task = 0; task < plan_.step_count(); ++task) {
      if (plan_.kind(task) != bb::StepKind::kCompound || !plan_.expanded(task)) continue;
      const std::span<const bb::StepId> children = plan_.children(task);
      if (children.empty() || !has_steps_below(task)) continue;
      const std::string name =
          std::string(kMethodPreconditionPrefix) +
          std::string(domain.symbols.name(domain.methods[*plan_.expansion_method(task)].name));
      for (bb::StepId check : predecessors_[children.front()]) {
        if (!synthetic_[check] || claimed[check] ||
            domain.symbols.name(domain.actions[plan_.schema(check)].name) != name)
          continue;
        bool before_all = true;
        for (bb::StepId child : children)
          before_all = before_all && plan_.orders().has_edge(check, child);
        if (!before_all) continue;
        checked_task_[check] = task;
        claimed[check] = true;
        break;
      }
    }
  }

  bool has_steps_below(bb::StepId task) const {
    for (bb::StepId child : plan_.children(task)) {
      if (plan_.kind(child) == bb::StepKind::kCompound ? has_steps_below(child)
                                                       : plan_.alive(child) && !synthetic_[child])
        return true;
    }
    return false;
  }

  bool below(bb::StepId step, bb::StepId task) const {
    for (bb::StepId s = step; s != bb::kNoStep; s = plan_.parent(s))
      if (s == task) return true;
    return false;
  }

  bb::StepId choose() const {
    if (!obligations_.empty())
      if (const bb::StepId step = ready_below(obligations_.back()); step != bb::kNoStep)
        return step;
    if (!obligations_.empty() || ready_.empty())
      if (const bb::StepId check = choose_synthetic(); check != bb::kNoStep) return check;
    // The innermost obligation is lost; an outer one may still be met.
    for (auto it = obligations_.rbegin(); it != obligations_.rend(); ++it)
      if (const bb::StepId step = ready_below(*it); step != bb::kNoStep) return step;
    return ready_.empty() ? *ready_synthetic_.begin() : *ready_.begin();
  }

  bb::StepId ready_below(bb::StepId task) const {
    for (bb::StepId step : ready_)
      if (below(step, task)) return step;
    return bb::kNoStep;
  }

  // A stand-in that obliges nothing is free to place; with an obligation
  // open, one for a task below it keeps that obligation satisfiable.
  bb::StepId choose_synthetic() const {
    for (bb::StepId check : ready_synthetic_)
      if (checked_task_[check] == bb::kNoStep) return check;
    for (bb::StepId check : ready_synthetic_)
      if (obligations_.empty() || below(checked_task_[check], obligations_.back())) return check;
    return bb::kNoStep;
  }

  void place(bb::StepId step) {
    if (synthetic_[step]) {
      ready_synthetic_.erase(step);
      if (checked_task_[step] != bb::kNoStep) obligations_.push_back(checked_task_[step]);
    } else {
      ready_.erase(step);
      if (plan_.kind(step) == bb::StepKind::kPrimitive) {
        order_.push_back(step);
        // Met if the step lies below them; past saving otherwise.
        obligations_.clear();
      }
    }
    for (bb::StepId after : successors_[step])
      if (--waiting_[after] == 0) make_ready(after);
  }

  void make_ready(bb::StepId step) {
    if (synthetic_[step]) {
      ready_synthetic_.insert(step);
    } else {
      ready_.insert(step);
    }
  }

  const bb::Plan& plan_;
  std::vector<std::vector<bb::StepId>> successors_;  // explicit edges, duplicates kept
  std::vector<std::vector<bb::StepId>> predecessors_;
  std::vector<std::size_t> waiting_;  // unplaced predecessors
  std::vector<bool> synthetic_;
  std::vector<bb::StepId> checked_task_;  // per stand-in; kNoStep if it obliges nothing
  std::set<bb::StepId> ready_;            // ordinary steps, BEGIN and END included
  std::set<bb::StepId> ready_synthetic_;
  std::vector<bb::StepId> obligations_;  // tasks of placed stand-ins, innermost last
  std::vector<bb::StepId> order_;
};

}  // namespace

std::vector<bb::StepId> execution_order(const bb::Plan& plan) { return Linearizer(plan).run(); }

}  // namespace ipem::solution

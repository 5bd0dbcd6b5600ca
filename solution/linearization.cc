#include "solution/linearization.h"

#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>

#include "blackboard/topological_order.h"
#include "solution/synthetic_actions.h"

namespace ipem::solution {

namespace bb = ipem::blackboard;

namespace {

// How plugins::common names the stand-in of a method's precondition
// (kMethodPreconditionPrefix in blackboard/method_preconditions.h): the
// prefix, then the method's name.
constexpr std::string_view kMethodPreconditionPrefix = "__method_precondition_";

// One linearization: blackboard::topological_order over the live steps and
// their explicit orders, with the choice rule of linearization.h.
class Linearizer {
 public:
  using Ready = std::set<bb::OrderNode>;  // the steps topological_order offers

  explicit Linearizer(const bb::Plan& plan)
      : plan_(plan),
        predecessors_(plan.step_count()),
        synthetic_(plan.step_count(), false),
        checked_task_(plan.step_count(), bb::kNoStep) {
    for (const auto& [before, after] : plan.orders().edges()) {
      if (!plan.alive(before) || !plan.alive(after)) continue;
      predecessors_[after].push_back(before);
    }
    for (bb::StepId step : plan.live_steps())
      synthetic_[step] = plan.kind(step) == bb::StepKind::kPrimitive &&
                         is_synthetic_action(plan.domain(), plan.schema(step));
    find_checked_tasks();
  }

  std::vector<bb::StepId> run() {
    const std::vector<bb::StepId> live = plan_.live_steps();
    const std::size_t placed =
        bb::topological_order(live, plan_.orders().edges(), [this](const Ready& ready) {
          const bb::StepId step = choose(ready);
          place(step);
          return step;
        }).size();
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

  // `ready` holds ordinary steps (BEGIN and END included) and stand-ins.
  bb::StepId choose(const Ready& ready) const {
    if (!obligations_.empty())
      if (const bb::StepId step = ready_below(ready, obligations_.back()); step != bb::kNoStep)
        return step;
    const bb::StepId ordinary = first_ordinary(ready);
    if (!obligations_.empty() || ordinary == bb::kNoStep)
      if (const bb::StepId check = choose_synthetic(ready); check != bb::kNoStep) return check;
    // The innermost obligation is lost; an outer one may still be met.
    for (auto it = obligations_.rbegin(); it != obligations_.rend(); ++it)
      if (const bb::StepId step = ready_below(ready, *it); step != bb::kNoStep) return step;
    return ordinary == bb::kNoStep ? *ready.begin() : ordinary;
  }

  bb::StepId first_ordinary(const Ready& ready) const {
    for (bb::StepId step : ready)
      if (!synthetic_[step]) return step;
    return bb::kNoStep;
  }

  bb::StepId ready_below(const Ready& ready, bb::StepId task) const {
    for (bb::StepId step : ready)
      if (!synthetic_[step] && below(step, task)) return step;
    return bb::kNoStep;
  }

  // A stand-in that obliges nothing is free to place; with an obligation
  // open, one for a task below it keeps that obligation satisfiable.
  bb::StepId choose_synthetic(const Ready& ready) const {
    for (bb::StepId check : ready)
      if (synthetic_[check] && checked_task_[check] == bb::kNoStep) return check;
    for (bb::StepId check : ready)
      if (synthetic_[check] &&
          (obligations_.empty() || below(checked_task_[check], obligations_.back())))
        return check;
    return bb::kNoStep;
  }

  void place(bb::StepId step) {
    if (synthetic_[step]) {
      if (checked_task_[step] != bb::kNoStep) obligations_.push_back(checked_task_[step]);
    } else if (plan_.kind(step) == bb::StepKind::kPrimitive) {
      order_.push_back(step);
      // Met if the step lies below them; past saving otherwise.
      obligations_.clear();
    }
  }

  const bb::Plan& plan_;
  std::vector<std::vector<bb::StepId>> predecessors_;  // explicit edges, duplicates kept
  std::vector<bool> synthetic_;
  std::vector<bb::StepId> checked_task_;  // per stand-in; kNoStep if it obliges nothing
  std::vector<bb::StepId> obligations_;   // tasks of placed stand-ins, innermost last
  std::vector<bb::StepId> order_;
};

}  // namespace

std::vector<bb::StepId> execution_order(const bb::Plan& plan) { return Linearizer(plan).run(); }

}  // namespace ipem::solution

#pragma once
// Random plan edits with a fixed seed, for the property tests: each call of
// step() tries one random mutation through the public Plan API. Attempts are
// biased towards ones that can succeed (ranges pick matching literals) but
// failures are expected and must record nothing.

#include <random>
#include <vector>

#include "blackboard/plan.h"
#include "tests/blackboard/plan_fixture.h"

namespace ipem::blackboard {

class RandomPlanDriver {
 public:
  enum class Operation {
    kAddStep,
    kAddOrder,
    kRemoveOrder,
    kCodesignate,
    kSeparate,
    kWithdraw,
    kAddRange,
    kRemoveRange,
    kRemoveStep,
    kAddFact,
    kRemoveFact,
    kSetState,
    kExpand,
  };
  static constexpr int kOperationCount = 13;

  RandomPlanDriver(Plan& plan, unsigned seed) : plan_(plan), random_(seed) {}

  // Tries one random operation; returns which one and whether it succeeded.
  // A failed one leaves the plan as it was (a failed expansion undoes the
  // children it made).
  std::pair<Operation, bool> step() {
    const auto operation = static_cast<Operation>(pick(kOperationCount));
    const std::size_t mark = plan_.mark();
    const bool succeeded = apply(operation);
    if (!succeeded) plan_.undo_to(mark);
    return {operation, succeeded};
  }

  bool apply(Operation operation) {
    switch (operation) {
      case Operation::kAddStep:
        return add_step();
      case Operation::kAddOrder:
        return plan_.add_order(any_live_step(), any_live_step());
      case Operation::kRemoveOrder: {
        std::vector<std::pair<StepId, StepId>> removable;
        for (const auto& [before, after] : plan_.orders().edges())
          if (before != kBeginStep && after != kEndStep) removable.emplace_back(before, after);
        if (removable.empty()) return false;
        const auto [before, after] = removable[pick(removable.size())];
        return plan_.remove_order(before, after);
      }
      case Operation::kCodesignate:
        return plan_.codesignate(any_node(), any_node(), owner());
      case Operation::kSeparate:
        return plan_.separate(any_node(), any_node(), owner());
      case Operation::kWithdraw:
        return plan_.withdraw(owner());
      case Operation::kAddRange:
        return add_range();
      case Operation::kRemoveRange:
        return plan_.range_count() > 0 &&
               plan_.remove_range(static_cast<RangeId>(pick(plan_.range_count())));
      case Operation::kRemoveStep:
        return plan_.remove_step(any_live_step());
      case Operation::kAddFact:
        return plan_.add_cwd_fact(random_atom()).has_value();
      case Operation::kRemoveFact:
        return plan_.remove_cwd_fact(random_atom());
      case Operation::kSetState:
        return plan_.set_step_state(any_live_step(), static_cast<StepState>(1 + pick(2)));
      case Operation::kExpand:
        return expand();
    }
    return false;
  }

  std::size_t pick(std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(random_);
  }

 private:
  ConstraintOwner owner() { return static_cast<ConstraintOwner>(1 + pick(4)); }
  StepId any_live_step() {
    const std::vector<StepId> live = plan_.live_steps();
    return live[pick(live.size())];
  }
  VarId any_node() { return static_cast<VarId>(pick(plan_.bindings().node_count())); }
  ObjectId any_object() { return static_cast<ObjectId>(pick(plan_.problem().objects.size())); }

  bool add_step() {
    const Domain& domain = plan_.domain();
    const bool compound = pick(4) == 0;
    const std::uint32_t schema =
        static_cast<std::uint32_t>(pick(compound ? domain.tasks.size() : domain.actions.size()));
    const std::size_t arity = compound ? domain.tasks[schema].parameters.size()
                                       : domain.actions[schema].parameters.size();
    std::vector<VarId> bind_to;
    if (pick(2) == 0)
      for (std::size_t i = 0; i < arity; ++i)
        bind_to.push_back(pick(3) == 0 ? any_object() : kFreshVariable);
    return compound ? plan_.add_compound_step(schema, bind_to).has_value()
                    : plan_.add_primitive_step(schema, bind_to).has_value();
  }

  bool add_range() {
    const StepId consumer = any_live_step();
    const auto preconditions = plan_.preconditions(consumer);
    if (preconditions.empty()) return false;
    const auto p = static_cast<std::uint32_t>(pick(preconditions.size()));
    std::vector<std::pair<StepId, std::uint32_t>> candidates;
    for (StepId producer : plan_.live_steps()) {
      const auto effects = plan_.effects(producer);
      for (std::uint32_t e = 0; e < effects.size(); ++e)
        if (effects[e].predicate == preconditions[p].predicate &&
            effects[e].positive == preconditions[p].positive &&
            (producer != kBeginStep || plan_.cwd_fact_alive(e)))
          candidates.emplace_back(producer, e);
    }
    if (candidates.empty()) return false;
    const auto [producer, effect] = candidates[pick(candidates.size())];
    return plan_.add_range(producer, effect, consumer, p).has_value();
  }

  GroundAtom random_atom() {
    const Domain& domain = plan_.domain();
    GroundAtom atom;
    atom.predicate = static_cast<PredicateId>(pick(domain.predicates.size()));
    for (std::size_t i = 0; i < domain.predicates[atom.predicate].parameters.size(); ++i)
      atom.args.push_back(any_object());
    return atom;
  }

  // Expands a live compound with a random method, creating the children.
  bool expand() {
    std::vector<StepId> compounds;
    for (StepId s : plan_.live_steps())
      if (plan_.kind(s) == StepKind::kCompound) compounds.push_back(s);
    if (compounds.empty()) return false;
    const StepId compound = compounds[pick(compounds.size())];
    const CompoundTask& task = plan_.domain().tasks[plan_.schema(compound)];
    const MethodId method_id = task.methods[pick(task.methods.size())];
    const Method& method = plan_.domain().methods[method_id];
    // Method parameters that the task call names are the compound's args.
    std::vector<VarId> method_nodes(method.parameters.size(), kFreshVariable);
    for (std::size_t i = 0; i < method.task.args.size(); ++i)
      if (method.task.args[i].is_parameter())
        method_nodes[method.task.args[i].index] = plan_.args(compound)[i];
    std::vector<StepId> children;
    for (const Subtask& subtask : method.network.subtasks) {
      std::vector<VarId> bind_to;
      for (const Term& term : subtask.call.args)
        bind_to.push_back(term.is_constant() ? term.index : method_nodes[term.index]);
      const std::optional<StepId> child =
          subtask.call.is_primitive() ? plan_.add_primitive_step(subtask.call.index, bind_to)
                                      : plan_.add_compound_step(subtask.call.index, bind_to);
      if (!child) return false;
      for (std::size_t i = 0; i < subtask.call.args.size(); ++i)
        if (subtask.call.args[i].is_parameter())
          method_nodes[subtask.call.args[i].index] = plan_.args(*child)[i];
      children.push_back(*child);
    }
    for (const auto& [before, after] : method.network.orderings)
      if (!plan_.add_order(children[before], children[after])) return false;
    return plan_.expand(compound, method_id, children);
  }

  Plan& plan_;
  std::mt19937 random_;
};

}  // namespace ipem::blackboard

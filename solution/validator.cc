// The sequential half of the validator (steps and goal); hierarchy_check.cc
// does the decomposition.
#include "solution/validator.h"

#include <algorithm>

#include "solution/decomposition_tree.h"
#include "solution/ground_state.h"
#include "solution/hierarchy_check.h"
#include "solution/validation_text.h"

namespace ipem::solution {

namespace bb = ipem::blackboard;

namespace {

using Violation = std::optional<std::string>;

std::string step_label(const bb::PlanningTask& task, const SolutionPlan& plan, std::size_t k) {
  std::string label = "step " + std::to_string(k + 1) + " " + step_text(task, plan.steps[k]);
  if (plan.hierarchical) label += " [id " + std::to_string(plan.steps[k].id) + "]";
  return label;
}

// What a hand-built plan could get wrong before any state is looked at.
Violation check_step_shape(const bb::PlanningTask& task, const PrimitiveStep& step) {
  const bb::Domain& domain = task.domain;
  if (step.action >= domain.actions.size())
    return "names no action of the domain (action id " + std::to_string(step.action) + ")";
  const bb::ActionSchema& action = domain.actions[step.action];
  if (step.args.size() != action.parameters.size())
    return "action " + domain.name_of(action) + " takes " +
           std::to_string(action.parameters.size()) + " arguments, found " +
           std::to_string(step.args.size());
  for (std::uint32_t i = 0; i < step.args.size(); ++i)
    if (step.args[i] >= task.problem.objects.size())
      return "argument " + std::to_string(i + 1) + " is not an object of the problem";
  return std::nullopt;
}

Violation check_types(const bb::PlanningTask& task, const bb::ActionSchema& action,
                      const PrimitiveStep& step) {
  const SchemaText text(task, action.parameters);
  for (std::uint32_t i = 0; i < step.args.size(); ++i)
    if (!task.domain.fits(task.problem.objects[step.args[i]].types, action.parameters[i].type))
      return "argument " + object_name(task, step.args[i]) + " does not fit " + text.parameter(i);
  return std::nullopt;
}

Violation check_precondition(const bb::PlanningTask& task, const bb::ActionSchema& action,
                             const Binding& binding, const StateTimeline& states) {
  const SchemaText text(task, action.parameters);
  for (const bb::Literal& literal : action.precondition.literals) {
    const bb::GroundAtom atom = *ground_atom(literal.atom, binding);
    if (states.holds(atom) != literal.positive)
      return "precondition " + text.literal(literal, binding) + " does not hold";
  }
  for (const bb::Equality& equality : action.precondition.equalities)
    if ((*ground_term(equality.lhs, binding) == *ground_term(equality.rhs, binding)) !=
        equality.equal)
      return "precondition " + text.equality(equality, binding) + " does not hold";
  return std::nullopt;
}

void trace_change(std::ostream& out, const bb::PlanningTask& task, const std::string& label,
                  const StateChange& change) {
  out << label << "\n";
  for (const bb::GroundAtom& atom : change.removed) out << "  - " << atom_text(task, atom) << "\n";
  for (const bb::GroundAtom& atom : change.added) out << "  + " << atom_text(task, atom) << "\n";
}

// Runs the steps in order, leaving every state in `states`.
Violation execute(const bb::PlanningTask& task, const SolutionPlan& plan, StateTimeline& states,
                  std::ostream* trace) {
  if (trace != nullptr) *trace << "initial state: " << states.true_atoms().size() << " facts\n";
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    const PrimitiveStep& step = plan.steps[k];
    if (Violation shape = check_step_shape(task, step))
      return "step " + std::to_string(k + 1) + ": " + *shape;
    const bb::ActionSchema& action = task.domain.actions[step.action];
    const Binding binding(step.args.begin(), step.args.end());
    Violation failed = check_types(task, action, step);
    if (!failed) failed = check_precondition(task, action, binding, states);
    if (failed) return step_label(task, plan, k) + ": " + *failed;
    std::vector<bb::GroundAtom> deletes;
    std::vector<bb::GroundAtom> adds;
    for (const bb::Literal& effect : action.effects)
      (effect.positive ? adds : deletes).push_back(*ground_atom(effect.atom, binding));
    const StateChange change = states.apply(deletes, adds);
    if (trace != nullptr) trace_change(*trace, task, step_label(task, plan, k), change);
  }
  return std::nullopt;
}

// A goal with variables holds when some assignment of objects fitting the
// variables' types satisfies its equalities and makes every literal true.
// Backtracking in the order the variables are declared; each literal and
// equality is checked as soon as its last variable is bound. When none
// works, the refusal names the failure reached with the most variables
// bound, which is the nearest miss a reader can act on.
class GoalAssignment {
 public:
  GoalAssignment(const bb::PlanningTask& task, const StateTimeline& states)
      : task_(task),
        goal_(task.problem.goal),
        parameters_(task.problem.goal_parameters),
        states_(states),
        text_(task, parameters_),
        binding_(parameters_.size()),
        literals_at_(parameters_.size() + 1),
        equalities_at_(parameters_.size() + 1) {
    for (std::size_t i = 0; i < goal_.literals.size(); ++i)
      literals_at_[depth_of(goal_.literals[i].atom.args)].push_back(i);
    for (std::size_t i = 0; i < goal_.equalities.size(); ++i) {
      const bb::Equality& e = goal_.equalities[i];
      equalities_at_[depth_of(std::vector<bb::Term>{e.lhs, e.rhs})].push_back(i);
    }
  }

  Violation check() {
    for (std::uint32_t i = 0; i < parameters_.size(); ++i) {
      std::vector<bb::ObjectId> fitting;
      for (bb::ObjectId o = 0; o < task_.problem.objects.size(); ++o)
        if (task_.domain.fits(task_.problem.objects[o].types, parameters_[i].type))
          fitting.push_back(o);
      if (fitting.empty()) return "no object fits the goal variable " + text_.parameter(i);
      candidates_.push_back(std::move(fitting));
    }
    if (extend(0)) return std::nullopt;
    // A failure before any variable is bound is a ground conjunct: told as
    // a ground goal's is.
    if (nearest_depth_ == 0) return nearest_failure_;
    std::string variables;
    for (std::uint32_t i = 0; i < parameters_.size(); ++i)
      variables += (i == 0 ? "" : ", ") + text_.parameter(i);
    return "no objects for the goal variables " + variables +
           " make the goal hold at the end of the plan (nearest: " +
           text_.bound_values(nearest_binding_) + ", where " + nearest_failure_ + ")";
  }

 private:
  // The number of variables bound when all of `terms` are: one past the
  // highest parameter index among them.
  static std::size_t depth_of(const std::vector<bb::Term>& terms) {
    std::size_t depth = 0;
    for (const bb::Term& t : terms)
      if (t.is_parameter()) depth = std::max<std::size_t>(depth, t.index + 1);
    return depth;
  }

  // Whether the conditions that become ground at `depth` hold; remembers
  // the first that does not when it is the deepest failure so far.
  bool conditions_hold(std::size_t depth) {
    std::optional<std::string> failure;
    for (const std::size_t i : literals_at_[depth]) {
      const bb::Literal& literal = goal_.literals[i];
      const std::optional<bb::GroundAtom> atom = ground_atom(literal.atom, binding_);
      if (!atom || states_.holds(*atom) != literal.positive) {
        failure = "goal " + text_.literal(literal, binding_) + " does not hold";
        break;
      }
    }
    for (std::size_t k = 0; !failure && k < equalities_at_[depth].size(); ++k) {
      const bb::Equality& equality = goal_.equalities[equalities_at_[depth][k]];
      const auto lhs = ground_term(equality.lhs, binding_);
      const auto rhs = ground_term(equality.rhs, binding_);
      if (!lhs || !rhs || (*lhs == *rhs) != equality.equal)
        failure = "goal " + text_.equality(equality, binding_) + " does not hold";
    }
    if (!failure) return true;
    if (nearest_failure_.empty() || depth > nearest_depth_) {
      nearest_depth_ = depth;
      nearest_binding_ = binding_;
      nearest_failure_ = depth == 0 ? *failure + " at the end of the plan" : *failure;
    }
    return false;
  }

  bool extend(std::size_t depth) {
    if (!conditions_hold(depth)) return false;
    if (depth == parameters_.size()) return true;
    for (const bb::ObjectId object : candidates_[depth]) {
      binding_[depth] = object;
      if (extend(depth + 1)) return true;
    }
    binding_[depth].reset();
    return false;
  }

  const bb::PlanningTask& task_;
  const bb::Condition& goal_;
  const std::vector<bb::Parameter>& parameters_;
  const StateTimeline& states_;
  const SchemaText text_;
  Binding binding_;
  std::vector<std::vector<bb::ObjectId>> candidates_;  // per variable, ascending
  std::vector<std::vector<std::size_t>> literals_at_;  // by depth_of
  std::vector<std::vector<std::size_t>> equalities_at_;
  std::size_t nearest_depth_ = 0;
  Binding nearest_binding_;
  std::string nearest_failure_;
};

Violation check_goal(const bb::PlanningTask& task, const StateTimeline& states) {
  const bb::Problem& problem = task.problem;
  if (!problem.has_goal) return std::nullopt;
  if (!problem.goal_parameters.empty()) return GoalAssignment(task, states).check();
  const std::vector<bb::Parameter> no_parameters;
  const SchemaText text(task, no_parameters);
  const Binding none;
  for (const bb::Literal& literal : problem.goal.literals) {
    const std::optional<bb::GroundAtom> atom = ground_atom(literal.atom, none);
    if (!atom || states.holds(*atom) != literal.positive)
      return "goal " + text.literal(literal, none) + " does not hold at the end of the plan";
  }
  for (const bb::Equality& equality : problem.goal.equalities) {
    const auto lhs = ground_term(equality.lhs, none);
    const auto rhs = ground_term(equality.rhs, none);
    if (!lhs || !rhs || (*lhs == *rhs) != equality.equal)
      return "goal " + text.equality(equality, none) + " does not hold";
  }
  return std::nullopt;
}

Violation check_kind(const bb::PlanningTask& task, const SolutionPlan& plan) {
  if (task.problem.has_htn && !plan.hierarchical)
    return "the problem has an initial task network, but the plan has no decomposition";
  if (!task.problem.has_htn && plan.hierarchical)
    return "the plan has a decomposition, but the problem has no initial task network";
  return std::nullopt;
}

}  // namespace

Verdict validate(const bb::PlanningTask& task, const SolutionPlan& plan,
                 const ValidateOptions& options) {
  auto invalid = [](std::string reason) { return Verdict{false, std::move(reason)}; };
  if (Violation kind = check_kind(task, plan)) return invalid(*kind);
  std::optional<DecompositionTree> tree;
  if (plan.hierarchical) {
    std::variant<DecompositionTree, std::string> built = build_decomposition_tree(task, plan);
    if (auto* reason = std::get_if<std::string>(&built)) return invalid(std::move(*reason));
    tree = std::move(std::get<DecompositionTree>(built));
  }
  StateTimeline states(task.problem.init);
  if (Violation failed = execute(task, plan, states, options.trace)) return invalid(*failed);
  if (Violation goal = check_goal(task, states)) return invalid(*goal);
  Verdict verdict;
  if (tree)
    if (Violation failed = check_hierarchy(task, plan, *tree, states, &verdict.warnings))
      return invalid(*failed);
  return verdict;
}

}  // namespace ipem::solution

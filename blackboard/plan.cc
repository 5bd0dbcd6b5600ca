#include "blackboard/plan.h"

#include <algorithm>
#include <stdexcept>
#include <type_traits>

namespace ipem::blackboard {

std::size_t GroundAtomHash::operator()(const GroundAtom& atom) const noexcept {
  // FNV-1a over the predicate and arguments: cheap and good enough for the
  // small integer tuples a CWD holds.
  std::uint64_t hash = 1469598103934665603ull;
  auto mix = [&hash](std::uint32_t value) {
    hash ^= value;
    hash *= 1099511628211ull;
  };
  mix(atom.predicate);
  for (ObjectId arg : atom.args) mix(arg);
  return static_cast<std::size_t>(hash);
}

Plan::Plan(const PlanningTask& task) : task_(&task), bindings_(task.domain, task.problem) {
  static_assert(std::is_nothrow_move_constructible_v<StepRecord>);
  static_assert(std::is_nothrow_move_constructible_v<CwdRecord>);
  effect_signs_.assign(2 * task.domain.predicates.size(), false);
  for (const ActionSchema& action : task.domain.actions)
    for (const Literal& effect : action.effects) {
      const std::size_t slot = 2 * std::size_t{effect.atom.predicate} + (effect.positive ? 1 : 0);
      if (slot < effect_signs_.size()) effect_signs_[slot] = true;
    }
  const StepId begin = order_.add_node();
  const StepId end = order_.add_node();
  if (begin != kBeginStep || end != kEndStep || !order_.add_edge(begin, end))
    throw std::logic_error("OrderGraph did not hand out dense node ids");

  StepRecord begin_step;
  begin_step.kind = StepKind::kBegin;
  begin_step.state = StepState::kExecuting;  // BEGIN counts as executed
  steps_.push_back(std::move(begin_step));

  StepRecord end_step;
  end_step.kind = StepKind::kEnd;
  add_goal_variables(end_step);
  instantiate(end_step);
  steps_.push_back(std::move(end_step));

  for (const GroundAtom& atom : problem().init) {
    if (in_cwd(atom)) continue;  // init may repeat a fact
    if (!add_cwd_fact(atom)) throw std::invalid_argument("an init fact does not fit its predicate");
  }
  if (problem().has_htn) build_initial_network();

  // The constructed plan is the base state: nothing before it can be undone,
  // the world's clock starts here, and what it holds was there from the
  // start (history position 0).
  events_.clear();
  undo_.clear();
  world_epoch_ = 0;
  for (CwdRecord& fact : cwd_) fact.added_at = 0;
}

void Plan::add_goal_variables(StepRecord& end_step) {
  const Problem& p = problem();
  const auto valid_term = [&](const Term& term) {
    return term.is_constant() ? term.index < p.objects.size()
                              : term.index < p.goal_parameters.size();
  };
  for (const Literal& goal : p.goal.literals)
    for (const Term& term : goal.atom.args)
      if (!valid_term(term))
        throw std::invalid_argument("a goal literal has an argument that is no object or variable");
  for (const Equality& equality : p.goal.equalities) {
    if (!valid_term(equality.lhs) || !valid_term(equality.rhs))
      throw std::invalid_argument("a goal equality has an argument that is no object or variable");
    if (equality.lhs.is_constant() && equality.rhs.is_constant() &&
        (equality.lhs.index == equality.rhs.index) != equality.equal)
      throw std::invalid_argument("a goal equality between objects can never hold");
  }
  // END's arguments are the goal's variables, as a step's are its schema's
  // parameters; the goal's (in)equalities bind them for good (kNoOwner: END
  // is never excised, so nothing may withdraw them).
  for (std::uint32_t i = 0; i < p.goal_parameters.size(); ++i) {
    const VarId node = bindings_.add_variable(p.goal_parameters[i].type);
    variables_.push_back({&p.goal_parameters[i].type, kEndStep, i});
    if (bindings_.domain_size(node) == 0)
      throw std::invalid_argument("the type of goal variable ?" +
                                  domain().symbols.name(p.goal_parameters[i].name) +
                                  " fits no object");
    end_step.args.push_back(node);
  }
  for (const Equality& equality : p.goal.equalities) {
    if (equality.lhs.is_constant() && equality.rhs.is_constant()) continue;
    if (!post_binding(equality.equal, term_node(equality.lhs, end_step.args),
                      term_node(equality.rhs, end_step.args), kNoOwner))
      throw std::invalid_argument("the goal's equalities can never hold");
  }
}

void Plan::build_initial_network() {
  const TaskNetwork& network = problem().htn;
  for (std::uint32_t i = 0; i < network.parameters.size(); ++i) {
    const VarId node = bindings_.add_variable(network.parameters[i].type);
    variables_.push_back({&network.parameters[i].type, kNoStep, i});
    network_variables_.push_back(node);
  }
  auto node_of = [&](const Term& term) {
    if (term.is_constant() ? term.index >= problem().objects.size()
                           : term.index >= network_variables_.size())
      throw std::invalid_argument("an :htn term names no object or parameter");
    return term_node(term, network_variables_);
  };
  for (const Subtask& subtask : network.subtasks) {
    std::vector<VarId> nodes;
    for (const Term& term : subtask.call.args) nodes.push_back(node_of(term));
    const std::optional<StepId> step = subtask.call.is_primitive()
                                           ? add_primitive_step(subtask.call.index, nodes)
                                           : add_compound_step(subtask.call.index, nodes);
    if (!step) throw std::invalid_argument("an :htn subtask cannot be instantiated");
    network_steps_.push_back(*step);
  }
  for (const auto& [before, after] : network.orderings) {
    if (before >= network_steps_.size() || after >= network_steps_.size() ||
        !add_order(network_steps_[before], network_steps_[after]))
      throw std::invalid_argument("the :htn orderings are cyclic or name no subtask");
  }
  for (const Equality& constraint : network.constraints) {
    if (!post_binding(constraint.equal, node_of(constraint.lhs), node_of(constraint.rhs), kNoOwner))
      throw std::invalid_argument("the :htn constraints are inconsistent");
  }
}

VarId Plan::term_node(const Term& term, std::span<const VarId> parameters) const {
  return term.is_constant() ? term.index : parameters[term.index];
}

void Plan::instantiate(StepRecord& step) const {
  const std::vector<Literal>* preconditions = nullptr;
  const std::vector<Literal>* effects = nullptr;
  if (step.kind == StepKind::kPrimitive) {
    const ActionSchema& action = domain().actions[step.schema];
    preconditions = &action.precondition.literals;
    effects = &action.effects;
  } else if (step.kind == StepKind::kEnd) {
    preconditions = &problem().goal.literals;  // over step.args, the goal's variables
  }
  step.literal_nodes.clear();
  step.literals.clear();
  if (preconditions == nullptr) return;
  // Nodes first, spans second: the node vector must not grow once spans
  // point into it.
  std::vector<std::size_t> offsets;
  auto gather = [&](const std::vector<Literal>& literals) {
    for (const Literal& literal : literals) {
      offsets.push_back(step.literal_nodes.size());
      for (const Term& term : literal.atom.args)
        step.literal_nodes.push_back(term_node(term, step.args));
      step.literals.push_back({literal.atom.predicate, literal.positive, {}});
    }
  };
  gather(*preconditions);
  step.precondition_count = static_cast<std::uint32_t>(step.literals.size());
  if (effects != nullptr) gather(*effects);
  for (std::size_t i = 0; i < step.literals.size(); ++i) {
    const std::size_t end = i + 1 < offsets.size() ? offsets[i + 1] : step.literal_nodes.size();
    step.literals[i].args =
        std::span<const VarId>(step.literal_nodes.data() + offsets[i], end - offsets[i]);
  }
}

bool Plan::post_binding(bool equal, VarId a, VarId b, ConstraintOwner owner) {
  // Codesignation refuses, changing nothing, whatever would leave a class
  // unable to denote an object (types, constants, separations).
  const bool posted = equal ? bindings_.codesignate(a, b, owner) : bindings_.separate(a, b, owner);
  if (!posted) return false;
  constraints_.push_back({equal, a, b, owner, true});
  return true;
}

void Plan::rollback(const UndoRecord& undo) {
  order_.undo_to(undo.order_mark);
  bindings_.undo_to(undo.binding_mark);
  constraints_.resize(undo.constraint_count);
  variables_.resize(bindings_.node_count() - bindings_.object_count());
}

// ---- steps ----

std::optional<StepId> Plan::add_primitive_step(ActionId action, std::span<const VarId> bind_to) {
  if (action >= domain().actions.size()) return std::nullopt;
  return add_step(StepKind::kPrimitive, action, bind_to);
}

std::optional<StepId> Plan::add_compound_step(CompoundTaskId task, std::span<const VarId> bind_to) {
  if (task >= domain().tasks.size()) return std::nullopt;
  return add_step(StepKind::kCompound, task, bind_to);
}

std::optional<StepId> Plan::add_step(StepKind kind, std::uint32_t schema,
                                     std::span<const VarId> bind_to) {
  const bool primitive = kind == StepKind::kPrimitive;
  const std::vector<Parameter>& parameters =
      primitive ? domain().actions[schema].parameters : domain().tasks[schema].parameters;
  if (!bind_to.empty() && bind_to.size() != parameters.size()) return std::nullopt;
  for (VarId node : bind_to)
    if (node != kFreshVariable && !valid_node(node)) return std::nullopt;

  UndoRecord undo = begin_record();
  const StepId id = order_.add_node();
  if (id != steps_.size()) throw std::logic_error("OrderGraph did not hand out dense node ids");
  order_.add_edge(kBeginStep, id);
  order_.add_edge(id, kEndStep);

  StepRecord step;
  step.kind = kind;
  step.schema = schema;
  for (std::uint32_t i = 0; i < parameters.size(); ++i) {
    const bool ivar = primitive && std::binary_search(domain().actions[schema].ivars.begin(),
                                                      domain().actions[schema].ivars.end(), i);
    step.args.push_back(bindings_.add_variable(parameters[i].type, ivar));
    variables_.push_back({&parameters[i].type, id, i});
  }
  // A parameter no object fits would make the step's class empty from the
  // start, which no binding could repair.
  bool consistent = std::all_of(step.args.begin(), step.args.end(),
                                [&](VarId v) { return bindings_.domain_size(v) > 0; });
  for (std::size_t i = 0; consistent && i < bind_to.size(); ++i)
    if (bind_to[i] != kFreshVariable)
      consistent = post_binding(true, step.args[i], bind_to[i], step_owner(id));
  if (primitive) {
    for (const Equality& equality : domain().actions[schema].precondition.equalities) {
      if (!consistent) break;
      consistent = post_binding(equality.equal, term_node(equality.lhs, step.args),
                                term_node(equality.rhs, step.args), step_owner(id));
    }
  }
  if (!consistent) {
    rollback(undo);
    return std::nullopt;
  }
  instantiate(step);
  steps_.push_back(std::move(step));
  Event event;
  event.kind = EventKind::kStepAdded;
  event.step = id;
  record(event, std::move(undo));
  return id;
}

bool Plan::remove_step(StepId step) {
  if (!alive(step) || step == kBeginStep || step == kEndStep) return false;
  while (!steps_[step].consumed.empty()) remove_range(steps_[step].consumed.back());
  while (!steps_[step].produced.empty()) remove_range(steps_[step].produced.back());
  withdraw(step_owner(step));
  UndoRecord undo = begin_record();
  order_.remove_node(step);
  steps_[step].alive = false;
  Event event;
  event.kind = EventKind::kStepRemoved;
  event.step = step;
  record(event, std::move(undo));
  return true;
}

bool Plan::set_step_state(StepId step, StepState state) {
  if (!alive(step) || kind(step) != StepKind::kPrimitive || state <= steps_[step].state)
    return false;
  UndoRecord undo = begin_record();
  Event event;
  event.kind = EventKind::kStepStateChanged;
  event.step = step;
  event.old_state = steps_[step].state;
  event.new_state = state;
  steps_[step].state = state;
  if (state == StepState::kExecuting) steps_[step].started_at = events_.size() + 1;
  record(event, std::move(undo));
  return true;
}

std::vector<StepId> Plan::live_steps() const {
  std::vector<StepId> live;
  for (StepId s = 0; s < steps_.size(); ++s)
    if (steps_[s].alive) live.push_back(s);
  return live;
}

// ---- orders ----

bool Plan::add_order(StepId before, StepId after) {
  if (!alive(before) || !alive(after)) return false;
  if (order_.has_edge(before, after)) return true;
  UndoRecord undo = begin_record();
  if (!order_.add_edge(before, after)) return false;
  Event event;
  event.kind = EventKind::kOrderAdded;
  event.step = before;
  event.other_step = after;
  record(event, std::move(undo));
  return true;
}

bool Plan::remove_order(StepId before, StepId after) {
  if (before == kBeginStep || after == kEndStep || !order_.has_edge(before, after)) return false;
  for (RangeId r : steps_[after].consumed)
    if (ranges_[r].range.producer == before) return false;  // the range's own order
  UndoRecord undo = begin_record();
  if (!order_.remove_edge(before, after)) return false;
  Event event;
  event.kind = EventKind::kOrderRemoved;
  event.step = before;
  event.other_step = after;
  record(event, std::move(undo));
  return true;
}

// ---- codesignation ----

bool Plan::codesignate(VarId a, VarId b, ConstraintOwner owner) {
  if (!valid_node(a) || !valid_node(b)) return false;
  UndoRecord undo = begin_record();
  if (!post_binding(true, a, b, owner)) return false;
  Event event;
  event.kind = EventKind::kBindingAdded;
  event.lhs = a;
  event.rhs = b;
  event.owner = owner;
  record(event, std::move(undo));
  return true;
}

bool Plan::separate(VarId a, VarId b, ConstraintOwner owner) {
  if (!valid_node(a) || !valid_node(b)) return false;
  UndoRecord undo = begin_record();
  if (!post_binding(false, a, b, owner)) return false;
  Event event;
  event.kind = EventKind::kSeparationAdded;
  event.lhs = a;
  event.rhs = b;
  event.owner = owner;
  record(event, std::move(undo));
  return true;
}

bool Plan::withdraw(ConstraintOwner owner) {
  if (owner == kNoOwner) return false;
  UndoRecord undo = begin_record();
  for (std::uint32_t i = 0; i < constraints_.size(); ++i)
    if (constraints_[i].live && constraints_[i].owner == owner) undo.withdrawn.push_back(i);
  if (undo.withdrawn.empty()) return false;
  for (std::uint32_t i : undo.withdrawn) constraints_[i].live = false;
  bindings_.withdraw(owner);
  Event event;
  event.kind = EventKind::kBindingsWithdrawn;
  event.owner = owner;
  record(event, std::move(undo));
  return true;
}

bool Plan::settle_ivar(VarId node) {
  UndoRecord undo = begin_record();
  if (!bindings_.settle_ivar(node)) return false;
  Event event;
  event.kind = EventKind::kIvarSettled;
  event.lhs = node;
  record(event, std::move(undo));
  return true;
}

VarId Plan::add_variable(const TypeSpec& type) {
  UndoRecord undo = begin_record();
  const VarId node = bindings_.add_variable(type);
  variables_.push_back({&type, kNoStep, kNoParameter});
  Event event;
  event.kind = EventKind::kVariableAdded;
  event.lhs = node;
  record(event, std::move(undo));
  return node;
}

const TypeSpec* Plan::variable_type(VarId node) const {
  if (node < bindings_.object_count() || !valid_node(node)) return nullptr;
  return variables_[node - bindings_.object_count()].type;
}

std::optional<std::pair<StepId, std::uint32_t>> Plan::variable_origin(VarId node) const {
  if (node < bindings_.object_count() || !valid_node(node)) return std::nullopt;
  const VariableRecord& variable = variables_[node - bindings_.object_count()];
  return std::pair{variable.step, variable.parameter};
}

}  // namespace ipem::blackboard

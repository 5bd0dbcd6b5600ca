#include "solution/network_matcher.h"

#include <algorithm>

namespace ipem::solution {

namespace bb = ipem::blackboard;

namespace {

bool mentions(const bb::Term& term, std::uint32_t parameter) {
  return term.is_parameter() && term.index == parameter;
}

// The unbound parameters a condition depends on; the others need only some
// object of their type.
bool condition_mentions(std::uint32_t parameter, const std::vector<const bb::Equality*>& equalities,
                        const std::vector<bb::Literal>* literals) {
  for (const bb::Equality* e : equalities)
    if (mentions(e->lhs, parameter) || mentions(e->rhs, parameter)) return true;
  if (literals != nullptr)
    for (const bb::Literal& literal : *literals)
      for (const bb::Term& term : literal.atom.args)
        if (mentions(term, parameter)) return true;
  return false;
}

}  // namespace

NetworkMatcher::NetworkMatcher(const MatchContext& context, const NetworkSpec& spec,
                               bb::CompoundTaskId head_task,
                               std::span<const bb::ObjectId> head_args,
                               std::span<const std::size_t> children,
                               std::optional<StateWindow> window, Listing listing)
    : context_(context),
      spec_(spec),
      head_task_(head_task),
      head_args_(head_args),
      children_(children),
      window_(std::move(window)),
      listing_(listing),
      text_(context.task, *spec.parameters) {
  for (const bb::Equality& e : spec.network->constraints) all_equalities_.push_back(&e);
  if (spec.precondition != nullptr)
    for (const bb::Equality& e : spec.precondition->equalities) all_equalities_.push_back(&e);
}

void NetworkMatcher::fail(Stage stage, std::size_t depth, std::string message) {
  // Further means more children matched, then a later stage.
  const std::pair<std::size_t, Stage> key{depth, stage};
  if (gave_up_ || (best_ && key <= *best_)) return;
  best_ = key;
  failure_ = std::move(message);
}

bool NetworkMatcher::bind(Binding& binding, std::uint32_t parameter, bb::ObjectId value) const {
  if (binding[parameter]) return *binding[parameter] == value;
  const std::vector<bb::Object>& objects = context_.task.problem.objects;
  if (value >= objects.size() ||
      !context_.task.domain.fits(objects[value].types, (*spec_.parameters)[parameter].type))
    return false;
  binding[parameter] = value;
  return true;
}

bool NetworkMatcher::unify(Binding& binding, const bb::TaskCall& call,
                           std::span<const bb::ObjectId> args) const {
  if (call.args.size() != args.size()) return false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const bb::Term& term = call.args[i];
    if (term.is_constant() ? term.index != args[i] : !bind(binding, term.index, args[i]))
      return false;
  }
  return true;
}

bool NetworkMatcher::match() {
  Binding binding(spec_.parameters->size());
  if (!match_head(binding)) return false;
  const std::size_t subtasks = spec_.network->subtasks.size();
  if (children_.size() != subtasks) {
    const bool roots = spec_.head == nullptr;
    fail(Stage::kHead, 0,
         spec_.name + " has " + std::to_string(subtasks) + " subtask" + (subtasks == 1 ? "" : "s") +
             ", but " + (roots ? "the plan has " : "the task has ") +
             std::to_string(children_.size()) + (roots ? " root" : " child") +
             (children_.size() == 1 ? "" : (roots ? "s" : "ren")));
    return false;
  }
  subtask_of_child_.assign(children_.size(), 0);
  child_of_subtask_.assign(subtasks, kNoTreeNode);
  // Children with steps first, by their first step: their positions decide
  // the orderings, so their choices are checked at once and rarely undone.
  for (std::size_t c = 0; c < children_.size(); ++c) order_.push_back(c);
  auto& nodes = context_.tree.nodes;
  std::stable_sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) {
    const TreeNode& x = nodes[children_[a]];
    const TreeNode& y = nodes[children_[b]];
    if (x.has_steps != y.has_steps) return x.has_steps;
    return x.has_steps && x.first_step < y.first_step;
  });
  return match_children(0, binding);
}

bool NetworkMatcher::match_head(Binding& binding) {
  if (spec_.head == nullptr) return true;
  const bb::Domain& domain = context_.task.domain;
  const bb::TaskCall& head = *spec_.head;
  if (head.is_primitive() || head.index != head_task_) {
    fail(Stage::kHead, 0,
         spec_.name + " decomposes " +
             (head.index < domain.tasks.size() ? domain.name_of(domain.tasks[head.index])
                                               : std::string("another task")) +
             ", not " + domain.name_of(domain.tasks[head_task_]));
    return false;
  }
  std::string head_text = "(" + domain.name_of(domain.tasks[head.index]);
  for (const bb::Term& term : head.args)
    head_text += " " + text_.term(term, Binding(binding.size()));
  head_text += ")";
  for (std::size_t i = 0; i < head.args.size() && i < head_args_.size(); ++i) {
    const bb::Term& term = head.args[i];
    const bb::ObjectId arg = head_args_[i];
    if (term.is_constant()) {
      if (term.index == arg) continue;
      fail(Stage::kHead, 0,
           "argument " + std::to_string(i + 1) + " is " + object_name(context_.task, arg) +
               ", but the task of " + spec_.name + " is " + head_text);
      return false;
    }
    if (bind(binding, term.index, arg)) continue;
    if (binding[term.index]) {
      fail(Stage::kHead, 0,
           "it is not an instance of " + head_text + ", the task of " + spec_.name);
    } else {
      fail(Stage::kHead, 0,
           "argument " + object_name(context_.task, arg) + " does not fit " +
               text_.parameter(term.index) + " of " + spec_.name);
    }
    return false;
  }
  return true;
}

bool NetworkMatcher::match_children(std::size_t depth, Binding& binding) {
  if (gave_up_) return false;
  if (depth == order_.size()) return check_complete(binding);
  const std::size_t child = order_[depth];
  const TreeNode& node = context_.tree.nodes[children_[child]];
  const std::uint32_t schema = node.primitive ? context_.plan.steps[node.index].action
                                              : context_.plan.decompositions[node.index].task;
  const std::vector<bb::ObjectId>& args = node.primitive
                                              ? context_.plan.steps[node.index].args
                                              : context_.plan.decompositions[node.index].args;
  bool unified = false;
  for (std::uint32_t j = 0; j < spec_.network->subtasks.size(); ++j) {
    const bb::TaskCall& call = spec_.network->subtasks[j].call;
    if (child_of_subtask_[j] != kNoTreeNode || call.is_primitive() != node.primitive ||
        call.index != schema)
      continue;
    Binding extended = binding;
    if (!unify(extended, call, args)) continue;
    unified = true;
    if (++choices_ > kSearchLimit) {
      gave_up_ = true;
      failure_ = "gave up matching the children to the subtasks of " + spec_.name + " after " +
                 std::to_string(kSearchLimit) + " choices";
      return false;
    }
    subtask_of_child_[child] = j;
    child_of_subtask_[j] = child;
    if (auto broken = check_choice(child, j, extended)) {
      fail(broken->first, depth, std::move(broken->second));
    } else if (match_children(depth + 1, extended)) {
      return true;
    }
    child_of_subtask_[j] = kNoTreeNode;
    if (gave_up_) return false;
  }
  if (!unified) {
    const std::string bound = text_.bound_values(binding);
    fail(Stage::kChildren, depth,
         "no subtask of " + spec_.name + " matches " + describe_child(child) +
             (bound.empty() ? "" : " (with " + bound + ")"));
  }
  return false;
}

std::optional<std::pair<NetworkMatcher::Stage, std::string>> NetworkMatcher::check_choice(
    std::size_t child, std::uint32_t subtask, const Binding& binding) const {
  if (auto reason = violated_ground_constraint(binding))
    return std::pair{Stage::kConstraints, std::move(*reason)};
  if (listing_ == Listing::kAsWritten)
    for (const auto& [before, after] : spec_.network->orderings)
      if (before == subtask || after == subtask)
        if (auto reason = listing_violation(before, after))
          return std::pair{Stage::kOrdering, std::move(*reason)};
  if (!window_) return std::nullopt;
  for (const auto& [before, after] : spec_.network->orderings) {
    if (before != subtask && after != subtask) continue;
    const std::uint32_t other = before == subtask ? after : before;
    if (child_of_subtask_[other] == kNoTreeNode) continue;
    if (auto reason = ordering_violation(before, after))
      return std::pair{Stage::kOrdering, std::move(*reason)};
  }
  const std::size_t node = children_[child];
  if (context_.tree.nodes[node].has_steps) return std::nullopt;
  const auto [first, last] = empty_window(subtask);
  for (std::size_t state = first; state <= last; state = context_.next_candidate(node, state))
    if (context_.fits_at(node, state)) return std::nullopt;
  return std::pair{Stage::kPlacement, no_state_message(child, first, last)};
}

bool NetworkMatcher::check_complete(Binding& binding) {
  std::vector<std::uint32_t> free;
  for (std::uint32_t p = 0; p < binding.size(); ++p)
    if (!binding[p]) free.push_back(p);
  if (auto reason = check_constraints(binding, free)) {
    fail(Stage::kConstraints, children_.size(), std::move(*reason));
    return false;
  }
  if (!window_) return true;
  if (auto reason = check_orderings()) {
    fail(Stage::kOrdering, children_.size(), std::move(*reason));
    return false;
  }
  if (auto reason = check_precondition(binding, free)) {
    fail(Stage::kPrecondition, children_.size(), std::move(*reason));
    return false;
  }
  if (auto reason = check_placement()) {
    fail(Stage::kPlacement, children_.size(), std::move(*reason));
    return false;
  }
  return true;
}

bool NetworkMatcher::holds_where_ground(const Binding& binding,
                                        const std::vector<const bb::Equality*>& equalities,
                                        const std::vector<bb::Literal>* literals,
                                        std::size_t state) const {
  for (const bb::Equality* e : equalities) {
    const auto lhs = ground_term(e->lhs, binding);
    const auto rhs = ground_term(e->rhs, binding);
    if (lhs && rhs && (*lhs == *rhs) != e->equal) return false;
  }
  if (literals != nullptr)
    for (const bb::Literal& literal : *literals)
      if (const auto atom = ground_atom(literal.atom, binding))
        if (context_.states.holds_at(*atom, state) != literal.positive) return false;
  return true;
}

bool NetworkMatcher::find_free_values(Binding& binding, const std::vector<std::uint32_t>& free,
                                      std::size_t k,
                                      const std::vector<const bb::Equality*>& equalities,
                                      const std::vector<bb::Literal>* literals,
                                      std::size_t state) const {
  if (!holds_where_ground(binding, equalities, literals, state)) return false;
  if (k == free.size()) return true;
  const std::uint32_t p = free[k];
  const bool relevant = condition_mentions(p, equalities, literals);
  const std::vector<bb::Object>& objects = context_.task.problem.objects;
  for (bb::ObjectId o = 0; o < objects.size(); ++o) {
    if (!context_.task.domain.fits(objects[o].types, (*spec_.parameters)[p].type)) continue;
    if (!relevant) return find_free_values(binding, free, k + 1, equalities, literals, state);
    binding[p] = o;
    const bool found = find_free_values(binding, free, k + 1, equalities, literals, state);
    binding[p] = std::nullopt;
    if (found) return true;
  }
  return false;
}

std::optional<std::string> NetworkMatcher::violated_ground_constraint(
    const Binding& binding) const {
  auto violated = [&](const bb::Equality& e) {
    const auto lhs = ground_term(e.lhs, binding);
    const auto rhs = ground_term(e.rhs, binding);
    return lhs && rhs && (*lhs == *rhs) != e.equal;
  };
  for (const bb::Equality& e : spec_.network->constraints)
    if (violated(e))
      return "constraint " + text_.equality(e, binding) + " of " + spec_.name + " does not hold";
  if (spec_.precondition != nullptr)
    for (const bb::Equality& e : spec_.precondition->equalities)
      if (violated(e))
        return "precondition " + text_.equality(e, binding) + " of " + spec_.name +
               " does not hold";
  return std::nullopt;
}

std::optional<std::string> NetworkMatcher::check_constraints(
    Binding& binding, const std::vector<std::uint32_t>& free) const {
  if (auto reason = violated_ground_constraint(binding)) return reason;
  if (free.empty() || find_free_values(binding, free, 0, all_equalities_, nullptr, 0))
    return std::nullopt;
  return "no value of " + text_.parameter_list(free) + " satisfies the types and constraints of " +
         spec_.name;
}

std::optional<std::string> NetworkMatcher::ordering_violation(std::uint32_t before,
                                                              std::uint32_t after) const {
  const std::size_t a = child_of_subtask_[before];
  const std::size_t b = child_of_subtask_[after];
  if (a == kNoTreeNode || b == kNoTreeNode) return std::nullopt;
  const TreeNode& first = context_.tree.nodes[children_[a]];
  const TreeNode& second = context_.tree.nodes[children_[b]];
  if (!first.has_steps || !second.has_steps || first.last_step < second.first_step)
    return std::nullopt;
  return "ordering (< " + subtask_name(before) + " " + subtask_name(after) + ") of " + spec_.name +
         " is violated: " + describe_child(a) + " ends at step " +
         std::to_string(first.last_step + 1) + ", but " + describe_child(b) + " starts at step " +
         std::to_string(second.first_step + 1);
}

std::optional<std::string> NetworkMatcher::listing_violation(std::uint32_t before,
                                                             std::uint32_t after) const {
  const std::size_t a = child_of_subtask_[before];
  const std::size_t b = child_of_subtask_[after];
  // Children are indices into the written order.
  if (a == kNoTreeNode || b == kNoTreeNode || a < b) return std::nullopt;
  return describe_child(b) + " is written before " + describe_child(a) + ", but " + spec_.name +
         " orders (< " + subtask_name(before) + " " + subtask_name(after) + ")";
}

std::optional<std::string> NetworkMatcher::check_orderings() const {
  for (const auto& [before, after] : spec_.network->orderings)
    if (auto reason = ordering_violation(before, after)) return reason;
  return std::nullopt;
}

std::optional<std::string> NetworkMatcher::check_precondition(
    Binding& binding, const std::vector<std::uint32_t>& free) const {
  if (spec_.precondition == nullptr || spec_.precondition->literals.empty()) return std::nullopt;
  const std::vector<bb::Literal>& literals = spec_.precondition->literals;
  const std::size_t state = window_->first;
  std::vector<std::uint32_t> relevant;
  for (std::uint32_t p : free)
    if (condition_mentions(p, all_equalities_, &literals)) relevant.push_back(p);
  if (relevant.empty()) {
    for (const bb::Literal& literal : literals)
      if (const auto atom = ground_atom(literal.atom, binding))
        if (context_.states.holds_at(*atom, state) != literal.positive)
          return "precondition " + text_.literal(literal, binding) + " of " + spec_.name +
                 " does not hold " + window_->precondition_phrase;
    return std::nullopt;
  }
  if (find_free_values(binding, free, 0, all_equalities_, &literals, state)) return std::nullopt;
  return "the precondition of " + spec_.name + " holds " + window_->precondition_phrase +
         " for no value of " + text_.parameter_list(relevant);
}

std::pair<std::size_t, std::size_t> NetworkMatcher::empty_window(std::uint32_t subtask) const {
  std::size_t first = window_->first;
  std::size_t last = window_->last;
  for (const auto& [before, after] : spec_.network->orderings) {
    const std::uint32_t other = before == subtask ? after : before;
    if ((before != subtask && after != subtask) || child_of_subtask_[other] == kNoTreeNode)
      continue;
    const TreeNode& sibling = context_.tree.nodes[children_[child_of_subtask_[other]]];
    if (!sibling.has_steps) continue;
    if (after == subtask) first = std::max(first, sibling.last_step + 1);
    if (before == subtask) last = std::min(last, sibling.first_step);
  }
  return {first, last};
}

std::string NetworkMatcher::no_state_message(std::size_t child, std::size_t first,
                                             std::size_t last) const {
  const std::string who = describe_child(child);
  if (first > last)
    return who + " has no steps, and the orderings of " + spec_.name +
           " leave it no state (the earliest allowed is " + state_name(first) + ", the latest " +
           state_name(last) + ")";
  const std::string where =
      first == last ? "does not fit in " + state_name(first)
                    : "fits in no state from " + state_name(first) + " to " + state_name(last);
  return who + " has no steps and " + where + ": " + context_.why_not_at(children_[child], first);
}

// Children without steps take a state each: after every sibling ordered
// before them, before every sibling ordered after them, within the window.
// Taking the earliest state that fits, in an order that respects the
// orderings among them, never rules out a placement of a later one, so the
// greedy choice is complete.
std::optional<std::string> NetworkMatcher::check_placement() const {
  const bb::TaskNetwork& network = *spec_.network;
  const std::size_t n = network.subtasks.size();
  auto has_steps = [&](std::size_t subtask) {
    return context_.tree.nodes[children_[child_of_subtask_[subtask]]].has_steps;
  };
  std::vector<std::size_t> earliest(n, 0);  // from empty predecessors' states
  std::vector<std::size_t> waiting(n, 0);
  for (const auto& [before, after] : network.orderings)
    if (!has_steps(before) && !has_steps(after)) ++waiting[after];
  std::vector<std::size_t> ready;
  for (std::size_t s = 0; s < n; ++s)
    if (!has_steps(s) && waiting[s] == 0) ready.push_back(s);
  for (std::size_t next = 0; next < ready.size(); ++next) {
    const auto s = static_cast<std::uint32_t>(ready[next]);
    const std::size_t child = child_of_subtask_[s];
    auto [first, last] = empty_window(s);
    first = std::max(first, earliest[s]);
    std::optional<std::size_t> chosen;
    for (std::size_t state = first; state <= last && !chosen;
         state = context_.next_candidate(children_[child], state))
      if (context_.fits_at(children_[child], state)) chosen = state;
    if (!chosen) return no_state_message(child, first, last);
    for (const auto& [before, after] : network.orderings) {
      if (before != s || has_steps(after)) continue;
      earliest[after] = std::max(earliest[after], *chosen);
      if (--waiting[after] == 0) ready.push_back(after);
    }
  }
  return std::nullopt;
}

std::string NetworkMatcher::describe_child(std::size_t child) const {
  return describe_node(context_.task, context_.plan, context_.tree.nodes[children_[child]]);
}

std::string NetworkMatcher::subtask_name(std::uint32_t subtask) const {
  return context_.task.domain.symbols.name(spec_.network->subtasks[subtask].id);
}

}  // namespace ipem::solution

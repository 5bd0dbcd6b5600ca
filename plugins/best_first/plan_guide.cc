#include "plugins/best_first/plan_guide.h"

#include <algorithm>
#include <map>
#include <utility>

#include "blackboard/ground_literal.h"
#include "blackboard/method_preconditions.h"
#include "plugins/common/grounding.h"

namespace ipem::plugins::best_first {

namespace bb = ipem::blackboard;

namespace {

// The achiever of a precondition literal in the state the sequence has
// reached: the last step that added a positive literal's atom (0 while it
// holds from the start), the last step that deleted a negative literal's
// atom (0 while it was false from the start).
std::uint32_t achiever_of(const bb::GroundAtom& atom, bool positive,
                          const std::map<bb::GroundAtom, std::uint32_t>& last_adder,
                          const std::map<bb::GroundAtom, std::uint32_t>& last_deleter) {
  const auto& last = positive ? last_adder : last_deleter;
  const auto it = last.find(atom);
  return it == last.end() ? 0 : it->second;
}

}  // namespace

PlanGuide::PlanGuide(const bb::Plan& plan, std::vector<guides::GroundStep> sequence,
                     std::vector<bb::ObjectId> goal_binding)
    : sequence_(std::move(sequence)), goal_binding_(std::move(goal_binding)) {
  compute_achievers(plan);
  compute_needed();
}

PlanGuide::PlanGuide(const bb::Plan& plan, AdaptedSequence adapted)
    : sequence_(std::move(adapted.steps)),
      adapted_(true),
      repair_(adapted.repair),
      dropped_(std::move(adapted.dropped)),
      adapted_goals_(std::move(adapted.goals)) {
  kept_.assign(sequence_.size() + 2, bb::kNoStep);
  kept_position_.assign(plan.step_count(), -1);
  for (std::size_t i = 0; i < adapted.plan_steps.size(); ++i) {
    kept_[i + 1] = adapted.plan_steps[i];
    if (kept_[i + 1] < kept_position_.size())
      kept_position_[kept_[i + 1]] = static_cast<std::int64_t>(i + 1);
  }
  compute_achievers(plan);
  compute_needed();
}

bool PlanGuide::old_range_agrees(const bb::Plan& plan, bb::RangeId id) const {
  if (!adapted_ || !plan.range_alive(id)) return true;
  const bb::Range& range = plan.range(id);
  const auto position = [&](bb::StepId step) -> std::int64_t {
    if (step == bb::kBeginStep) return 0;
    if (step == bb::kEndStep) return static_cast<std::int64_t>(sequence_.size() + 1);
    return step < kept_position_.size() ? kept_position_[step] : -1;
  };
  const std::int64_t consumer = position(range.consumer);
  if (consumer < 0) return true;  // a dropped consumer: the range goes with it
  const auto index = static_cast<std::uint32_t>(consumer);
  if (range.precondition >= achiever_begin_[index + 1] - achiever_begin_[index]) return false;
  return position(range.producer) == achiever(index, range.precondition);
}

std::optional<PlanGuide::Support> PlanGuide::support_of(const bb::Plan& plan, bb::StepId consumer,
                                                        std::uint32_t index) const {
  if (hierarchical_ || !match(plan).follows) return std::nullopt;
  const std::int64_t position = consumer == bb::kEndStep
                                    ? static_cast<std::int64_t>(sequence_.size() + 1)
                                    : position_of(consumer);
  if (position < 1) return std::nullopt;
  const auto at = static_cast<std::uint32_t>(position);
  if (index >= achiever_begin_[at + 1] - achiever_begin_[at]) return std::nullopt;
  const std::uint32_t achieved_by = achiever(at, index);
  Support support;
  if (achieved_by == 0) {
    support.producer = bb::kBeginStep;
    return support;
  }
  for (bb::StepId s = 2; s < plan.step_count(); ++s)
    if (plan.alive(s) && position_of(s) == static_cast<std::int64_t>(achieved_by)) {
      support.producer = s;
      return support;
    }
  support.action = sequence_[achieved_by - 1].action;
  return support;
}

void PlanGuide::compute_needed() {
  // The steps END needs: the closure of its achievers.
  const std::size_t n = sequence_.size();
  needed_step_.assign(n + 2, false);
  std::vector<std::uint32_t> stack{static_cast<std::uint32_t>(n + 1)};
  while (!stack.empty()) {
    const std::uint32_t step = stack.back();
    stack.pop_back();
    for (std::uint32_t k = achiever_begin_[step]; k < achiever_begin_[step + 1]; ++k) {
      const std::uint32_t producer = achievers_[k];
      if (producer == 0 || needed_step_[producer]) continue;
      needed_step_[producer] = true;
      ++needed_;
      stack.push_back(producer);
    }
  }
}

PlanGuide::PlanGuide(const bb::Plan& plan, guides::HtnSearchResult decomposition)
    : hierarchical_(true),
      nodes_(std::move(decomposition.nodes)),
      roots_(std::move(decomposition.roots)) {
  const bb::Domain& domain = plan.domain();
  for (const std::uint32_t node : decomposition.sequence)
    sequence_.push_back({nodes_[node].index, nodes_[node].args});
  compute_achievers(plan);
  // All of a decomposition is needed: every compound task is expanded once
  // and every real primitive step stays.
  for (const guides::DecompositionNode& node : nodes_)
    needed_ += !node.primitive || !blackboard::is_synthetic_action(domain, node.index);
}

void PlanGuide::compute_achievers(const bb::Plan& plan) {
  const bb::Domain& domain = plan.domain();
  const std::size_t n = sequence_.size();
  std::map<bb::GroundAtom, std::uint32_t> last_adder, last_deleter;
  for (bb::CwdFactId fact = 0; fact < plan.cwd_slot_count(); ++fact)
    if (plan.cwd_fact_alive(fact)) last_adder.emplace(plan.cwd_fact(fact), 0);

  bb::GroundAtom atom;
  achiever_begin_.assign(2, 0);  // BEGIN has no preconditions
  for (std::size_t i = 0; i < n; ++i) {
    const auto guide_step = static_cast<std::uint32_t>(i + 1);
    const bb::ActionSchema& action = domain.actions[sequence_[i].action];
    for (const bb::Literal& literal : action.precondition.literals) {
      common::ground_atom(literal.atom, sequence_[i].binding, atom);
      achievers_.push_back(achiever_of(atom, literal.positive, last_adder, last_deleter));
    }
    achiever_begin_.push_back(static_cast<std::uint32_t>(achievers_.size()));
    // PDDL's semantics: deletes first, so an action that deletes and adds an
    // atom leaves it true.
    for (const bool positive : {false, true})
      for (const bb::Literal& effect : action.effects) {
        if (effect.positive != positive) continue;
        common::ground_atom(effect.atom, sequence_[i].binding, atom);
        if (positive) {
          last_adder[atom] = guide_step;
        } else {
          last_adder.erase(atom);
          last_deleter[atom] = guide_step;
        }
      }
  }
  // END's preconditions are the goals, in the order the plan lists them.
  if (!adapted_goals_.empty()) {
    for (const guides::GroundGoal& goal : adapted_goals_)
      achievers_.push_back(achiever_of(goal.atom, goal.positive, last_adder, last_deleter));
  } else if (goal_binding_.empty()) {
    const bb::Codesignation& bindings = plan.bindings();
    for (const bb::PlanLiteral& goal : plan.preconditions(bb::kEndStep)) {
      atom.predicate = goal.predicate;
      atom.args.clear();
      for (const bb::VarId arg : goal.args) atom.args.push_back(bindings.value(arg).value_or(0));
      achievers_.push_back(achiever_of(atom, goal.positive, last_adder, last_deleter));
    }
  } else {
    // The goal's instance the sequence reaches (END's literals are the
    // problem's, in order, over END's arguments).
    for (const bb::Literal& goal : plan.problem().goal.literals) {
      common::ground_atom(goal.atom, goal_binding_, atom);
      achievers_.push_back(achiever_of(atom, goal.positive, last_adder, last_deleter));
    }
  }
  achiever_begin_.push_back(static_cast<std::uint32_t>(achievers_.size()));
}

bool PlanGuide::can_denote(const bb::Plan& plan, bb::StepId step,
                           std::span<const bb::ObjectId> objects) const {
  const std::span<const bb::VarId> args = plan.args(step);
  if (args.size() != objects.size()) return false;
  const bb::Codesignation& bindings = plan.bindings();
  for (std::size_t q = 0; q < args.size(); ++q) {
    if (!bindings.can_denote(args[q], objects[q])) return false;
    for (std::size_t r = q + 1; r < args.size(); ++r) {
      const bool same_object = objects[q] == objects[r];
      if (!same_object && bindings.find(args[q]) == bindings.find(args[r])) return false;
      if (same_object && bindings.separated(args[q], args[r])) return false;
    }
  }
  return true;
}

bool PlanGuide::can_stand_for(const bb::Plan& plan, bb::StepId step,
                              std::uint32_t guide_step) const {
  const guides::GroundStep& ground = sequence_[guide_step - 1];
  return plan.kind(step) == bb::StepKind::kPrimitive && plan.schema(step) == ground.action &&
         can_denote(plan, step, ground.binding);
}

bool PlanGuide::match_hierarchy(const bb::Plan& plan, std::size_t& matched) const {
  const std::span<const bb::StepId> network = plan.network_steps();
  if (network.size() != roots_.size()) return false;
  node_stack_.clear();
  for (std::size_t i = 0; i < network.size(); ++i) node_stack_.emplace_back(network[i], roots_[i]);
  const bb::Domain& domain = plan.domain();
  while (!node_stack_.empty()) {
    const auto [step, node_id] = node_stack_.back();
    node_stack_.pop_back();
    const guides::DecompositionNode& node = nodes_[node_id];
    if (step >= plan.step_count() || plan.schema(step) != node.index) return false;
    if (node.primitive) {
      if (plan.kind(step) != bb::StepKind::kPrimitive || !can_denote(plan, step, node.args))
        return false;
      index_of_step_[step] = node.position + 1;
      matched += !blackboard::is_synthetic_action(domain, node.index);
      continue;
    }
    if (plan.kind(step) != bb::StepKind::kCompound) return false;
    if (!plan.expanded(step)) {
      if (!can_denote(plan, step, node.args)) return false;
      continue;
    }
    if (plan.expansion_method(step) != node.method) return false;
    const std::span<const bb::StepId> children = plan.children(step);
    if (children.size() != node.children.size()) return false;
    ++matched;
    for (std::size_t k = 0; k < children.size(); ++k)
      node_stack_.emplace_back(children[k], node.children[k]);
  }
  return true;
}

bool PlanGuide::links_and_orders_agree(const bb::Plan& plan) const {
  const bb::Domain& domain = plan.domain();
  std::vector<bb::StepId>& mapped = worklist_;
  mapped.clear();
  for (bb::StepId s = 1; s < plan.step_count(); ++s) {
    if (!plan.alive(s) || index_of_step_[s] < 0) continue;
    const bool end = s == bb::kEndStep;
    if (!end && blackboard::is_synthetic_action(domain, plan.schema(s))) continue;
    if (!end) mapped.push_back(s);
    const auto index = static_cast<std::uint32_t>(index_of_step_[s]);
    const std::uint32_t precondition_count = achiever_begin_[index + 1] - achiever_begin_[index];
    for (const bb::RangeId id : plan.ranges_consumed_by(s)) {
      if (!plan.range_alive(id)) continue;
      const bb::Range& range = plan.range(id);
      if (range.precondition >= precondition_count) return false;
      const std::uint32_t expected = achiever(index, range.precondition);
      if (range.producer == bb::kBeginStep) {
        if (expected != 0) return false;
      } else if (index_of_step_[range.producer] != expected) {
        return false;
      }
    }
  }
  return orders_agree(plan, mapped);
}

bool PlanGuide::orders_agree(const bb::Plan& plan, std::span<const bb::StepId> mapped) const {
  // From the last guide step down: no step met so far (a later one) may be
  // necessarily before the next, one word-parallel test per step.
  by_position_.assign(mapped.begin(), mapped.end());
  std::sort(by_position_.begin(), by_position_.end(),
            [&](bb::StepId a, bb::StepId b) { return index_of_step_[a] > index_of_step_[b]; });
  const bb::OrderGraph& orders = plan.orders();
  later_.assign((orders.node_count() + 63) / 64, 0);
  for (const bb::StepId step : by_position_) {
    const std::span<const std::uint64_t> before = orders.predecessor_bits(step);
    for (std::size_t w = 0; w < before.size(); ++w)
      if ((before[w] & later_[w]) != 0) return false;
    later_[step >> 6] |= std::uint64_t{1} << (step & 63);
  }
  return true;
}

PlanGuide::Match PlanGuide::match_adapted(const bb::Plan& plan) const {
  Match result;
  const std::size_t n = sequence_.size();
  const bb::Domain& domain = plan.domain();
  // END stands for the goals as the sequence reaches them.
  const std::span<const bb::PlanLiteral> goals = plan.preconditions(bb::kEndStep);
  if (!adapted_goals_.empty()) {
    if (adapted_goals_.size() != goals.size()) return Match{};
    for (std::size_t g = 0; g < goals.size(); ++g)
      for (std::size_t q = 0; q < goals[g].args.size(); ++q)
        if (!plan.bindings().can_denote(goals[g].args[q], adapted_goals_[g].atom.args[q]))
          return Match{};
  }
  guide_step_used_.assign(n + 2, false);
  std::vector<bb::StepId>& mapped = worklist_;
  mapped.clear();
  // The kept steps stand for their guide steps by identity. One that has
  // timed out, or was excised after it did, has done its part; one that is
  // gone otherwise leaves its guide step to a new step.
  for (std::uint32_t i = 1; i <= n; ++i) {
    const bb::StepId s = kept_[i];
    if (s == bb::kNoStep || s >= plan.step_count()) continue;
    if (plan.state(s) == bb::StepState::kTimedOut) {
      guide_step_used_[i] = true;
      result.matched += needed_step_[i];
      if (plan.alive(s)) index_of_step_[s] = i;
      continue;
    }
    if (!plan.alive(s)) continue;
    if (!can_stand_for(plan, s, i)) return Match{};
    index_of_step_[s] = i;
    guide_step_used_[i] = true;
    result.matched += needed_step_[i];
    mapped.push_back(s);
  }
  // Ranges: a new step takes its guide step from the range it supports; a
  // range the guide gives another producer is work to undo if the world
  // changed after it was made, and leaves the guide if it was made since.
  std::vector<bb::StepId> frontier(mapped.begin(), mapped.end());
  frontier.push_back(bb::kEndStep);
  while (!frontier.empty()) {
    const bb::StepId consumer = frontier.back();
    frontier.pop_back();
    if (plan.state(consumer) == bb::StepState::kTimedOut) continue;
    const auto consumer_index = static_cast<std::uint32_t>(index_of_step_[consumer]);
    const std::uint32_t precondition_count =
        achiever_begin_[consumer_index + 1] - achiever_begin_[consumer_index];
    for (const bb::RangeId id : plan.ranges_consumed_by(consumer)) {
      if (!plan.range_alive(id)) continue;
      const bb::Range& range = plan.range(id);
      if (range.precondition >= precondition_count) return Match{};
      const std::uint32_t expected = achiever(consumer_index, range.precondition);
      const bb::StepId producer = range.producer;
      bool agrees = false;
      if (producer == bb::kBeginStep) {
        agrees = expected == 0;
      } else if (index_of_step_[producer] >= 0) {
        agrees = index_of_step_[producer] == expected;
      } else if (expected != 0 && !guide_step_used_[expected] &&
                 !std::binary_search(dropped_.begin(), dropped_.end(), producer) &&
                 plan.state(producer) == bb::StepState::kUnexecuted &&
                 can_stand_for(plan, producer, expected)) {
        index_of_step_[producer] = expected;
        guide_step_used_[expected] = true;
        result.matched += needed_step_[expected];
        mapped.push_back(producer);
        frontier.push_back(producer);
        agrees = true;
      }
      if (agrees) continue;
      if (!plan.made_before_world_change(id)) return Match{};
      ++result.to_undo;
    }
  }
  // Every other real step must be one the adaptation dropped, still to go.
  for (bb::StepId s = 2; s < plan.step_count(); ++s) {
    if (!plan.alive(s) || index_of_step_[s] >= 0 || plan.kind(s) != bb::StepKind::kPrimitive ||
        plan.state(s) == bb::StepState::kTimedOut ||
        blackboard::is_synthetic_action(domain, plan.schema(s)))
      continue;
    if (!std::binary_search(dropped_.begin(), dropped_.end(), s)) return Match{};
    ++result.to_undo;
  }
  if (!orders_agree(plan, mapped)) return Match{};
  result.follows = true;
  return result;
}

PlanGuide::Match PlanGuide::match(const bb::Plan& plan) const {
  Match result;
  const std::size_t end_index = sequence_.size() + 1;
  index_of_step_.assign(plan.step_count(), -1);
  index_of_step_[bb::kBeginStep] = 0;
  index_of_step_[bb::kEndStep] = static_cast<std::int64_t>(end_index);
  if (adapted_) return match_adapted(plan);
  if (hierarchical_) {
    std::size_t matched = 0;
    if (!match_hierarchy(plan, matched)) return result;
    // Every live step must have been reached from the initial network.
    for (bb::StepId s = 2; s < plan.step_count(); ++s)
      if (plan.alive(s) && index_of_step_[s] < 0 && plan.kind(s) == bb::StepKind::kPrimitive &&
          !blackboard::is_synthetic_action(plan.domain(), plan.schema(s)))
        return result;
    if (!links_and_orders_agree(plan)) return result;
    result.follows = true;
    result.matched = matched;
    return result;
  }
  // END stands for the goal instance the guide reaches.
  if (!goal_binding_.empty() && !can_denote(plan, bb::kEndStep, goal_binding_)) return result;
  guide_step_used_.assign(end_index + 1, false);
  worklist_.assign(1, bb::kEndStep);

  // Steps take their guide step from the ranges they support, END first.
  while (!worklist_.empty()) {
    const bb::StepId consumer = worklist_.back();
    worklist_.pop_back();
    const auto consumer_index = static_cast<std::uint32_t>(index_of_step_[consumer]);
    const std::uint32_t precondition_count =
        achiever_begin_[consumer_index + 1] - achiever_begin_[consumer_index];
    for (const bb::RangeId id : plan.ranges_consumed_by(consumer)) {
      if (!plan.range_alive(id)) continue;
      const bb::Range& range = plan.range(id);
      if (range.precondition >= precondition_count) return result;
      const std::uint32_t expected = achiever(consumer_index, range.precondition);
      const bb::StepId producer = range.producer;
      if (producer == bb::kBeginStep || expected == 0) {
        if (producer != bb::kBeginStep || expected != 0) return result;
        continue;
      }
      if (index_of_step_[producer] >= 0) {
        if (index_of_step_[producer] != expected) return result;
        continue;
      }
      if (guide_step_used_[expected] || !can_stand_for(plan, producer, expected)) return result;
      index_of_step_[producer] = expected;
      guide_step_used_[expected] = true;
      ++result.matched;
      worklist_.push_back(producer);
    }
  }

  // Every real step must stand for a guide step, in the guide's order.
  const bb::Domain& domain = plan.domain();
  std::vector<bb::StepId>& mapped = worklist_;
  for (bb::StepId s = 2; s < plan.step_count(); ++s) {
    if (!plan.alive(s) || plan.kind(s) != bb::StepKind::kPrimitive ||
        blackboard::is_synthetic_action(domain, plan.schema(s)))
      continue;
    if (index_of_step_[s] < 0) return result;
    mapped.push_back(s);
  }
  if (!orders_agree(plan, mapped)) return result;
  worklist_.clear();
  result.follows = true;
  return result;
}

std::optional<std::vector<guides::GroundGoal>> ground_goals(const bb::Plan& plan) {
  std::vector<guides::GroundGoal> goals;
  for (const bb::PlanLiteral& goal : plan.preconditions(bb::kEndStep)) {
    std::optional<bb::GroundAtom> atom = bb::ground_literal(plan, goal);
    if (!atom) return std::nullopt;
    goals.push_back({std::move(*atom), goal.positive});
  }
  return goals;
}

std::optional<PlanGuide> make_plan_guide(const bb::Plan& plan,
                                         const guides::ForwardSearchLimits& limits) {
  std::vector<bb::GroundAtom> state;
  for (bb::CwdFactId fact = 0; fact < plan.cwd_slot_count(); ++fact)
    if (plan.cwd_fact_alive(fact)) state.push_back(plan.cwd_fact(fact));
  const bb::Problem& problem = plan.problem();
  if (!problem.goal_parameters.empty()) {
    // The goal's own variables, not END's current bindings: the guide is
    // kept for every plan with this CWD, whatever each binds END to.
    if (problem.has_htn) return std::nullopt;
    const guides::LiftedGoal goal{problem.goal_parameters, &problem.goal};
    guides::ForwardSearchResult found = guides::forward_search(plan.task(), state, goal, limits);
    if (found.outcome != guides::ForwardSearchResult::Outcome::kFound) return std::nullopt;
    return PlanGuide(plan, std::move(found.plan), std::move(found.goal_binding));
  }
  const std::optional<std::vector<guides::GroundGoal>> goals = ground_goals(plan);
  if (!goals) return std::nullopt;
  if (plan.problem().has_htn) {
    guides::HtnSearchResult found = guides::htn_search(plan.task(), state, *goals, limits);
    if (found.outcome != guides::ForwardSearchResult::Outcome::kFound) return std::nullopt;
    return PlanGuide(plan, std::move(found));
  }
  guides::ForwardSearchResult found = guides::forward_search(plan.task(), state, *goals, limits);
  if (found.outcome != guides::ForwardSearchResult::Outcome::kFound) return std::nullopt;
  return PlanGuide(plan, std::move(found.plan));
}

}  // namespace ipem::plugins::best_first

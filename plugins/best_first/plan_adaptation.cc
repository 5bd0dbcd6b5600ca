#include "plugins/best_first/plan_adaptation.h"

#include <algorithm>
#include <limits>
#include <tuple>
#include <unordered_map>
#include <utility>

#include "plugins/common/method_preconditions.h"

namespace ipem::plugins::best_first {

namespace bb = ipem::blackboard;
namespace gs = ipem::plugins::common::ground;
using common::GroundStep;

namespace {

bool still_to_come(const bb::Plan& plan, bb::StepId s) {
  return plan.alive(s) && plan.kind(s) == bb::StepKind::kPrimitive &&
         (plan.state(s) == bb::StepState::kUnexecuted ||
          plan.state(s) == bb::StepState::kExecuting) &&
         !common::is_synthetic_action(plan.domain(), plan.schema(s));
}

// The plan's steps still to come, in an order the plan's orderings allow,
// each with one object per argument.
struct Remaining {
  std::vector<bb::StepId> steps;
  std::vector<GroundStep> ground;
  std::size_t executing = 0;  // the first `executing` steps are in execution
};

std::optional<Remaining> remaining_steps(const bb::Plan& plan,
                                         std::span<const std::vector<bb::ObjectId>> hint,
                                         std::span<const std::int64_t> order_hint) {
  std::vector<bb::StepId> steps;
  for (bb::StepId s = 2; s < plan.step_count(); ++s) {
    if (plan.alive(s) && plan.kind(s) == bb::StepKind::kCompound) return std::nullopt;
    if (still_to_come(plan, s)) steps.push_back(s);
  }
  const std::size_t n = steps.size();
  // Kahn's algorithm on "necessarily before": executing steps first, then
  // the order the old guide had, then step ids.
  const auto key = [&](std::size_t i) {
    const bb::StepId s = steps[i];
    const std::int64_t position = s < order_hint.size() && order_hint[s] >= 0
                                      ? order_hint[s]
                                      : std::numeric_limits<std::int64_t>::max();
    return std::make_tuple(plan.state(s) == bb::StepState::kExecuting ? 0 : 1, position, s);
  };
  std::vector<std::size_t> waiting(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      if (i != j && plan.necessarily_before(steps[j], steps[i])) ++waiting[i];
  std::vector<bool> placed(n, false);
  Remaining out;
  for (std::size_t round = 0; round < n; ++round) {
    std::size_t best = n;
    for (std::size_t i = 0; i < n; ++i)
      if (!placed[i] && waiting[i] == 0 && (best == n || key(i) < key(best))) best = i;
    if (best == n) return std::nullopt;  // a cycle: not a well-formed plan
    placed[best] = true;
    out.steps.push_back(steps[best]);
    for (std::size_t i = 0; i < n; ++i)
      if (!placed[i] && plan.necessarily_before(steps[best], steps[i])) --waiting[i];
  }
  for (const bb::StepId s : out.steps) out.executing += plan.state(s) == bb::StepState::kExecuting;

  // One object per argument: what the bindings say, else the guide's
  // object, else the first object the class may denote, keeping classes
  // apart that must differ.
  const bb::Codesignation& bindings = plan.bindings();
  std::unordered_map<bb::VarId, bb::ObjectId> chosen;  // class root -> object
  const auto clashes = [&](bb::VarId root, bb::ObjectId object) {
    for (const auto& [other, value] : chosen)
      if (value == object && other != root && bindings.separated(root, other)) return true;
    return false;
  };
  for (const bb::StepId s : out.steps) {
    GroundStep ground{plan.schema(s), {}};
    const std::span<const bb::VarId> args = plan.args(s);
    for (std::size_t q = 0; q < args.size(); ++q) {
      if (const std::optional<bb::ObjectId> value = bindings.value(args[q])) {
        ground.binding.push_back(*value);
        continue;
      }
      const bb::VarId root = bindings.find(args[q]);
      if (const auto it = chosen.find(root); it != chosen.end()) {
        ground.binding.push_back(it->second);
        continue;
      }
      std::optional<bb::ObjectId> pick;
      if (s < hint.size() && q < hint[s].size() && bindings.can_denote(args[q], hint[s][q]) &&
          !clashes(root, hint[s][q]))
        pick = hint[s][q];
      if (!pick)
        for (const bb::ObjectId object : bindings.domain(args[q]))
          if (!clashes(root, object)) {
            pick = object;
            break;
          }
      if (!pick) return std::nullopt;
      chosen.emplace(root, *pick);
      ground.binding.push_back(*pick);
    }
    out.ground.push_back(std::move(ground));
  }
  return out;
}

// Bitset helpers over ground::State.
bool contains_all(const gs::State& state, const gs::State& atoms) {
  for (std::size_t w = 0; w < atoms.size(); ++w)
    if ((state[w] & atoms[w]) != atoms[w]) return false;
  return true;
}
bool contains_none(const gs::State& state, const gs::State& atoms) {
  for (std::size_t w = 0; w < atoms.size(); ++w)
    if ((state[w] & atoms[w]) != 0) return false;
  return true;
}

// The weakest precondition of the suffix from each position: the atoms
// that must hold and those that must not for steps j.. to apply in turn and
// reach the goals. `valid[j]` false: no state lets that suffix through (a
// step deletes what a later one needs, or has no ground instance).
struct Regression {
  std::vector<gs::State> positive, negative;
  std::vector<bool> valid;

  bool satisfied(std::size_t j, const gs::State& state) const {
    return valid[j] && contains_all(state, positive[j]) && contains_none(state, negative[j]);
  }
  gs::Goals goals(const gs::GroundTask& task, std::size_t j) const {
    std::vector<std::uint32_t> pos, neg;
    for (std::uint32_t atom = 0; atom < task.atom_count; ++atom) {
      if (gs::holds(positive[j].data(), atom)) pos.push_back(atom);
      if (gs::holds(negative[j].data(), atom)) neg.push_back(atom);
    }
    return gs::make_goals(task, std::move(pos), std::move(neg));
  }
};

Regression regress(const gs::GroundTask& task,
                   std::span<const std::optional<std::uint32_t>> actions, const gs::Goals& goals) {
  const std::size_t n = actions.size();
  const std::size_t words = gs::state_words(task);
  Regression r;
  r.positive.assign(n + 1, gs::State(words, 0));
  r.negative.assign(n + 1, gs::State(words, 0));
  r.valid.assign(n + 1, true);
  for (const std::uint32_t atom : goals.positive) gs::set_atom(r.positive[n].data(), atom);
  for (const std::uint32_t atom : goals.negative) gs::set_atom(r.negative[n].data(), atom);
  for (std::size_t j = n; j-- > 0;) {
    if (!r.valid[j + 1] || !actions[j]) {
      r.valid[j] = false;
      continue;
    }
    const std::uint32_t a = *actions[j];
    gs::State pos = r.positive[j + 1], neg = r.negative[j + 1];
    bool consistent = true;
    for (const std::uint32_t atom : task.deletes[a]) {
      consistent = consistent && !gs::holds(pos.data(), atom);
      gs::clear_atom(neg.data(), atom);
    }
    for (const std::uint32_t atom : task.adds[a]) {
      consistent = consistent && !gs::holds(neg.data(), atom);
      gs::clear_atom(pos.data(), atom);
    }
    for (const std::uint32_t atom : task.positive[a]) gs::set_atom(pos.data(), atom);
    for (const std::uint32_t atom : task.negative[a]) gs::set_atom(neg.data(), atom);
    // A precondition both true and false can never hold.
    for (std::size_t w = 0; w < words && consistent; ++w) consistent = (pos[w] & neg[w]) == 0;
    r.valid[j] = consistent;
    r.positive[j] = std::move(pos);
    r.negative[j] = std::move(neg);
  }
  return r;
}

// The steps still to come mapped onto `fresh`, a sequence planned afresh
// from the state after the executing steps: each step of `fresh`, in order,
// keeps the first step to come (in `remaining`'s order) not used yet that
// is after the last kept one and stands for the same ground action; the
// executing steps stay in front; every other step to come is dropped.
AdaptedSequence map_onto(const Remaining& remaining, std::vector<GroundStep> fresh) {
  AdaptedSequence out;
  out.repair = AdaptedSequence::Repair::kReplanned;
  std::vector<bool> used(remaining.steps.size(), false);
  for (std::size_t i = 0; i < remaining.executing; ++i) {
    out.steps.push_back(remaining.ground[i]);
    out.plan_steps.push_back(remaining.steps[i]);
    used[i] = true;
  }
  std::size_t next = remaining.executing;  // steps before it are behind the last kept one
  for (GroundStep& step : fresh) {
    bb::StepId kept = bb::kNoStep;
    for (std::size_t i = next; i < remaining.steps.size(); ++i)
      if (!used[i] && remaining.ground[i] == step) {
        used[i] = true;
        kept = remaining.steps[i];
        next = i + 1;
        break;
      }
    out.steps.push_back(std::move(step));
    out.plan_steps.push_back(kept);
  }
  for (std::size_t i = 0; i < remaining.steps.size(); ++i)
    if (!used[i]) out.dropped.push_back(remaining.steps[i]);
  std::sort(out.dropped.begin(), out.dropped.end());
  return out;
}

}  // namespace

std::optional<std::vector<common::GroundGoal>> ground_goals(const bb::Plan& plan) {
  std::vector<common::GroundGoal> goals;
  const bb::Codesignation& bindings = plan.bindings();
  for (const bb::PlanLiteral& goal : plan.preconditions(bb::kEndStep)) {
    common::GroundGoal ground{{goal.predicate, {}}, goal.positive};
    for (const bb::VarId arg : goal.args) {
      const std::optional<bb::ObjectId> object = bindings.value(arg);
      if (!object) return std::nullopt;
      ground.atom.args.push_back(*object);
    }
    goals.push_back(std::move(ground));
  }
  return goals;
}

std::optional<AdaptedSequence> adapt_plan(const bb::Plan& plan, common::SearchSpace& space,
                                          std::span<const std::vector<bb::ObjectId>> hint,
                                          std::span<const std::int64_t> order_hint,
                                          const AdaptationLimits& limits) {
  if (plan.problem().has_htn) return std::nullopt;
  const std::optional<std::vector<common::GroundGoal>> goals = ground_goals(plan);
  if (!goals) return std::nullopt;
  std::optional<Remaining> remaining = remaining_steps(plan, hint, order_hint);
  if (!remaining) return std::nullopt;
  const gs::GroundTask& task = space.ground();
  std::vector<std::uint32_t> positive, negative;
  for (const common::GroundGoal& goal : *goals) {
    const std::optional<std::uint32_t> atom = space.atom(goal.atom);
    if (!atom) {
      if (goal.positive) return std::nullopt;  // unreachable from any state seen
      continue;
    }
    (goal.positive ? positive : negative).push_back(*atom);
  }
  const gs::Goals end_goals = gs::make_goals(task, std::move(positive), std::move(negative));

  const std::size_t n = remaining->steps.size();
  std::vector<std::optional<std::uint32_t>> actions(n);
  for (std::size_t i = 0; i < n; ++i)
    actions[i] = space.action(remaining->ground[i].action, remaining->ground[i].binding);
  const Regression need = regress(task, actions, end_goals);

  std::vector<bb::GroundAtom> cwd;
  for (bb::CwdFactId fact = 0; fact < plan.cwd_slot_count(); ++fact)
    if (plan.cwd_fact_alive(fact)) cwd.push_back(plan.cwd_fact(fact));
  gs::State state = space.state(cwd);

  AdaptedSequence out;
  const auto keep = [&](std::size_t i) {
    out.steps.push_back(remaining->ground[i]);
    out.plan_steps.push_back(remaining->steps[i]);
  };
  // Executing steps have started: their effects are still expected,
  // whatever holds now of their preconditions.
  std::size_t i = 0;
  for (; i < remaining->executing; ++i) {
    if (actions[i]) gs::apply(task, *actions[i], state.data());
    keep(i);
  }
  const gs::State expected = state;  // what the world will be once they end
  std::vector<bool> dropped(n, false);
  for (; i < n; ++i) {
    if (need.satisfied(i + 1, state)) {  // the rest needs nothing this step does
      dropped[i] = true;
      continue;
    }
    if (!actions[i] || !gs::applicable(task, *actions[i], state.data())) break;
    gs::apply(task, *actions[i], state.data());
    keep(i);
  }
  const auto finish = [&](AdaptedSequence::Repair repair) {
    out.repair = repair;
    for (std::size_t k = 0; k < n; ++k)
      if (dropped[k]) out.dropped.push_back(remaining->steps[k]);
    std::sort(out.dropped.begin(), out.dropped.end());
    return out;
  };
  const bool any_dropped = std::find(dropped.begin(), dropped.end(), true) != dropped.end();
  if (i == n && gs::is_goal(end_goals, state.data()))
    return finish(any_dropped ? AdaptedSequence::Repair::kDropped : AdaptedSequence::Repair::kNone);

  // Step k = i no longer applies (or the goals fail at the end): replace a
  // window [k, j) by a bridge into the suffix from j.
  const std::size_t k = i;
  struct Window {
    std::size_t end = 0;
    std::vector<std::uint32_t> bridge;
  };
  std::optional<Window> best;
  const auto cost = [&](const Window& w) { return w.bridge.size() + (n - w.end); };
  const auto consider = [&](Window w) {
    if (!best || cost(w) < cost(*best)) best = std::move(w);
  };
  // Windows the world closed already: the suffix from j holds as it is.
  for (std::size_t j = n + 1; j-- > k + 1;)
    if (need.satisfied(j, state)) {
      consider(Window{j, {}});
      break;
    }
  common::ForwardSearchLimits bridge_limits = limits.replan;
  bridge_limits.max_expansions = limits.bridge_expansions;
  bridge_limits.improvement_expansions = 0;
  const std::size_t last_window = std::min(n, k + limits.extra_windows);
  for (std::size_t j = k; j <= last_window; ++j) {
    if (!need.valid[j]) continue;
    if (best && cost(*best) <= n - j) break;  // no bridge can beat it
    const gs::Goals goals = need.goals(task, j);
    if (best) {
      const std::uint64_t h = space.estimate(state, goals);
      if (h == gs::FfHeuristic::kInfinite || h + (n - j) >= cost(*best)) continue;
    }
    if (std::optional<std::vector<std::uint32_t>> bridge =
            space.bridge(state, goals, bridge_limits))
      consider(Window{j, std::move(*bridge)});
  }
  if (best) {
    for (std::size_t d = k; d < best->end; ++d) dropped[d] = true;
    for (const std::uint32_t a : best->bridge) {
      out.steps.push_back(space.step(a));
      out.plan_steps.push_back(bb::kNoStep);
    }
    out.bridge_length = best->bridge.size();
    for (std::size_t j = best->end; j < n; ++j) keep(j);
    return finish(AdaptedSequence::Repair::kBridged);
  }
  // No short bridge: plan the rest again after the steps that still apply
  // (towards END's goals as the plan binds them, which for a goal with
  // variables need not be the instance the space's own goal would pick).
  const bool ground_goal = plan.problem().goal_parameters.empty();
  std::optional<std::vector<common::GroundStep>> rest;
  if (ground_goal) {
    common::ForwardSearchResult found = space.plan(state, limits.replan);
    if (found.outcome == common::ForwardSearchResult::Outcome::kFound) rest = std::move(found.plan);
  } else if (std::optional<std::vector<std::uint32_t>> actions =
                 space.bridge(state, end_goals, limits.replan)) {
    rest.emplace();
    for (const std::uint32_t a : *actions) rest->push_back(space.step(a));
  }
  if (rest) {
    for (std::size_t d = k; d < n; ++d) dropped[d] = true;
    out.bridge_length = rest->size();
    for (common::GroundStep& step : *rest) {
      out.steps.push_back(std::move(step));
      out.plan_steps.push_back(bb::kNoStep);
    }
    return finish(AdaptedSequence::Repair::kReplanned);
  }
  if (!ground_goal) return std::nullopt;
  // Not even that: a plan from what the executing steps will leave, onto
  // which the steps to come are mapped where they agree.
  common::ForwardSearchResult fresh = space.plan(expected, limits.replan);
  if (fresh.outcome != common::ForwardSearchResult::Outcome::kFound) return std::nullopt;
  return map_onto(*remaining, std::move(fresh.plan));
}

}  // namespace ipem::plugins::best_first

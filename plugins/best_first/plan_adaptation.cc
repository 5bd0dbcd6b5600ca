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
// each with one object per argument (filled in by the replay's grounding).
struct Remaining {
  std::vector<bb::StepId> steps;
  std::vector<GroundStep> ground;
  std::size_t executing = 0;  // the first `executing` steps are in execution
};

std::optional<Remaining> remaining_steps(const bb::Plan& plan,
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
  out.ground.resize(n);
  return out;
}

// Objects for the plan's variables, chosen as the replay reaches them
// (SIPE's reinstantiation, which the paper likens to excising a range and
// reducing prior at BEGIN): a class the bindings leave open takes the
// object the guide gave it if that still serves, else the first object it
// may denote that makes the step's literals it completes hold in the state
// reached, else the first it may denote at all. Classes that must differ
// are kept apart.
class Grounder {
 public:
  Grounder(const bb::Plan& plan, const common::SearchSpace& space,
           std::span<const std::vector<bb::ObjectId>> hint)
      : plan_(plan), bindings_(plan.bindings()), space_(space), hint_(hint) {}

  // The objects of step `s`'s arguments; its preconditions steer the
  // choices when `state` is given. Nullopt when a class denotes nothing.
  std::optional<std::vector<bb::ObjectId>> step(bb::StepId s, const std::uint64_t* state) {
    const std::span<const bb::VarId> args = plan_.args(s);
    std::vector<bb::ObjectId> out;
    for (std::size_t q = 0; q < args.size(); ++q) {
      const std::optional<bb::ObjectId> hint =
          s < hint_.size() && q < hint_[s].size() ? std::optional(hint_[s][q]) : std::nullopt;
      const std::optional<bb::ObjectId> object =
          choose(args[q], hint, plan_.preconditions(s), state);
      if (!object) return std::nullopt;
      out.push_back(*object);
    }
    return out;
  }

  // END's goals, ground; the classes still open chosen to make them hold in
  // `state` where they can.
  std::optional<std::vector<common::GroundGoal>> goals(const std::uint64_t* state) {
    const std::span<const bb::PlanLiteral> goals = plan_.preconditions(bb::kEndStep);
    std::vector<common::GroundGoal> out;
    for (const bb::PlanLiteral& goal : goals) {
      common::GroundGoal ground{{goal.predicate, {}}, goal.positive};
      for (const bb::VarId arg : goal.args) {
        const std::optional<bb::ObjectId> object = choose(arg, std::nullopt, goals, state);
        if (!object) return std::nullopt;
        ground.atom.args.push_back(*object);
      }
      out.push_back(std::move(ground));
    }
    return out;
  }

 private:
  std::optional<bb::ObjectId> known(bb::VarId node) const {
    if (const std::optional<bb::ObjectId> value = bindings_.value(node)) return value;
    const auto it = chosen_.find(bindings_.find(node));
    if (it == chosen_.end()) return std::nullopt;
    return it->second;
  }
  bool clashes(bb::VarId root, bb::ObjectId object) const {
    for (const auto& [other, value] : chosen_)
      if (value == object && other != root && bindings_.separated(root, other)) return true;
    return false;
  }
  // Whether every literal that `root` = `object` makes ground holds.
  bool serves(bb::VarId root, bb::ObjectId object, std::span<const bb::PlanLiteral> literals,
              const std::uint64_t* state) const {
    bb::GroundAtom atom;
    for (const bb::PlanLiteral& literal : literals) {
      bool involved = false, ground = true;
      atom.predicate = literal.predicate;
      atom.args.clear();
      for (const bb::VarId arg : literal.args) {
        if (bindings_.find(arg) == root) {
          involved = true;
          atom.args.push_back(object);
        } else if (const std::optional<bb::ObjectId> value = known(arg)) {
          atom.args.push_back(*value);
        } else {
          ground = false;
          break;
        }
      }
      if (!involved || !ground) continue;
      const std::optional<std::uint32_t> id = space_.atom(atom);
      const bool holds = id && gs::holds(state, *id);
      if (holds != literal.positive) return false;
    }
    return true;
  }
  std::optional<bb::ObjectId> choose(bb::VarId node, std::optional<bb::ObjectId> hint,
                                     std::span<const bb::PlanLiteral> literals,
                                     const std::uint64_t* state) {
    if (const std::optional<bb::ObjectId> value = known(node)) return value;
    const bb::VarId root = bindings_.find(node);
    std::vector<bb::ObjectId> candidates;
    if (hint && bindings_.can_denote(node, *hint) && !clashes(root, *hint))
      candidates.push_back(*hint);
    for (const bb::ObjectId object : bindings_.domain(node))
      if (!clashes(root, object)) candidates.push_back(object);
    if (candidates.empty()) return std::nullopt;
    bb::ObjectId pick = candidates.front();
    if (state != nullptr)
      for (const bb::ObjectId object : candidates)
        if (serves(root, object, literals, state)) {
          pick = object;
          break;
        }
    chosen_.emplace(root, pick);
    return pick;
  }

  const bb::Plan& plan_;
  const bb::Codesignation& bindings_;
  const common::SearchSpace& space_;
  std::span<const std::vector<bb::ObjectId>> hint_;
  std::unordered_map<bb::VarId, bb::ObjectId> chosen_;  // class root -> object
};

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

std::vector<bb::GroundAtom> atoms_to_expect(const bb::Plan& plan) {
  std::vector<bb::GroundAtom> atoms;
  for (bb::CwdFactId fact = 0; fact < plan.cwd_slot_count(); ++fact)
    if (plan.cwd_fact_alive(fact)) atoms.push_back(plan.cwd_fact(fact));
  const bb::Codesignation& bindings = plan.bindings();
  for (bb::StepId s = 2; s < plan.step_count(); ++s) {
    if (!plan.alive(s) || plan.kind(s) != bb::StepKind::kPrimitive ||
        plan.state(s) != bb::StepState::kExecuting)
      continue;
    for (const bb::PlanLiteral& effect : plan.effects(s)) {
      if (!effect.positive) continue;
      bb::GroundAtom atom{effect.predicate, {}};
      for (const bb::VarId arg : effect.args) {
        const std::optional<bb::ObjectId> value = bindings.value(arg);
        if (!value) break;
        atom.args.push_back(*value);
      }
      if (atom.args.size() == effect.args.size()) atoms.push_back(std::move(atom));
    }
  }
  return atoms;
}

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
  std::optional<Remaining> remaining = remaining_steps(plan, order_hint);
  if (!remaining) return std::nullopt;
  const gs::GroundTask& task = space.ground();
  std::vector<bb::GroundAtom> cwd;
  for (bb::CwdFactId fact = 0; fact < plan.cwd_slot_count(); ++fact)
    if (plan.cwd_fact_alive(fact)) cwd.push_back(plan.cwd_fact(fact));
  const gs::State start = space.state(cwd);

  // The grounding, as a first replay meets the steps: executing ones apply
  // whatever holds, the others where they can.
  const std::size_t n = remaining->steps.size();
  std::vector<std::optional<std::uint32_t>> actions(n);
  Grounder grounder(plan, space, hint);
  gs::State state = start;
  for (std::size_t i = 0; i < n; ++i) {
    const bool executing = i < remaining->executing;
    std::optional<std::vector<bb::ObjectId>> binding =
        grounder.step(remaining->steps[i], executing ? nullptr : state.data());
    if (!binding) return std::nullopt;
    remaining->ground[i] = GroundStep{plan.schema(remaining->steps[i]), std::move(*binding)};
    actions[i] = space.action(remaining->ground[i].action, remaining->ground[i].binding);
    if (actions[i] && (executing || gs::applicable(task, *actions[i], state.data())))
      gs::apply(task, *actions[i], state.data());
  }
  const std::optional<std::vector<common::GroundGoal>> goals = grounder.goals(state.data());
  if (!goals) return std::nullopt;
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

  const Regression need = regress(task, actions, end_goals);
  state = start;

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
  // The state before each step the replay reaches, and how many steps it
  // keeps before it: where a bridge may go in.
  std::vector<gs::State> before;
  std::vector<std::size_t> kept_before;
  for (; i < n; ++i) {
    before.push_back(state);
    kept_before.push_back(out.steps.size());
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
    out.goals = *goals;
    for (std::size_t k = 0; k < n; ++k)
      if (dropped[k]) out.dropped.push_back(remaining->steps[k]);
    std::sort(out.dropped.begin(), out.dropped.end());
    return out;
  };
  const bool any_dropped = std::find(dropped.begin(), dropped.end(), true) != dropped.end();
  if (i == n && gs::is_goal(end_goals, state.data()))
    return finish(any_dropped ? AdaptedSequence::Repair::kDropped : AdaptedSequence::Repair::kNone);

  // Step k = i no longer applies (or the goals fail at the end). A window
  // [begin, end) of the old steps is replaced by a bridge from the state
  // before `begin` into the weakest precondition of the suffix from `end`:
  // begin < k puts the bridge in earlier (the steps from there on are
  // replayed after it), end > k drops steps the bridge makes unnecessary.
  const std::size_t k = i;
  before.push_back(state);
  kept_before.push_back(out.steps.size());
  const std::size_t first = remaining->executing;  // `before` is indexed from here
  struct Window {
    std::size_t begin = 0, end = 0;
    std::vector<std::uint32_t> bridge;
  };
  const auto state_before = [&](std::size_t at) -> const gs::State& { return before[at - first]; };
  const auto cost_of = [&](std::size_t begin, std::size_t end, std::size_t bridge) {
    return kept_before[begin - first] + bridge + (n - end);
  };
  std::optional<Window> best;
  const auto consider = [&](Window w) {
    if (!best || cost_of(w.begin, w.end, w.bridge.size()) <
                     cost_of(best->begin, best->end, best->bridge.size()))
      best = std::move(w);
  };
  // Windows the world closed already: the suffix from `end` holds as it is.
  for (std::size_t end = n + 1; end-- > k + 1;)
    if (need.satisfied(end, state)) {
      consider(Window{k, end, {}});
      break;
    }
  // The candidates, by their estimated cost (h_FF of the bridge), cheapest
  // first; searched until the best found costs no more than the next
  // estimate, at most a few.
  struct Candidate {
    std::size_t estimate, begin, end;
  };
  std::vector<Candidate> candidates;
  const std::size_t earliest = k - std::min(k - first, limits.extra_windows);
  const std::size_t latest = std::min(n, k + limits.extra_windows);
  const auto add_candidate = [&](std::size_t begin, std::size_t end) {
    if (!need.valid[end]) return;
    const std::uint64_t h = space.estimate(state_before(begin), need.goals(task, end));
    if (h != gs::FfHeuristic::kInfinite)
      candidates.push_back({cost_of(begin, end, static_cast<std::size_t>(h)), begin, end});
  };
  for (std::size_t begin = earliest; begin <= k; ++begin) add_candidate(begin, begin);
  for (std::size_t end = k + 1; end <= latest; ++end) add_candidate(k, end);
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.estimate < b.estimate; });
  common::ForwardSearchLimits bridge_limits = limits.replan;
  bridge_limits.max_expansions = limits.bridge_expansions;
  bridge_limits.improvement_expansions = limits.bridge_expansions;
  std::size_t searches = 0;
  for (const Candidate& candidate : candidates) {
    if (best && cost_of(best->begin, best->end, best->bridge.size()) <= candidate.estimate) break;
    if (searches++ > limits.extra_windows) break;
    if (std::optional<std::vector<std::uint32_t>> bridge = space.bridge(
            state_before(candidate.begin), need.goals(task, candidate.end), bridge_limits))
      consider(Window{candidate.begin, candidate.end, std::move(*bridge)});
  }
  if (best) {
    // The steps kept before the window stay; those from its beginning on
    // were replayed past it and come again after the bridge.
    out.steps.resize(kept_before[best->begin - first]);
    out.plan_steps.resize(out.steps.size());
    for (std::size_t d = best->begin; d < n; ++d) dropped[d] = false;
    for (std::size_t d = best->begin; d < best->end; ++d) dropped[d] = true;
    for (const std::uint32_t a : best->bridge) {
      out.steps.push_back(space.step(a));
      out.plan_steps.push_back(bb::kNoStep);
    }
    out.bridge_length = best->bridge.size();
    for (std::size_t j = best->end; j < n; ++j) keep(j);
    return finish(best->bridge.empty() ? AdaptedSequence::Repair::kDropped
                                       : AdaptedSequence::Repair::kBridged);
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
  AdaptedSequence mapped = map_onto(*remaining, std::move(fresh.plan));
  mapped.goals = *goals;
  return mapped;
}

}  // namespace ipem::plugins::best_first

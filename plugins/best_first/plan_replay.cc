#include "plugins/best_first/plan_replay.h"

#include <algorithm>
#include <limits>
#include <tuple>
#include <unordered_map>
#include <utility>

#include "blackboard/method_preconditions.h"

namespace ipem::plugins::best_first::replay {

namespace bb = ipem::blackboard;
namespace gs = ipem::plugins::guides::ground;
using guides::GroundStep;

namespace {

bool still_to_come(const bb::Plan& plan, bb::StepId s) {
  return plan.alive(s) && plan.kind(s) == bb::StepKind::kPrimitive &&
         (plan.state(s) == bb::StepState::kUnexecuted ||
          plan.state(s) == bb::StepState::kExecuting) &&
         !blackboard::is_synthetic_action(plan.domain(), plan.schema(s));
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
  // `bindings`: the plan's, without the constraints of ranges about to go.
  Grounder(const bb::Plan& plan, const bb::Codesignation& bindings,
           const guides::SearchSpace& space, std::span<const std::vector<bb::ObjectId>> hint,
           bool steer)
      : plan_(plan), bindings_(bindings), space_(space), hint_(hint), steer_(steer) {}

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
  std::optional<std::vector<guides::GroundGoal>> goals(const std::uint64_t* state) {
    const std::span<const bb::PlanLiteral> goals = plan_.preconditions(bb::kEndStep);
    std::vector<guides::GroundGoal> out;
    for (const bb::PlanLiteral& goal : goals) {
      guides::GroundGoal ground{{goal.predicate, {}}, goal.positive};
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
    if (steer_ && state != nullptr)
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
  const guides::SearchSpace& space_;
  std::span<const std::vector<bb::ObjectId>> hint_;
  bool steer_;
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

}  // namespace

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

bool Regression::satisfied(std::size_t j, const gs::State& state) const {
  return valid[j] && contains_all(state, positive[j]) && contains_none(state, negative[j]);
}

gs::Goals Regression::goals(const gs::GroundTask& task, std::size_t j) const {
  std::vector<std::uint32_t> pos, neg;
  for (std::uint32_t atom = 0; atom < task.atom_count; ++atom) {
    if (gs::holds(positive[j].data(), atom)) pos.push_back(atom);
    if (gs::holds(negative[j].data(), atom)) neg.push_back(atom);
  }
  return gs::make_goals(task, std::move(pos), std::move(neg));
}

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

std::optional<Grounding> ground_steps(const bb::Plan& plan, const guides::SearchSpace& space,
                                      std::span<const std::vector<bb::ObjectId>> hint,
                                      Remaining remaining, const gs::State& start, bool loosen) {
  const gs::GroundTask& task = space.ground();
  const std::size_t n = remaining.steps.size();
  Grounding out;
  out.actions.resize(n);
  // The ranges about to go tie the steps to the old world: extend-range may
  // put a range from BEGIN in their place, reduce another producer.
  bb::Codesignation bindings = plan.bindings();
  if (loosen)
    for (bb::RangeId r = 0; r < plan.range_count(); ++r)
      if (plan.range_alive(r) && (plan.range_unsupported(r) ||
                                  plan.state(plan.range(r).producer) == bb::StepState::kTimedOut))
        bindings.withdraw(bb::range_owner(r));
  Grounder grounder(plan, bindings, space, hint, loosen);
  gs::State state = start;
  for (std::size_t i = 0; i < n; ++i) {
    const bool executing = i < remaining.executing;
    std::optional<std::vector<bb::ObjectId>> binding =
        grounder.step(remaining.steps[i], executing ? nullptr : state.data());
    if (!binding) return std::nullopt;
    remaining.ground[i] = GroundStep{plan.schema(remaining.steps[i]), std::move(*binding)};
    out.actions[i] = space.action(remaining.ground[i].action, remaining.ground[i].binding);
    if (out.actions[i] && (executing || gs::applicable(task, *out.actions[i], state.data())))
      gs::apply(task, *out.actions[i], state.data());
  }
  std::optional<std::vector<guides::GroundGoal>> goals = grounder.goals(state.data());
  if (!goals) return std::nullopt;
  std::vector<std::uint32_t> positive, negative;
  for (const guides::GroundGoal& goal : *goals) {
    const std::optional<std::uint32_t> atom = space.atom(goal.atom);
    if (!atom) {
      if (goal.positive) return std::nullopt;  // unreachable from any state seen
      continue;
    }
    (goal.positive ? positive : negative).push_back(*atom);
  }
  out.end_goals = gs::make_goals(task, std::move(positive), std::move(negative));
  out.goals = std::move(*goals);
  out.remaining = std::move(remaining);
  return out;
}

}  // namespace ipem::plugins::best_first::replay

#include "plugins/best_first/plan_adaptation.h"

#include <algorithm>
#include <numeric>
#include <span>
#include <tuple>
#include <utility>

#include "plugins/best_first/plan_replay.h"

namespace ipem::plugins::best_first {

namespace bb = ipem::blackboard;
namespace gs = ipem::plugins::guides::ground;
using guides::GroundStep;

namespace {

// One grounding of the steps to come, replayed from the current world: how
// far the steps apply, and what could mend them where they stop.
class Replay {
 public:
  Replay(const bb::Plan& plan, const guides::SearchSpace& space, replay::Grounding grounding,
         const gs::State& start)
      : plan_(plan),
        space_(space),
        task_(space.ground()),
        g_(std::move(grounding)),
        n_(g_.remaining.steps.size()),
        need_(replay::regress(task_, g_.actions, g_.end_goals)),
        dropped_(n_, false) {
    // Executing steps have started: their effects are still expected,
    // whatever holds now of their preconditions.
    gs::State state = start;
    std::size_t i = 0;
    for (; i < g_.remaining.executing; ++i) {
      if (g_.actions[i]) gs::apply(task_, *g_.actions[i], state.data());
      kept_.push_back(i);
    }
    expected_ = state;
    // Then the others, a step the rest no longer needs left out, until one
    // no longer applies.
    for (; i < n_; ++i) {
      before_.push_back(state);
      kept_before_.push_back(kept_.size());
      if (need_.satisfied(i + 1, state)) {
        dropped_[i] = true;
        continue;
      }
      if (!g_.actions[i] || !gs::applicable(task_, *g_.actions[i], state.data())) break;
      gs::apply(task_, *g_.actions[i], state.data());
      kept_.push_back(i);
    }
    failure_ = i;
    before_.push_back(state);
    kept_before_.push_back(kept_.size());
    complete_ = i == n_ && gs::is_goal(g_.end_goals, state.data());
  }

  bool same_grounding(const replay::Grounding& other) const {
    return g_.actions == other.actions && g_.end_goals.positive == other.end_goals.positive &&
           g_.end_goals.negative == other.end_goals.negative;
  }
  // The steps still apply and reach the goals (some may be dropped).
  bool complete() const { return complete_; }
  AdaptedSequence as_is() const {
    const bool any = std::find(dropped_.begin(), dropped_.end(), true) != dropped_.end();
    return compose(n_, n_, {},
                   any ? AdaptedSequence::Repair::kDropped : AdaptedSequence::Repair::kNone);
  }

  // A window [begin, end) of the old steps to replace by a bridge from the
  // state before `begin` into the weakest precondition of the suffix from
  // `end`; h is the bridge's estimate, cost the sequence's length with it.
  // `relaxed`: the bridge h's relaxed plan makes as it is, if it does
  // (SearchSpace::estimate).
  struct Window {
    std::size_t begin = 0, end = 0, h = 0, cost = 0;
    std::optional<std::vector<std::uint32_t>> relaxed;
  };
  // The windows around the failing step k, at most `extra` on each side:
  // begin < k puts the bridge in earlier (the steps from there on replayed
  // after it), end > k drops steps the bridge makes unnecessary. Those
  // that begin at k are asked of every replay first: they bound the others.
  // `good`, in and out: the cost of the cheapest sequence whose bridge is
  // known without a search (empty, or a relaxed plan that applies).
  //
  // At k: first the largest window the world has closed already (an empty
  // bridge), then those that end at k to k + extra.
  std::vector<Window> windows_at_failure(guides::SearchSpace& space, std::size_t extra,
                                         std::optional<std::size_t>& good) const {
    std::vector<Window> out;
    const std::size_t k = failure_;
    for (std::size_t end = n_ + 1; end-- > k + 1;)
      if (need_.satisfied(end, before_.back())) {
        out.push_back({k, end, 0, cost(k, end, 0), std::vector<std::uint32_t>{}});
        lower(good, out.back().cost);
        break;
      }
    estimate_windows(space, k, std::min(n_, k + extra), out, good);
    return out;
  }
  // Before k: the `extra` begins nearest to it, and the front, whatever k:
  // a bridge that puts back what the whole rest relies on. Where a third
  // party moved an object that a step far down the plan needs where it
  // was, moving it back first is one step, while a bridge near that step
  // has to work around everything the steps before it have built by then.
  // A window before k has a bridge of one step at least (the steps from
  // its begin on would apply otherwise, and the replay would not have
  // failed at k), so one that could cost no less than `good` minus one is
  // not estimated: every begin is an exploration of its own, about 2 ms at
  // 50 blocks.
  std::vector<Window> windows_before_failure(guides::SearchSpace& space, std::size_t extra,
                                             std::optional<std::size_t>& good) const {
    std::vector<Window> out;
    const std::size_t k = failure_, first = g_.remaining.executing;
    const auto worth_estimating = [&](std::size_t begin) {
      return !good || *good > cost(begin, begin, 1) + 1;
    };
    const std::size_t nearest = k - std::min(k - first, extra);
    if (nearest > first && worth_estimating(first))
      estimate_windows(space, first, first, out, good);
    for (std::size_t begin = nearest; begin < k; ++begin)
      if (worth_estimating(begin)) estimate_windows(space, begin, begin, out, good);
    return out;
  }

  guides::SearchSpace::Bridge bridge(guides::SearchSpace& space, const Window& w,
                                     const guides::ForwardSearchLimits& limits) const {
    if (w.h == 0 && need_.satisfied(w.end, state_before(w.begin)))
      return {std::vector<std::uint32_t>{}, false};
    return space.bridge(state_before(w.begin), need_.goals(task_, w.end), limits);
  }
  std::size_t cost(std::size_t begin, std::size_t end, std::size_t bridge) const {
    return kept_before_[begin - g_.remaining.executing] + bridge + (n_ - end);
  }

  AdaptedSequence with_bridge(const Window& w, const std::vector<std::uint32_t>& bridge) const {
    std::vector<GroundStep> steps;
    for (const std::uint32_t a : bridge) steps.push_back(space_.step(a));
    return compose(
        w.begin, w.end, std::move(steps),
        bridge.empty() ? AdaptedSequence::Repair::kDropped : AdaptedSequence::Repair::kBridged);
  }

  // Everything after the steps that still apply planned again.
  std::optional<AdaptedSequence> replanned_tail(guides::SearchSpace& space,
                                                const guides::ForwardSearchLimits& limits,
                                                bool ground_goal) const {
    const gs::State& state = before_.back();
    std::vector<GroundStep> rest;
    if (ground_goal) {
      guides::ForwardSearchResult found = space.plan(state, limits);
      if (found.outcome != guides::ForwardSearchResult::Outcome::kFound) return std::nullopt;
      rest = std::move(found.plan);
    } else {
      // Towards END's goals as the plan binds them, which for a goal with
      // variables need not be the instance the space's own goal would pick.
      const std::optional<std::vector<std::uint32_t>> actions =
          space.bridge(state, g_.end_goals, limits).actions;
      if (!actions) return std::nullopt;
      for (const std::uint32_t a : *actions) rest.push_back(space.step(a));
    }
    return compose(failure_, n_, std::move(rest), AdaptedSequence::Repair::kReplanned);
  }

  // A plan from what the executing steps will leave, onto which the steps
  // to come are mapped where they agree.
  std::optional<AdaptedSequence> replanned(guides::SearchSpace& space,
                                           const guides::ForwardSearchLimits& limits) const {
    guides::ForwardSearchResult fresh = space.plan(expected_, limits);
    if (fresh.outcome != guides::ForwardSearchResult::Outcome::kFound) return std::nullopt;
    AdaptedSequence mapped = replay::map_onto(g_.remaining, std::move(fresh.plan));
    mapped.goals = g_.goals;
    return mapped;
  }

 private:
  // Whether `atoms` may hold together in a state reached from `state`: no
  // two of them in one mutex group, as long as `state` itself keeps every
  // group (a world some event left odd, with two atoms of a group at once,
  // is not held to the invariants). The weakest precondition of a suffix
  // can ask for what no state holds, and a bridge search after it would
  // only run out of its budget.
  bool reachable_together(std::span<const std::uint32_t> atoms, const gs::State& state) const {
    if (task_.mutex_group_count == 0) return true;
    counts_.assign(task_.mutex_group_count, 0);
    for (std::uint32_t atom = 0; atom < task_.atom_count; ++atom)
      if (gs::holds(state.data(), atom))
        for (const std::uint32_t group : task_.groups_of_atom[atom])
          if (++counts_[group] > 1) return true;
    counts_.assign(task_.mutex_group_count, 0);
    for (const std::uint32_t atom : atoms)
      for (const std::uint32_t group : task_.groups_of_atom[atom])
        if (++counts_[group] > 1) return false;
    return true;
  }

  const gs::State& state_before(std::size_t at) const {
    return before_[at - g_.remaining.executing];
  }

  static void lower(std::optional<std::size_t>& good, std::size_t cost) {
    if (!good || cost < *good) good = cost;
  }
  // The windows from `begin` that end at `begin` to `last_end`, estimated
  // in one exploration from the state before `begin`, appended to `out`.
  void estimate_windows(guides::SearchSpace& space, std::size_t begin, std::size_t last_end,
                        std::vector<Window>& out, std::optional<std::size_t>& good) const {
    std::vector<std::size_t> ends;
    std::vector<gs::Goals> goals;
    for (std::size_t end = begin; end <= last_end; ++end) {
      if (!need_.valid[end]) continue;
      gs::Goals wanted = need_.goals(task_, end);
      if (!reachable_together(wanted.positive, state_before(begin))) continue;
      ends.push_back(end);
      goals.push_back(std::move(wanted));
    }
    if (ends.empty()) return;
    std::vector<guides::SearchSpace::Estimate> estimates =
        space.estimates(state_before(begin), goals);
    for (std::size_t i = 0; i < ends.size(); ++i) {
      if (estimates[i].h == gs::FfHeuristic::kInfinite) continue;
      const auto h = static_cast<std::size_t>(estimates[i].h);
      out.push_back({begin, ends[i], h, cost(begin, ends[i], h), std::move(estimates[i].bridge)});
      if (out.back().relaxed) lower(good, cost(begin, ends[i], out.back().relaxed->size()));
    }
  }

  // The kept steps before `begin`, then `bridge`, then the steps from `end`
  // on; the steps from `begin` to `end`, and those dropped before `begin`,
  // left out.
  AdaptedSequence compose(std::size_t begin, std::size_t end, std::vector<GroundStep> bridge,
                          AdaptedSequence::Repair repair) const {
    AdaptedSequence out;
    out.repair = repair;
    out.goals = g_.goals;
    out.bridge_length = bridge.size();
    const auto keep = [&](std::size_t i) {
      out.steps.push_back(g_.remaining.ground[i]);
      out.plan_steps.push_back(g_.remaining.steps[i]);
    };
    const std::size_t prefix = begin >= n_ ? kept_.size() : kept_before_[begin - first()];
    for (std::size_t k = 0; k < prefix; ++k) keep(kept_[k]);
    // A bridge step that is a step the sequence leaves out, the same action
    // on the same objects (a load the bridge does again after a detour),
    // keeps that plan step rather than a new one: the partial plan then
    // moves it instead of excising it and adding its twin. Only where the
    // plan's orders let it stand there, though (no step before it in the
    // sequence necessarily after it, none after it necessarily before):
    // no partial plan follows a sequence its orders contradict, and the
    // repair would search without a guide (bench/run_repair_bench.sh, one
    // arm at 20 blocks: a block moved onto the one a step was to pick up
    // became 759 cycles and a fresh start).
    std::vector<bool> reused(n_, false);
    const auto left_out = [&](std::size_t i) { return i < begin ? dropped_[i] : i < end; };
    const auto fits_here = [&](bb::StepId step) {
      for (const bb::StepId before : out.plan_steps)
        if (before != bb::kNoStep && plan_.necessarily_before(step, before)) return false;
      for (std::size_t j = end; j < n_; ++j)
        if (plan_.necessarily_before(g_.remaining.steps[j], step)) return false;
      return true;
    };
    for (GroundStep& step : bridge) {
      bb::StepId plan_step = bb::kNoStep;
      for (std::size_t i = first(); i < n_ && plan_step == bb::kNoStep; ++i)
        if (left_out(i) && !reused[i] && g_.remaining.ground[i] == step &&
            fits_here(g_.remaining.steps[i])) {
          reused[i] = true;
          plan_step = g_.remaining.steps[i];
        }
      out.steps.push_back(std::move(step));
      out.plan_steps.push_back(plan_step);
    }
    for (std::size_t j = end; j < n_; ++j) keep(j);
    for (std::size_t i = first(); i < n_; ++i)
      if (left_out(i) && !reused[i]) out.dropped.push_back(g_.remaining.steps[i]);
    std::sort(out.dropped.begin(), out.dropped.end());
    return out;
  }
  std::size_t first() const { return g_.remaining.executing; }

  const bb::Plan& plan_;
  const guides::SearchSpace& space_;
  const gs::GroundTask& task_;
  replay::Grounding g_;
  std::size_t n_;
  replay::Regression need_;
  std::vector<bool> dropped_;             // left out by the replay as unnecessary
  std::vector<std::size_t> kept_;         // the steps the replay kept, in order
  std::vector<gs::State> before_;         // the state before each step from first() to the failure
  std::vector<std::size_t> kept_before_;  // kept_.size() there
  gs::State expected_;                    // after the executing steps
  std::size_t failure_ = 0;               // the first step that no longer applies, or n_
  bool complete_ = false;
  mutable std::vector<std::uint32_t> counts_;  // reachable_together's, per mutex group
};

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

std::optional<AdaptedSequence> adapt_plan(const bb::Plan& plan, guides::SearchSpace& space,
                                          std::span<const std::vector<bb::ObjectId>> hint,
                                          std::span<const std::int64_t> order_hint,
                                          const AdaptationLimits& limits) {
  if (plan.problem().has_htn) return std::nullopt;
  const std::optional<replay::Remaining> remaining = replay::remaining_steps(plan, order_hint);
  if (!remaining) return std::nullopt;
  std::vector<bb::GroundAtom> cwd;
  for (bb::CwdFactId fact = 0; fact < plan.cwd_slot_count(); ++fact)
    if (plan.cwd_fact_alive(fact)) cwd.push_back(plan.cwd_fact(fact));
  const gs::State start = space.state(cwd);

  // Two groundings: reinstantiation (the objects re-chosen where the world
  // moved them, as a range excised and a prior at BEGIN would), and the
  // plan's own bindings (a failed step done again rather than its consumers
  // re-bound around it). Either may need no bridge at all.
  std::vector<Replay> replays;
  replays.reserve(2);
  for (const bool loosen : {true, false}) {
    std::optional<replay::Grounding> grounding =
        replay::ground_steps(plan, space, hint, *remaining, start, loosen);
    // Where the world moved nothing the steps name, both come out alike:
    // one replay of them is enough.
    if (grounding && !(replays.size() == 1 && replays[0].same_grounding(*grounding)))
      replays.emplace_back(plan, space, std::move(*grounding), start);
  }
  for (const Replay& r : replays)
    if (r.complete()) return r.as_is();

  // Their windows together, cheapest estimate first; searched until the
  // best found costs no more than the next estimate, a few at most.
  struct Candidate {
    std::size_t replay;
    Replay::Window window;
  };
  std::vector<Candidate> candidates;
  std::optional<std::size_t> good;
  for (std::size_t r = 0; r < replays.size(); ++r)
    for (Replay::Window& w : replays[r].windows_at_failure(space, limits.extra_windows, good))
      candidates.push_back({r, std::move(w)});
  for (std::size_t r = 0; r < replays.size(); ++r)
    for (Replay::Window& w : replays[r].windows_before_failure(space, limits.extra_windows, good))
      candidates.push_back({r, std::move(w)});
  // Among equal costs: the plan's own grounding last, a window the world
  // closed first, then the earliest.
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    const auto key = [](const Candidate& c) {
      return std::make_tuple(c.window.cost, c.replay, c.window.h != 0, c.window.begin,
                             c.window.end);
    };
    return key(a) < key(b);
  });
  std::optional<AdaptedSequence> best;
  std::size_t best_cost = 0;
  const auto consider = [&](const Candidate& candidate, const std::vector<std::uint32_t>& bridge) {
    const Replay& r = replays[candidate.replay];
    const std::size_t cost = r.cost(candidate.window.begin, candidate.window.end, bridge.size());
    if (!best || cost < best_cost) {
      best = r.with_bridge(candidate.window, bridge);
      best_cost = cost;
    }
  };
  // First the relaxed plans as they are, which the estimates made: most
  // detours the world asks for are what the relaxed plan says, and a search
  // costs tens of evaluations, more where a window's goals cannot be
  // reached (the search then runs out of its budget). Then the searches,
  // from the cheapest window, unless a relaxed plan already did as well as
  // the windows promise.
  for (const Candidate& candidate : candidates) {
    if (best && best_cost <= candidate.window.cost + 1) break;
    if (candidate.window.relaxed) consider(candidate, *candidate.window.relaxed);
  }
  // The searches go in rounds of growing budgets, every window in each: a
  // window whose estimate is low may have no short bridge at all (h_FF
  // ignores deletes, and the weakest precondition of a suffix keeps atoms
  // that every bridge step would delete), and its search then runs to its
  // budget, tens of milliseconds at 20 blocks, while a window behind it
  // would have had its bridge in a few expansions (bench/run_repair_bench.sh,
  // places, a block moved at 20 blocks). The first round, whose budgets
  // are a quarter (16 states at least: a lazy search takes the helpful
  // successors one by one, a dozen for a block with a dozen free places to
  // go), takes the windows by estimate (a search's budget grows with it),
  // the cheapest sequence first among equal ones; the second, with the
  // whole budgets, by the sequence's cost, and only the windows that could
  // still beat the best bridge found. (A sixteenth first cost more than it
  // saved: depot's detours of six steps and more need more than that.)
  std::vector<std::size_t> by_estimate(candidates.size());
  std::iota(by_estimate.begin(), by_estimate.end(), std::size_t{0});
  std::stable_sort(by_estimate.begin(), by_estimate.end(), [&](std::size_t a, std::size_t b) {
    return candidates[a].window.h < candidates[b].window.h;
  });
  std::vector<bool> settled(candidates.size(), false);  // bridged, or none at all
  constexpr std::size_t kFirstShare = 4;
  for (const std::size_t share : {kFirstShare, std::size_t{1}}) {
    std::size_t searches = 0, searches_since_found = 0;
    for (std::size_t n = 0; n < candidates.size(); ++n) {
      // The candidates are in cost order already.
      const std::size_t c = share == kFirstShare ? by_estimate[n] : n;
      const Candidate& candidate = candidates[c];
      // The estimates are the FF heuristic's, which is off by a step or two
      // either way: a bridge within one step of the next estimate is as
      // good as that window promises, and two more windows after the first
      // bridge found are all that is worth their searches.
      if (best && searches_since_found >= 2) break;
      if (settled[c] || (best && best_cost <= candidate.window.cost + 1)) continue;
      if (searches++ > 2 * limits.extra_windows) break;
      searches_since_found += best.has_value();
      // A bridge is short; a search that runs long is after goals the state
      // cannot reach (the weakest precondition of a suffix may hold atoms
      // no state holds together), so its budget grows with the estimate
      // only.
      guides::ForwardSearchLimits bridge_limits = limits.replan;
      const std::size_t scale = (candidate.window.h + 1) * (candidate.window.h + 1);
      const std::size_t budget = std::min(limits.bridge_expansions, 16 * scale + 16);
      bridge_limits.max_expansions = std::min(budget, std::max<std::size_t>(budget / share, 16));
      // The first bridge found, shortened by action elimination, is kept:
      // improvement passes cost more than the cycles of the step or two
      // they may save (bench/run_repair_bench.sh, one arm: the repair of a
      // block moved at 50 blocks took fewer cycles and less time without
      // them).
      bridge_limits.improvement_expansions = 0;
      const guides::SearchSpace::Bridge found =
          replays[candidate.replay].bridge(space, candidate.window, bridge_limits);
      if (found.actions) consider(candidate, *found.actions);
      // A search that had its whole budget already is not made again.
      settled[c] =
          found.actions.has_value() || found.exhausted || bridge_limits.max_expansions == budget;
    }
  }
  if (best) return best;

  // No short bridge: the rest planned again after the steps that still
  // apply (the plan's own grounding first), then everything.
  const bool ground_goal = plan.problem().goal_parameters.empty();
  for (auto it = replays.rbegin(); it != replays.rend(); ++it)
    if (std::optional<AdaptedSequence> tail = it->replanned_tail(space, limits.replan, ground_goal))
      return tail;
  if (!ground_goal || replays.empty()) return std::nullopt;
  return replays.back().replanned(space, limits.replan);
}

}  // namespace ipem::plugins::best_first

#pragma once
// The search engine behind forward_search.h and search_space.h: states as
// bitsets over a ground task's atoms, the FF heuristic towards any set of
// goal atoms (ff_heuristic.h), the landmark count (landmark_count.h), and
// lazy best-first search with helpful actions and preferred operators, in
// the manner of LAMA (Richter & Westphal 2010). Internal to plugins/common.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "plugins/guides/ff_heuristic.h"
#include "plugins/guides/forward_search.h"
#include "plugins/guides/ground_task.h"

namespace ipem::plugins::guides::ground {

struct LandmarkGraph;  // landmarks.h

// A state: one bit per atom of the ground task.
using State = std::vector<std::uint64_t>;

inline std::size_t state_words(const GroundTask& task) {
  return std::max<std::size_t>(1, (task.atom_count + 63) / 64);
}
inline bool holds(const std::uint64_t* state, std::uint32_t atom) {
  return (state[atom >> 6] >> (atom & 63)) & 1U;
}
inline void set_atom(std::uint64_t* state, std::uint32_t atom) {
  state[atom >> 6] |= std::uint64_t{1} << (atom & 63);
}
inline void clear_atom(std::uint64_t* state, std::uint32_t atom) {
  state[atom >> 6] &= ~(std::uint64_t{1} << (atom & 63));
}
State make_state(const GroundTask& task, std::span<const std::uint32_t> atoms);

// What a search must reach: atoms that must hold and atoms that must not,
// and the heuristic's facts for them (a negative goal is the atom's
// "false" fact).
struct Goals {
  std::vector<std::uint32_t> positive, negative;
  std::vector<std::uint32_t> facts;
};
// Sorted, duplicates removed, facts filled in.
Goals make_goals(const GroundTask& task, std::vector<std::uint32_t> positive,
                 std::vector<std::uint32_t> negative);
// The task's own goals (GroundTask::positive_goals and negative_goals).
Goals task_goals(const GroundTask& task);
bool is_goal(const Goals& goals, const std::uint64_t* state);

bool applicable(const GroundTask& task, std::uint32_t action, const std::uint64_t* state);
// PDDL's semantics: deletes first (ground_task leaves out of the deletes
// what an action also adds).
void apply(const GroundTask& task, std::uint32_t action, std::uint64_t* state);

struct Pass {
  ForwardSearchResult::Outcome outcome = ForwardSearchResult::Outcome::kLimit;
  std::vector<std::uint32_t> actions;  // when found
  std::size_t expansions = 0;
};

// One lazy best-first search from `start` to `goals`. Successors are queued
// under their parent's value and evaluated when dequeued. weight 0: greedy,
// the value is h; otherwise the value is g + weight * h, states reached
// again on a shorter path are reopened, and paths of `bound` steps or more
// are cut. Per heuristic two queues, all successors and the preferred ones
// (h_FF's helpful actions and, with `landmarks`, the actions reaching an
// interesting landmark), all alternating by priority; the preferred ones
// get 1000 turns whenever a heuristic's best value improves (LAMA's
// boosting). Without `landmarks` h_FF alone; with them LM-count too, over
// that graph (found from `start` towards `goals`). Besides, in a greedy
// pass one expansion in four comes from a type-based queue (search_queues.h: successors by
// their parent's values, drawn at random with a fixed seed), which gets
// the search off the plateaus where both heuristics are flat. `heuristic`
// must be over `task`; its goals are set here.
Pass search_pass(const GroundTask& task, FfHeuristic& heuristic, const State& start,
                 const Goals& goals, std::uint64_t weight, std::size_t max_expansions,
                 std::uint32_t bound, const ForwardSearchLimits& limits,
                 const LandmarkGraph* landmarks = nullptr);

// Greedy action elimination (Fink & Yang 1992; Nakhost & Mueller 2010):
// leave out one action and every later one that is then no longer
// applicable; keep the shorter plan when it still reaches the goals.
std::vector<std::uint32_t> eliminate_actions(const GroundTask& task, const State& start,
                                             const Goals& goals,
                                             std::vector<std::uint32_t> actions);

// The goal agenda (Koehler & Hoffmann 2000, with the reasonable orderings
// of the landmark graph between goals): the goal facts by level, a goal's
// level the longest chain of such orderings ending in it. One entry when
// no goal is ordered before another.
std::vector<std::vector<std::uint32_t>> goal_agenda(const LandmarkGraph& graph);

// A first plan (with LM-count over the landmarks from `start`), then shorter
// ones by weighted passes with falling weights (LAMA's restarts, on h_FF
// alone: on small tasks they spend their whole budget, and LM-count made
// each of their states half again as dear for the same plans) within the
// improvement budget, each shortened by action elimination. The first plan
// follows the goal agenda when it has more than one entry: a greedy search
// from `start` to its first entry, from there to its first two, and so on,
// each with the landmarks of its own goals; the searches are small where a
// task's goals must be reached in an order (stacking a tower from the
// bottom), and a task with many ground actions is then planned in a few
// thousand states. When one of them fails within half of `max_expansions`,
// one greedy search of the whole task follows. The improvement budget is
// `improvement_expansions`, at most `improvement_ratio` times what the first
// plan took and at most `improvement_work` over the number of ground
// actions, when those are set.
Pass plan_with_improvements(const GroundTask& task, FfHeuristic& heuristic, const State& start,
                            const Goals& goals, const ForwardSearchLimits& limits);

}  // namespace ipem::plugins::guides::ground

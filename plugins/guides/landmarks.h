#pragma once
// Fact landmarks of a ground task from one start state, and their
// orderings: what the landmark-count heuristic (landmark_count.h) counts.
// Internal to plugins/common.
//
// A landmark is a fact that every plan from the start state makes true at
// some point (Hoffmann, Porteous & Sebastia 2004). They are found by
// backchaining from the goals under the delete relaxation, as in Richter,
// Helmert & Westphal 2008: for a landmark L false in the start state, its
// possible first achievers are the actions adding L whose preconditions
// are all reachable, relaxed, without any action that adds L; a fact every
// one of them needs is a landmark too, greedy-necessarily ordered before L
// (it holds just before L first becomes true). Only facts are found, no
// disjunctive landmarks.
//
// Reasonable orderings (Hoffmann et al. 2004's approximation): A before B
// when achieving A is impossible while B holds (B interferes with A), so
// that achieving B first means achieving it again. Asked for a goal B and
// every other landmark A, and for a landmark B greedy-necessarily before
// some C and the other landmarks before C (and theirs) as A. B interferes
// with A when they are mutex, when every achiever of A deletes B or adds a
// fact mutex with B, or when a fact greedy-necessarily before A is mutex
// with B; mutexes are those of the task's invariants (invariants.h) that
// hold in the start state.
//
// Cost: one relaxed exploration per landmark false in the start state,
// each linear in the ground task's size at worst; it stops once the
// preconditions of the landmark's achievers are reached.

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "plugins/guides/ground_search.h"
#include "plugins/guides/ground_task.h"

namespace ipem::plugins::guides::ground {

struct LandmarkGraph {
  using Ordering = std::pair<std::uint32_t, std::uint32_t>;  // (first, then), landmark ids

  std::vector<std::uint32_t> facts;        // landmark i is the fact facts[i]
  std::vector<std::uint8_t> goal;          // landmark i is a goal fact
  std::vector<Ordering> greedy_necessary;  // ascending
  std::vector<Ordering> reasonable;        // ascending
  // Per fact of the task: its landmark id, or kNone.
  std::vector<std::uint32_t> of_fact;

  std::size_t size() const { return facts.size(); }
};

// Whether a fact of `task` (an atom, or the "false" fact of a negated one)
// holds in `state`.
inline bool fact_holds(const GroundTask& task, const std::uint64_t* state, std::uint32_t fact) {
  if (fact < task.atom_count) return holds(state, fact);
  return !holds(state, task.negated[fact - task.atom_count]);
}

// The landmarks of reaching `goals` from `start`, the goal facts first.
LandmarkGraph find_landmarks(const GroundTask& task, const std::uint64_t* start,
                             const Goals& goals);

}  // namespace ipem::plugins::guides::ground

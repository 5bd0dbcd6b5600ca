#pragma once
// The landmark-count heuristic (Richter & Westphal 2010, LAMA's), over a
// landmark graph (landmarks.h): the number of landmarks a state still has
// to reach. Internal to plugins/common.
//
// Path-dependent: each state the search registers gets a status from its
// parent's and the state itself, in the form of Fast Downward's current
// progression (Büchner, Keller, Eriksson & Helmert 2023). A landmark is
// past once it has held on the path; it is future when it is not past,
// when it held but no longer does and is a goal, when it no longer holds
// and is greedy-necessarily before a landmark that is not past yet, or
// when a landmark reasonably before it is not past yet. The value is the
// number of future landmarks. The preferred actions are the applicable
// ones that make an interesting landmark true, as in LAMA: one not past
// whose predecessors in the orderings all are (once all are past: a goal
// that does not hold).
//
// Memory: two bits per landmark and registered state.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "plugins/guides/landmarks.h"

namespace ipem::plugins::guides::ground {

class LandmarkCount {
 public:
  LandmarkCount(const GroundTask& task, const LandmarkGraph& graph);

  // Sets the status of state `id` from its parent's (kNone: a start
  // state) and the state's atoms; ids are the search's own, a parent's
  // status set before its children's.
  void progress(std::uint32_t id, std::uint32_t parent, const std::uint64_t* state);
  // The future landmarks of state `id`.
  std::uint64_t value(std::uint32_t id) const;
  // The actions of `applicable` that add an interesting landmark of state
  // `id`, appended to `preferred`.
  void preferred(std::uint32_t id, std::span<const std::uint32_t> applicable,
                 std::vector<std::uint32_t>& preferred) const;

 private:
  std::uint64_t* past(std::uint32_t id) { return &status_[id * 2 * words_]; }
  std::uint64_t* future(std::uint32_t id) { return &status_[(id * 2 + 1) * words_]; }
  const std::uint64_t* future(std::uint32_t id) const { return &status_[(id * 2 + 1) * words_]; }

  const GroundTask& task_;
  const LandmarkGraph& graph_;
  std::size_t words_;
  std::vector<std::uint64_t> status_;                  // per state: past bits, then future bits
  std::vector<std::uint64_t> holds_;                   // scratch: the landmarks holding in a state
  std::vector<std::uint32_t> parents_, parent_begin_;  // per landmark: those ordered before it
  mutable std::vector<std::uint64_t> interesting_;     // scratch
};

}  // namespace ipem::plugins::guides::ground

#pragma once
// The constraint problem behind grounding.h, free of plans: variables with
// finite domains of objects, pairwise differences (separations) and
// forbidden tuples (a closed-world range's atom must not be a fact of the
// world). Solved by backtracking, most constrained variable first, values
// ascending, with forward checking, one connected group at a time so that
// one hard group does not multiply the work of the others. Everything is
// tried in a fixed order, so the answer is deterministic.

#include <cstddef>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "blackboard/schema.h"

namespace ipem::solution {

// The values of `variables` (distinct indices) must not equal any row of
// `rows` (each as long as `variables`) all at once.
struct ForbiddenTuples {
  std::vector<std::size_t> variables;
  std::vector<std::vector<blackboard::ObjectId>> rows;
};

// One problem: build it, then solve().
class GroundingSearch {
 public:
  // `domains` ascending, one per variable; `differences` pairs of distinct
  // variable indices.
  GroundingSearch(std::vector<std::vector<blackboard::ObjectId>> domains,
                  const std::vector<std::pair<std::size_t, std::size_t>>& differences,
                  std::vector<ForbiddenTuples> tuples);

  // What stood in the way when solve() failed: the variables of one group
  // that has no solution and the constraints (indices into `tuples`) that
  // limit them.
  struct Failure {
    std::vector<std::size_t> variables;  // ascending
    std::vector<std::size_t> tuples;     // ascending
  };
  // A value for every variable, or the first group without one.
  std::optional<Failure> solve();
  blackboard::ObjectId value(std::size_t variable) const { return value_[variable]; }
  std::span<const blackboard::ObjectId> initial_domain(std::size_t variable) const {
    return initial_domains_[variable];
  }

 private:
  using Domain = std::vector<blackboard::ObjectId>;
  // Old domains to put back when a choice is retracted.
  using Trail = std::vector<std::pair<std::size_t, Domain>>;

  bool solve_group(const std::vector<std::size_t>& group);
  bool extend(const std::vector<std::size_t>& group, std::size_t done);
  // Applies the consequences of the latest assignments to the unassigned
  // variables; false when one is left without a value.
  bool propagate_difference(std::size_t variable, Trail& trail);
  bool propagate_tuples(std::size_t tuple, Trail& trail);
  bool remove_value(std::size_t variable, blackboard::ObjectId object, Trail& trail);

  std::vector<Domain> initial_domains_;
  std::vector<Domain> domains_;  // ascending
  std::vector<std::vector<std::size_t>> neighbours_;
  std::vector<ForbiddenTuples> tuples_;
  std::vector<std::vector<std::size_t>> tuples_of_;  // per variable
  std::vector<blackboard::ObjectId> value_;
  std::vector<bool> assigned_;
};

}  // namespace ipem::solution

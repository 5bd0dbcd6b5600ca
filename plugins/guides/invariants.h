#pragma once
// Mutex invariants of a domain, found on its action schemas: sets of atoms
// of which at most one holds in any state reached from a state where at
// most one holds. The landmark orderings (landmarks.h) ask them which
// facts cannot hold together.
//
// The synthesis follows Helmert 2009 (Fast Downward's translator), in a
// simpler form. An invariant has k parameters and one part per predicate;
// a part places the parameters at k of the predicate's argument positions
// and counts over at most one more. Its instances are the groups of ground
// atoms that agree on the parameters. It holds when every action is
// balanced: whenever an action makes an atom of a group true that was
// false, its precondition needs another atom of the same group that it
// deletes; and no action makes two atoms of one group true. Candidates
// start from every fluent predicate with at most one counted position; an
// unbalanced action refines a candidate with a part for one of the atoms
// its precondition needs and it deletes, and the refined candidates are
// checked in turn, breadth first, until none is left or a fixed number
// were checked.
//
// The check is on schemas, so it reasons about which parameters may be the
// same object: it uses the precondition's equalities and inequalities,
// that an atom the action adds is false before (else it is no change), and
// that a state of the invariant never has two atoms of one group, and
// assumes that distinct parameters may be equal objects otherwise. Any
// doubt counts as unbalanced, so an invariant it keeps holds; it may miss
// some.
//
// Whether a group holds in a state (at most one of its atoms true) is the
// caller's test: the landmarks check the start state of their search.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "blackboard/schema.h"

namespace ipem::plugins::guides {

inline constexpr std::uint32_t kNoPosition = std::numeric_limits<std::uint32_t>::max();

// One predicate's share of an invariant.
struct InvariantPart {
  blackboard::PredicateId predicate = 0;
  std::vector<std::uint32_t> order;     // argument position of each invariant parameter
  std::uint32_t counted = kNoPosition;  // the one other argument position, if any
  friend bool operator==(const InvariantPart&, const InvariantPart&) = default;
  friend auto operator<=>(const InvariantPart&, const InvariantPart&) = default;
};

struct Invariant {
  std::vector<InvariantPart> parts;  // ascending by predicate, one per predicate
  std::size_t parameter_count() const { return parts.empty() ? 0 : parts.front().order.size(); }
  friend bool operator==(const Invariant&, const Invariant&) = default;
};

// The invariants of `domain`'s actions, synthetic ones left out; only
// those with more than one atom per group.
std::vector<Invariant> find_invariants(const blackboard::Domain& domain);

}  // namespace ipem::plugins::guides

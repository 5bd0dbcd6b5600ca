#pragma once
// Families of generated planning problems for bench/repair_latency
// (docs/performance.md, "Repair latency"), and what a third party can do to
// their worlds.
//
// A family is one domain of examples/domains and a generator of its
// problems: a size (blocks, packages, crates) and a seed give one problem,
// the same text on every machine, so a run can be reproduced exactly
// (repair_latency --write-problems writes them for `ipem plan`). Each family
// also knows how a third party moves one of its objects behind the
// planner's back (the paper's mischievous baby, generalised): a block onto
// another block or a free place, a package to another location, a crate
// onto another surface.
//
// The four families: `arm` and `places` (bench/blocks_problems.h), `logistics`
// (bench/logistics_problems.h) and `depot` (bench/depot_problems.h).

#include <cstdint>
#include <optional>
#include <random>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "blackboard/schema.h"

namespace ipem::bench {

// The world as it truly is (the simulator's atoms), which a third party may
// look at; the planner never does.
using WorldState = std::set<blackboard::GroundAtom>;

// A change of the world behind the planner's back: what stops being true,
// what becomes true (one PDDL effect: deletes first), and a line saying what
// happened.
struct WorldEvent {
  std::vector<blackboard::GroundAtom> removed;
  std::vector<blackboard::GroundAtom> added;
  std::string text;
};

class ProblemFamily {
 public:
  virtual ~ProblemFamily() = default;

  virtual std::string_view name() const = 0;
  // The domain file, relative to the project's source folder.
  virtual std::string_view domain_file() const = 0;
  // What a size counts ("blocks", "packages", "crates"), and the smallest
  // size the generator accepts.
  virtual std::string_view size_unit() const = 0;
  virtual int min_size() const = 0;
  // The effector counts a run uses when the command line names none: one
  // for the blocks worlds (one arm), several for the worlds with several
  // vehicles or hoists.
  virtual std::vector<int> default_effectors() const = 0;

  // The PDDL text of problem `seed` of size `size` (>= min_size()).
  virtual std::string generate_problem(int size, int seed) const = 0;

  // A third party moves one object of `state`, chosen with `random`, that
  // no running action uses: no object of `busy` is moved, stood on or
  // uncovered. The choice depends on `random` and on the atoms of `state`,
  // never on their order. None when nothing can be moved.
  virtual std::optional<WorldEvent> third_party_move(const blackboard::PlanningTask& task,
                                                     const WorldState& state,
                                                     const std::set<blackboard::ObjectId>& busy,
                                                     std::mt19937& random) const = 0;
};

// Every family, in the order reports list them: arm, places, logistics, depot.
std::span<const ProblemFamily* const> all_families();
const ProblemFamily* find_family(std::string_view name);
// "arm, places, logistics, depot", for messages.
std::string family_names();

// ---- for the generators ----

// Throws std::invalid_argument when the domain has no such predicate.
blackboard::PredicateId predicate_named(const blackboard::PlanningTask& task,
                                        std::string_view name);
std::string object_name(const blackboard::PlanningTask& task, blackboard::ObjectId object);
// True when `object` is of type `type` or one below it.
bool is_a(const blackboard::PlanningTask& task, blackboard::ObjectId object, std::string_view type);
// The atoms of `state` with predicate `predicate`, in their (sorted) order.
std::vector<const blackboard::GroundAtom*> atoms_of(const WorldState& state,
                                                    blackboard::PredicateId predicate);

// Items stacked in towers, bottom first, on a base (a table place, a pallet).
struct Tower {
  int base = 0;
  std::vector<int> items;
};
// Items 0..items-1 in between 1 and `most` random towers, on distinct random
// bases among 0..bases-1 (`most` <= bases unless bases is 1: then every
// tower stands on base 0, an unbounded table).
std::vector<Tower> random_towers(int items, int most, int bases, std::mt19937& random);

template <typename T>
const T& pick(const std::vector<T>& choices, std::mt19937& random) {
  return choices[std::uniform_int_distribution<std::size_t>(0, choices.size() - 1)(random)];
}

}  // namespace ipem::bench

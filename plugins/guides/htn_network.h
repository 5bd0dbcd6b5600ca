#pragma once
// The inside of the progression HTN search (htn_search.h), shared by its
// files: ground tasks, method instances, task networks and search nodes
// (this header), the search class (htn_engine.h), grounding of tasks and
// methods (htn_grounding.cc), the network operations (htn_network.cc) and
// the search loop with its reconstruction (htn_search.cc). Not part of the
// guides' interface: include htn_search.h.
//
// Ground tasks are interned lazily: a ground action (schema + objects) once
// with its precondition and effects as atom ids of the relaxed exploration
// from the start state (an atom outside it never holds); a ground compound
// task (task + objects) once with the list of its method instances, made
// the first time a network holds it. A method instance is a method and a
// binding that pass the static pruning; its subtasks are ground.
//
// Networks: tasks (ground references, compound ones tagged in the lowest
// bit) and the ordering as sorted (before, after) index pairs. A
// decomposed task's successors are inherited only by the method's last
// subtasks (those no other subtask of the method follows), which keeps the
// transitive closure without piling up implied pairs.
//
// Branching (after Höller et al. 2020): when a task without predecessors is
// compound and none of its methods has a precondition, its decompositions
// commute with every other progression, so the node's children are just
// its method instances. Otherwise the children are every applicable
// primitive task without predecessors, and every method instance of every
// compound task without predecessors whose precondition holds in the
// node's state: the synthetic precondition action is applied at once, as
// the next step of the sequence. The decomposition found is valid: the
// precondition action follows the compound task's predecessors (the task
// had none left) and precedes its subtasks. Nothing is lost either: a
// solution applying it at some later point is found by decomposing the
// task at that point, which the search tries too. When the decomposed task
// is the only task without predecessors and the method's subtasks begin
// with a single primitive one, that one must be applied next; an instance
// for which it is not applicable in the state is left out.
//
// Search: greedy best-first on h = the least number of primitive steps the
// network's tasks need (task_costs.h; per ground compound task the least
// over its instances) plus the number of goals that do not hold, FIFO
// among equals, with duplicate detection on (state, network).

#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "blackboard/schema.h"
#include "plugins/heuristics/relaxed_costs.h"

namespace ipem::plugins::guides::htn {

namespace bb = ipem::blackboard;

inline constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
inline constexpr bb::ObjectId kUnbound = std::numeric_limits<bb::ObjectId>::max();

inline bool holds(const std::vector<std::uint64_t>& state, std::uint32_t atom) {
  return (state[atom >> 6] >> (atom & 63)) & 1U;
}

struct GroundAction {
  bb::ActionId action = 0;
  std::vector<bb::ObjectId> args;
  bool possible = true;  // relaxed-reachable preconditions, equalities hold
  std::vector<std::uint32_t> positive, negative, adds, deletes;
};

struct MethodInstance {
  bb::MethodId method = 0;
  std::vector<bb::ObjectId> binding;
  std::uint32_t precondition = kNone;   // ground action
  std::vector<std::uint32_t> subtasks;  // task references, in the method's order
  std::vector<std::pair<std::uint32_t, std::uint32_t>> orderings;
  std::vector<std::uint32_t> sinks;       // subtasks no other subtask follows
  std::uint32_t first_primitive = kNone;  // the only first subtask, when primitive
  double cost = 0;
};

struct GroundCompound {
  bb::CompoundTaskId task = 0;
  std::vector<bb::ObjectId> args;
  bool expanded = false;
  std::vector<MethodInstance> instances;
  double cost = heuristics::kInfiniteCost;
};

inline bool is_compound(std::uint32_t ref) { return ref & 1U; }
inline std::uint32_t ref_id(std::uint32_t ref) { return ref >> 1; }
inline std::uint32_t primitive_ref(std::uint32_t id) { return id << 1; }
inline std::uint32_t compound_ref(std::uint32_t id) { return (id << 1) | 1U; }

struct KeyHash {
  template <typename Word>
  std::size_t operator()(const std::vector<Word>& key) const noexcept {
    std::uint64_t h = 0x9e3779b97f4a7c15ULL;
    for (const std::uint64_t v : key) {
      h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
      h *= 0xff51afd7ed558ccdULL;
    }
    return static_cast<std::size_t>(h ^ (h >> 33));
  }
};

struct Network {
  std::vector<std::uint32_t> tasks;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;  // sorted, unique
  std::vector<std::uint32_t> tags;  // decomposition nodes, when reconstructing
};

// Removes task i, which has no predecessors; returns its successors'
// indices after the removal.
std::vector<std::uint32_t> remove_task(Network& net, std::uint32_t i);

// Sorts the orderings and drops repeated ones.
void normalize(Network& net);

// Replaces task i by the instance's subtasks; `tags` (if reconstructing)
// are their decomposition nodes.
void decompose_task(Network& net, std::uint32_t i, const MethodInstance& instance,
                    std::span<const std::uint32_t> tags);

struct SearchNode {
  std::uint32_t state = 0;
  Network network;
  std::uint32_t parent = kNone;
  // How it was made from its parent: the task progressed, and for a
  // decomposition the instance (kNone for a primitive task). For a root,
  // `instance` is the binding of the initial network.
  std::uint32_t task = kNone;
  std::uint32_t instance = kNone;
};

}  // namespace ipem::plugins::guides::htn

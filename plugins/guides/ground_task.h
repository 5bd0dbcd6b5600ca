#pragma once
// The ground task the forward search (forward_search.h) runs on: every
// relaxed-reachable instance of the non-synthetic actions, as flat id lists
// over atoms and over the heuristic's facts. Internal to plugins/common.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "blackboard/plan_types.h"
#include "blackboard/schema.h"
#include "plugins/common/grounding.h"
#include "plugins/guides/forward_search.h"

namespace ipem::plugins::guides::ground {

inline constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
// The schema of the ground actions a lifted goal compiles into.
inline constexpr blackboard::ActionId kGoalAction = kNone;

// Lists of ids stored back to back: list i is items[begin[i], begin[i + 1]).
class FlatLists {
 public:
  void add(std::span<const std::uint32_t> list) {
    items_.insert(items_.end(), list.begin(), list.end());
    begin_.push_back(static_cast<std::uint32_t>(items_.size()));
  }
  std::span<const std::uint32_t> operator[](std::size_t i) const {
    return std::span<const std::uint32_t>(items_).subspan(begin_[i], begin_[i + 1] - begin_[i]);
  }
  std::size_t size() const { return begin_.size() - 1; }

 private:
  std::vector<std::uint32_t> begin_{0};
  std::vector<std::uint32_t> items_;
};

// The ground task. States are bitsets over the atoms [0, atom_count). The
// heuristic works on facts: the atoms, then one fact "atom is false" for
// each atom some negative precondition or goal mentions, so that the
// delete relaxation still sees what those need (added by the deletes).
struct GroundTask {
  std::size_t atom_count = 0;
  std::size_t fact_count = 0;
  std::vector<std::uint32_t> negation;  // per atom: its "false" fact, or kNone
  std::vector<std::uint32_t> negated;   // per "false" fact - atom_count: its atom

  // Per ground action.
  std::vector<blackboard::ActionId> schema;
  FlatLists bindings, positive, negative, adds, deletes;  // atoms
  FlatLists pre_facts, add_facts;                         // facts
  FlatLists consumers;                // per fact: the actions with it among pre_facts
  FlatLists achievers;                // per fact: the actions with it among add_facts
  std::vector<std::uint32_t> no_pre;  // actions without pre_facts

  // Mutex groups (invariants.h) of the atoms: per atom, the ids of the
  // groups it is in, ascending; a group's atoms exclude each other in
  // every state reached from one where at most one holds.
  FlatLists groups_of_atom;
  std::size_t mutex_group_count = 0;

  std::vector<std::uint32_t> positive_goals, negative_goals;  // atoms
  std::vector<std::uint32_t> goal_facts;                      // distinct

  std::size_t action_count() const { return schema.size(); }

  // The atoms by their ids (a lifted goal's goal atom, the last id, is not
  // among them), for mapping the blackboard's atoms onto the task's.
  std::shared_ptr<const common::GroundAtomIndex> atoms;
};

// Grounds every relaxed-reachable instance of the non-synthetic actions
// into `out` and the atoms of `state` into `start`; false when a positive
// goal is unreachable even so. A lifted goal (when not null) takes the
// place of `goals`: one more atom, the goal atom, is the only goal, added by
// one kGoalAction action per reachable instance of the goal (so a goal
// state is one step past a state where some instance holds).
bool ground_task(const blackboard::PlanningTask& task,
                 std::span<const blackboard::GroundAtom> state, std::span<const GroundGoal> goals,
                 const LiftedGoal* lifted, GroundTask& out, std::vector<std::uint32_t>& start);

}  // namespace ipem::plugins::guides::ground

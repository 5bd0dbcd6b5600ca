#pragma once
// Matching one decomposed task (or the roots) against a task network: is
// there a one-to-one map from the children to the network's subtasks and a
// binding of the network's parameters under which every child is its
// subtask, the task is the method's :task, types and :constraints hold and,
// when asked, the orderings, the method precondition and the placement of
// children without steps hold too? The search tries every map the task
// names and arguments allow (the IPC format lists children in any
// topological order) and reports the most advanced failure when none works.
// Children with steps are matched first, in execution order, and every
// choice is checked at once against the orderings, constraints and windows
// it already decides, so wrong choices fail early; a search that still grows
// past kSearchLimit choices gives up and says so instead of running for ever.

#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "blackboard/schema.h"
#include "solution/decomposition_tree.h"
#include "solution/ground_state.h"
#include "solution/validation_text.h"

namespace ipem::solution {

// A method's network, or the problem's initial one (no head, no precondition).
struct NetworkSpec {
  std::string name;  // "method m-deliver", "the initial task network"
  const std::vector<blackboard::Parameter>* parameters = nullptr;
  const blackboard::TaskCall* head = nullptr;
  const blackboard::Condition* precondition = nullptr;
  const blackboard::TaskNetwork* network = nullptr;
};

// The states a matched task covers: its precondition is checked in state
// `first`, and children without steps must find a state in [first, last].
struct StateWindow {
  std::size_t first = 0;
  std::size_t last = 0;
  std::string precondition_phrase;  // "before step 4", "in the initial state"
};

// What the matcher needs to know about the plan around it.
struct MatchContext {
  const blackboard::PlanningTask& task;
  const SolutionPlan& plan;
  const DecompositionTree& tree;
  const StateTimeline& states;
  // Whether the subtree of a node without steps fits in state `state`, and
  // why not (asked only after it answered false).
  std::function<bool(std::size_t node, std::size_t state)> fits_at;
  std::function<std::string(std::size_t node, std::size_t state)> why_not_at;
  // The first state after `state` in which fits_at(node, ...) may answer
  // differently (StateTimeline::kNever if in none): the answer depends on
  // the state only through the atoms the subtree's preconditions read.
  std::function<std::size_t(std::size_t node, std::size_t state)> next_candidate;
};

// How the children's order in the plan constrains the map. The format
// itself allows any order; the IPC 2020 verifier matches them in the order
// written, each to a subtask whose predecessors are matched already, so a
// plan it accepts has a map under which the written order is a
// linearization of the network's orderings (network_order.h).
enum class Listing : std::uint8_t { kAnyOrder, kAsWritten };

// One search for one task (or the roots); build, match(), read failure().
class NetworkMatcher {
 public:
  static constexpr std::size_t kSearchLimit = 1'000'000;

  // `head_task`/`head_args`: the decomposed task (ignored without a head).
  // Without a window only the state-independent conditions are checked.
  NetworkMatcher(const MatchContext& context, const NetworkSpec& spec,
                 blackboard::CompoundTaskId head_task,
                 std::span<const blackboard::ObjectId> head_args,
                 std::span<const std::size_t> children, std::optional<StateWindow> window,
                 Listing listing = Listing::kAnyOrder);

  bool match();
  // Why match() failed: the failure of the attempt that got furthest.
  const std::string& failure() const { return failure_; }

 private:
  // How far an attempt got: past more children, then to a later stage,
  // makes a better explanation.
  enum class Stage : std::uint8_t {
    kHead,
    kChildren,
    kConstraints,
    kOrdering,
    kPrecondition,
    kPlacement
  };

  void fail(Stage stage, std::size_t depth, std::string message);
  bool bind(Binding& binding, std::uint32_t parameter, blackboard::ObjectId value) const;
  bool unify(Binding& binding, const blackboard::TaskCall& call,
             std::span<const blackboard::ObjectId> args) const;
  bool match_head(Binding& binding);
  bool match_children(std::size_t depth, Binding& binding);
  // What assigning `child` to `subtask` already breaks, if anything.
  std::optional<std::pair<Stage, std::string>> check_choice(std::size_t child,
                                                            std::uint32_t subtask,
                                                            const Binding& binding) const;
  bool check_complete(Binding& binding);
  // Finds values for the unbound parameters (in order) under which the
  // equalities hold and, with `literals`, the literals hold in `state`.
  bool find_free_values(Binding& binding, const std::vector<std::uint32_t>& free, std::size_t k,
                        const std::vector<const blackboard::Equality*>& equalities,
                        const std::vector<blackboard::Literal>* literals, std::size_t state) const;
  bool holds_where_ground(const Binding& binding,
                          const std::vector<const blackboard::Equality*>& equalities,
                          const std::vector<blackboard::Literal>* literals,
                          std::size_t state) const;
  std::optional<std::string> check_constraints(Binding& binding,
                                               const std::vector<std::uint32_t>& free) const;
  std::optional<std::string> check_orderings() const;
  std::optional<std::string> check_precondition(Binding& binding,
                                                const std::vector<std::uint32_t>& free) const;
  std::optional<std::string> check_placement() const;
  std::optional<std::string> ordering_violation(std::uint32_t before, std::uint32_t after) const;
  // With Listing::kAsWritten: whether (< before after) puts the child of
  // `after` before the child of `before` in the written order.
  std::optional<std::string> listing_violation(std::uint32_t before, std::uint32_t after) const;
  std::optional<std::string> violated_ground_constraint(const Binding& binding) const;
  // The states an empty subtask may take given its assigned siblings with
  // steps (and the window); first > last when there is none.
  std::pair<std::size_t, std::size_t> empty_window(std::uint32_t subtask) const;
  std::string no_state_message(std::size_t child, std::size_t first, std::size_t last) const;
  std::string describe_child(std::size_t child) const;
  std::string subtask_name(std::uint32_t subtask) const;

  const MatchContext& context_;
  const NetworkSpec& spec_;
  blackboard::CompoundTaskId head_task_;
  std::span<const blackboard::ObjectId> head_args_;
  std::span<const std::size_t> children_;
  std::optional<StateWindow> window_;
  Listing listing_;
  SchemaText text_;
  std::vector<std::vector<blackboard::ObjectId>> candidates_;  // per parameter, fitting objects
  std::vector<const blackboard::Equality*> all_equalities_;    // constraints and precondition's
  // The map being built: the subtask of each child and the child of each subtask.
  std::vector<std::uint32_t> subtask_of_child_;
  std::vector<std::size_t> child_of_subtask_;
  std::vector<std::size_t> order_;  // children in matching order
  std::size_t choices_ = 0;
  bool gave_up_ = false;
  std::optional<std::pair<std::size_t, Stage>> best_;  // (depth, stage)
  std::string failure_;
};

}  // namespace ipem::solution

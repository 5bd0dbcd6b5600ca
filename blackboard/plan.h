#pragma once
// The partial plan of paper section 3.2 (TWEAK's, extended with the CWD and
// execution states) as it lives on the blackboard. Every mutation goes
// through Plan, becomes an Event in its log, is delivered to subscribers and
// can be undone exactly; knowledge sources read it through const accessors.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "blackboard/codesignation.h"
#include "blackboard/events.h"
#include "blackboard/ordering.h"
#include "blackboard/plan_changes.h"
#include "blackboard/plan_types.h"
#include "blackboard/schema.h"

namespace ipem::blackboard {

// Hashes a ground atom for the CWD's "is this fact true now" lookup.
struct GroundAtomHash {
  std::size_t operator()(const GroundAtom& atom) const noexcept;
};

// A plan over one PlanningTask (which must outlive it). Steps, ranges and CWD
// slots have dense ids; removal marks an entry dead and never reuses its id,
// only undo gives ids back. BEGIN (step 0) produces the CWD, END (step 1)
// consumes the goals, and every other step is ordered between them.
//
// Decomposition: expand() takes a compound step out of the active plan (it is
// no longer alive and has no orders; its orders pass to the children) but
// keeps it as the parent of its children, so the decomposition tree stays
// readable for the HDDL plan printer.
//
// Operations that would be inconsistent (a cycle, a failing binding, a bad
// index) return false / nullopt and record nothing. Listeners must not mutate
// the plan; they are called after each event is applied or undone.
class Plan {
 public:
  using Listener = std::function<void(const Event& event, bool undone)>;
  using SubscriptionId = std::uint32_t;

  // Builds BEGIN with the problem's init as CWD, END with the goal, and for
  // HDDL problems the initial task network between them. END's arguments
  // are one fresh variable per goal parameter (Problem::goal_parameters,
  // typed by it; variable_origin gives (kEndStep, i)), its preconditions the
  // goal's literals over them, and the goal's (in)equalities are posted on
  // them without owner. Throws std::invalid_argument when the problem
  // cannot be represented (a goal term naming nothing, goal equalities that
  // can never hold, a goal variable no object fits, an inconsistent network
  // constraint or ordering).
  explicit Plan(const PlanningTask& task);
  Plan(const Plan&) = delete;
  Plan& operator=(const Plan&) = delete;
  Plan(Plan&&) = default;
  Plan& operator=(Plan&&) = default;
  ~Plan() = default;

  const PlanningTask& task() const { return *task_; }
  const Domain& domain() const { return task_->domain; }
  const Problem& problem() const { return task_->problem; }
  const OrderGraph& orders() const { return order_; }
  const Codesignation& bindings() const { return bindings_; }
  // Whether some action schema of the domain has an effect of `predicate`
  // with sign `positive`. When none has, no step can ever make it so: a
  // range protecting in-city(a, c) (never deleted) has no possible threat,
  // and the threat tests that look for one across a plan skip it at once.
  bool has_effect_of(PredicateId predicate, bool positive) const {
    const std::size_t slot = 2 * std::size_t{predicate} + (positive ? 1 : 0);
    return slot < effect_signs_.size() && effect_signs_[slot];
  }

  // ---- steps ----
  // New steps with one fresh variable per schema parameter (typed by it,
  // Ivars flagged), between BEGIN and END. `bind_to`, when not empty, has one
  // node per parameter to codesignate the argument with (kFreshVariable
  // skips one); these and the schema's precondition equalities are owned by
  // step_owner(step). Nullopt, recording nothing, if a binding fails or a
  // parameter's type fits no object.
  std::optional<StepId> add_primitive_step(ActionId action, std::span<const VarId> bind_to = {});
  std::optional<StepId> add_compound_step(CompoundTaskId task, std::span<const VarId> bind_to = {});
  // Excises a live step other than BEGIN/END: every range it produces or
  // consumes, the bindings it owns, then the step and its orders.
  bool remove_step(StepId step);
  // Forward transitions only, of live primitive steps: unexecuted ->
  // executing -> timed out.
  bool set_step_state(StepId step, StepState state);

  std::size_t step_count() const { return steps_.size(); }  // dead ones included
  bool alive(StepId step) const { return step < steps_.size() && steps_[step].alive; }
  std::vector<StepId> live_steps() const;  // ascending
  StepKind kind(StepId step) const { return steps_[step].kind; }
  // ActionId for primitive steps, CompoundTaskId for compound ones, 0 else.
  std::uint32_t schema(StepId step) const { return steps_[step].schema; }
  std::span<const VarId> args(StepId step) const { return steps_[step].args; }
  StepState state(StepId step) const { return steps_[step].state; }
  // BEGIN's effects are the CWD, index = CwdFactId, dead slots included (ask
  // cwd_fact_alive). END's preconditions are the goals.
  std::span<const PlanLiteral> preconditions(StepId step) const;
  std::span<const PlanLiteral> effects(StepId step) const;

  // ---- orders ----
  // Adds an explicit edge; true without an event when it is already explicit.
  bool add_order(StepId before, StepId after);
  // Removes an explicit edge between two steps other than BEGIN/END, unless
  // a live range from `before` to `after` relies on it.
  bool remove_order(StepId before, StepId after);
  bool necessarily_before(StepId a, StepId b) const { return order_.necessarily_before(a, b); }
  bool possibly_before(StepId a, StepId b) const { return order_.possibly_before(a, b); }

  // ---- codesignation ----
  // Both refuse, besides what Codesignation refuses, a constraint after
  // which some class could denote no object (a separation from a constant
  // removes that object from the class).
  bool codesignate(VarId a, VarId b, ConstraintOwner owner = kNoOwner);
  bool separate(VarId a, VarId b, ConstraintOwner owner = kNoOwner);
  // False, recording nothing, when `owner` holds no live constraint.
  bool withdraw(ConstraintOwner owner);
  // The world answered Ivar `node` (its sensing action ran, paper section
  // 5): from now on it is an ordinary variable, which a range from the
  // answer in the CWD may bind. It is not bound here: the answer reaches
  // the plan as a CWD fact like any other. False, recording nothing, when
  // `node` is not a declared Ivar that is still unsettled.
  bool settle_ivar(VarId node);
  // A fresh variable of no step, typed by `type` (which must outlive the
  // plan): e.g. a method parameter that an expansion shares among its
  // subtasks. One VariableAdded event; undo takes the node back.
  VarId add_variable(const TypeSpec& type);
  // The variables of the :htn block's parameters, in order.
  std::span<const VarId> network_variables() const { return network_variables_; }
  // The declared type of a variable node; null for constant nodes.
  const TypeSpec* variable_type(VarId node) const;
  // The step whose argument a variable is and the parameter index: (kNoStep,
  // i) for the :htn block's i-th parameter, (kNoStep, kNoParameter) for a
  // variable made by add_variable; nullopt for constant nodes.
  static constexpr std::uint32_t kNoParameter = std::numeric_limits<std::uint32_t>::max();
  std::optional<std::pair<StepId, std::uint32_t>> variable_origin(VarId node) const;

  // A constraint as posted, kept for dump() and withdraw bookkeeping.
  struct Constraint {
    bool equal = true;  // codesignation, else separation
    VarId lhs = 0;
    VarId rhs = 0;
    ConstraintOwner owner = kNoOwner;
    bool live = true;  // false once withdrawn
  };
  std::span<const Constraint> constraints() const { return constraints_; }

  // ---- ranges ----
  // Posts the explicit edge producer < consumer unless it exists (an order
  // that is only implied could vanish when the step in between is excised)
  // and codesignates the two atoms' arguments pairwise, owned by
  // range_owner(id). Same predicate and sign required.
  std::optional<RangeId> add_range(StepId producer, std::uint32_t effect, StepId consumer,
                                   std::uint32_t precondition);
  // A closed-world range: BEGIN supports the NEGATIVE precondition
  // `precondition` of `consumer` because its atom differs from every CWD
  // fact (PDDL's init is complete). Recorded as a Range with producer BEGIN
  // and effect kClosedWorldEffect, with the explicit edge BEGIN < consumer.
  // For each live CWD fact of the predicate that still possibly codesignates
  // with the atom and leaves exactly one argument position open (the others
  // already necessarily equal), it posts, owned by range_owner(id), the
  // separation of that argument from the fact's object. Nullopt, recording
  // nothing, when the precondition is positive, some live fact necessarily
  // codesignates with the atom, the separations are inconsistent, or some
  // live fact leaves two or more positions open: the caller must choose
  // first (post one such separation, e.g. owned by
  // range_owner(range_count()) so that the range adopts it).
  std::optional<RangeId> add_closed_world_range(StepId consumer, std::uint32_t precondition);
  bool closed_world(RangeId range) const {
    return ranges_[range].range.producer == kBeginStep &&
           ranges_[range].range.effect == kClosedWorldEffect;
  }
  // A closed-world range was made against CWD slots [0, horizon): those it
  // must keep apart from its atom. A fact that arrives later and only
  // possibly codesignates with the atom leaves the range fine as the
  // bindings stand; one that necessarily does makes it unsupported.
  CwdFactId closed_world_horizon(RangeId range) const { return ranges_[range].cwd_horizon; }
  // Every range records the CWD's slot count when it was made: facts in
  // slots at or above it reached the CWD after the range (the world added
  // them, or re-added them: a re-added fact gets a new slot).
  CwdFactId cwd_horizon(RangeId range) const { return ranges_[range].cwd_horizon; }
  // The world's clock on the blackboard: how many world events the log
  // holds (a CWD fact added or removed, an Ivar settled, a step timed out),
  // so undo turns it back. Every range records it when made: a range made
  // before the world's latest change (range_epoch < world_epoch) rests on
  // what the planner knew then, and repair may revisit it
  // (plugins/retract_range).
  std::uint64_t world_epoch() const { return world_epoch_; }
  std::uint64_t range_epoch(RangeId range) const { return ranges_[range].epoch; }
  bool made_before_world_change(RangeId range) const { return ranges_[range].epoch < world_epoch_; }
  // Which other producers are news to a range. Positions in the plan's
  // history are mark() values: an alternative producer reached the plan at
  // the position right after the event that made it one (a CWD fact's
  // CwdFactAdded, a step's StepStateChanged to executing; 0 for the facts
  // and steps the plan was built with), and it is news to `range` when it
  // came after range_news_after(range): after the range was made, or after
  // the latest keep_range of it. extend-range extends ranges from
  // unexecuted steps only to such news, so that a range the planner made
  // while its alternative was already there, or that the search chose to
  // keep, is not offered again for the same alternatives.
  std::size_t range_news_after(RangeId range) const { return ranges_[range].news_after; }
  std::size_t cwd_fact_added_at(CwdFactId fact) const { return cwd_[fact].added_at; }
  // 0 for a step that has not started (and for BEGIN, executed from the start).
  std::size_t step_started_at(StepId step) const { return steps_[step].started_at; }
  // Records that the producers that reached the plan so far are no longer
  // news to live `range` (one RangeKept event, undone exactly): the search
  // declined to extend it to them. False, recording nothing, for a range
  // that is not live.
  bool keep_range(RangeId range);
  // The argument positions at which an atom with arguments `args` and CWD
  // fact `fact` possibly but not necessarily agree, ascending; nullopt when
  // some position can never agree (the atoms necessarily differ). Empty
  // means the atoms necessarily codesignate. `args` must have the fact's
  // arity.
  std::optional<std::vector<std::uint32_t>> open_positions(std::span<const VarId> args,
                                                           CwdFactId fact) const;
  // Removes the range and withdraws its bindings; the order stays.
  bool remove_range(RangeId range);
  std::size_t range_count() const { return ranges_.size(); }  // dead ones included
  const Range& range(RangeId range) const { return ranges_[range].range; }
  bool range_alive(RangeId range) const { return range < ranges_.size() && ranges_[range].alive; }
  std::span<const RangeId> ranges_produced_by(StepId step) const { return steps_[step].produced; }
  std::span<const RangeId> ranges_consumed_by(StepId step) const { return steps_[step].consumed; }
  std::span<const RangeId> ranges_from_cwd_fact(CwdFactId fact) const { return cwd_[fact].ranges; }
  // For a closed-world range, what BEGIN supplies is the consumed literal.
  PlanLiteral produced_literal(RangeId range) const;
  PlanLiteral consumed_literal(RangeId range) const;
  // A live range from BEGIN whose CWD fact was removed (the paper's
  // unsupported range flaw; a re-added fact gets a new slot, so the range
  // stays unsupported until it is re-linked), or a live closed-world range
  // whose atom a live CWD fact now necessarily codesignates with (the world
  // added it).
  bool range_unsupported(RangeId range) const;
  std::vector<RangeId> unsupported_ranges() const;

  // ---- current world description ----
  // Nullopt, recording nothing, if the atom is already in the CWD or names
  // an unknown predicate/object or has the wrong arity.
  std::optional<CwdFactId> add_cwd_fact(const GroundAtom& atom);
  bool remove_cwd_fact(const GroundAtom& atom);
  std::optional<CwdFactId> find_cwd_fact(const GroundAtom& atom) const;
  bool in_cwd(const GroundAtom& atom) const { return cwd_index_.contains(atom); }
  std::size_t cwd_slot_count() const { return cwd_.size(); }
  const GroundAtom& cwd_fact(CwdFactId fact) const { return cwd_[fact].atom; }
  bool cwd_fact_alive(CwdFactId fact) const { return fact < cwd_.size() && cwd_[fact].alive; }

  // ---- decomposition ----
  // Records that live compound `step` was expanded by `method` into
  // `children`, child i being the instance of subtask i of the method's
  // network (same kind and schema; live, parentless, not BEGIN/END). Every
  // explicit order of the compound is passed on to each child (OrderAdded
  // events), then the compound leaves the active plan (StepExpanded).
  bool expand(StepId step, MethodId method, std::vector<StepId> children);
  bool expanded(StepId step) const { return steps_[step].expanded; }
  std::optional<MethodId> expansion_method(StepId step) const;
  std::span<const StepId> children(StepId step) const { return steps_[step].children; }
  StepId parent(StepId step) const { return steps_[step].parent; }  // kNoStep for roots
  // The steps made for the :htn subtasks, subtask order.
  std::span<const StepId> network_steps() const { return network_steps_; }

  // ---- events ----
  const std::vector<Event>& events() const { return events_; }
  std::size_t mark() const { return events_.size(); }
  // Undoes the events after `mark`, newest first, notifying each (undone).
  void undo_to(std::size_t mark);
  SubscriptionId subscribe(EventMask kinds, Listener listener);
  bool unsubscribe(SubscriptionId id);
  // What the events after `mark` (up to mark()) changed, for knowledge
  // sources that detect again only where the plan changed (plan_changes.h;
  // plan_changes.cc). The cost is that of the events and of the classes and
  // closure rows they touched, not of the plan. Throws std::out_of_range for
  // a mark in the future.
  PlanChanges changes_since(std::size_t mark) const;

  // ---- text ----
  // Canonical, deterministic text of the whole state (see plan_dump.cc).
  std::string dump() const;
  // `move(a, ?x12)`, `BEGIN`, `END` (`END(?x7, r1)` when the goal has
  // variables): arguments named as PlanNamer does.
  std::string step_name(StepId step) const;

 private:
  friend struct PlanTestAccess;  // tests build deliberately broken plans

  struct StepRecord {
    StepRecord() = default;
    StepRecord(const StepRecord&) = delete;  // literals point into node storage
    StepRecord& operator=(const StepRecord&) = delete;
    StepRecord(StepRecord&&) noexcept = default;
    StepRecord& operator=(StepRecord&&) noexcept = default;

    StepKind kind = StepKind::kPrimitive;
    std::uint32_t schema = 0;
    StepState state = StepState::kUnexecuted;
    bool alive = true;
    bool expanded = false;
    std::vector<VarId> args;
    std::vector<VarId> literal_nodes;   // the literals' arguments, back to back
    std::vector<PlanLiteral> literals;  // preconditions, then effects
    std::uint32_t precondition_count = 0;
    std::vector<RangeId> produced;
    std::vector<RangeId> consumed;
    StepId parent = kNoStep;
    MethodId method = 0;
    std::vector<StepId> children;
    std::size_t started_at = 0;  // the history position after it started executing
  };
  struct RangeRecord {
    Range range;
    bool alive = true;
    CwdFactId cwd_horizon = 0;   // cwd_.size() when made
    std::uint64_t epoch = 0;     // world_epoch_ when made
    std::size_t made_at = 0;     // the history position after it was made
    std::size_t news_after = 0;  // range_news_after: made_at, or the latest keep_range
  };
  struct CwdRecord {
    GroundAtom atom;
    bool alive = true;
    std::vector<RangeId> ranges;
    std::size_t added_at = 0;  // the history position after it was added; 0 for the init
  };
  struct VariableRecord {
    const TypeSpec* type = nullptr;
    StepId step = kNoStep;
    std::uint32_t parameter = 0;
  };
  // What undoing one event needs besides the event itself.
  struct UndoRecord {
    std::size_t order_mark = 0;
    std::size_t binding_mark = 0;
    std::size_t constraint_count = 0;
    std::uint32_t producer_position = 0;  // RangeRemoved: positions in the lists
    std::uint32_t consumer_position = 0;
    std::uint32_t fact_position = 0;
    std::vector<std::uint32_t> withdrawn;  // BindingsWithdrawn: constraint indices
    std::size_t news_after = 0;            // RangeKept: the range's value before
  };
  struct Subscription {
    SubscriptionId id = 0;
    EventMask kinds = kNoEvents;
    Listener listener;
    bool active = true;
  };

  std::optional<StepId> add_step(StepKind kind, std::uint32_t schema,
                                 std::span<const VarId> bind_to);
  void instantiate(StepRecord& step) const;
  bool valid_node(VarId node) const { return node < bindings_.node_count(); }
  VarId term_node(const Term& term, std::span<const VarId> parameters) const;
  bool post_binding(bool equal, VarId a, VarId b, ConstraintOwner owner);
  bool range_literals_match(StepId producer, std::uint32_t effect, StepId consumer,
                            std::uint32_t precondition) const;
  void add_goal_variables(StepRecord& end_step);
  void build_initial_network();

  UndoRecord begin_record() const;
  // Restores the order graph, bindings and constraint list to `undo`'s marks
  // (a failed operation's tentative work, or the tail of an undone event).
  void rollback(const UndoRecord& undo);
  void record(const Event& event, UndoRecord undo);
  void revert(const Event& event, UndoRecord& undo);
  void notify(const Event& event, bool undone);

  const PlanningTask* task_;
  OrderGraph order_;
  Codesignation bindings_;
  std::vector<StepRecord> steps_;
  std::vector<RangeRecord> ranges_;
  std::vector<CwdRecord> cwd_;
  std::vector<PlanLiteral> begin_effects_;                               // one per CWD slot
  std::unordered_map<GroundAtom, CwdFactId, GroundAtomHash> cwd_index_;  // live slots
  std::vector<VariableRecord> variables_;  // indexed by node - object count
  std::vector<Constraint> constraints_;
  std::vector<VarId> network_variables_;
  std::vector<StepId> network_steps_;

  std::vector<Event> events_;
  std::vector<UndoRecord> undo_;
  std::deque<Subscription> subscriptions_;  // deque: stable while dispatching
  SubscriptionId next_subscription_ = 1;
  int dispatch_depth_ = 0;
  std::uint64_t world_epoch_ = 0;
  // has_effect_of, by 2 * predicate + positive: read off the domain once.
  std::vector<bool> effect_signs_;
};

// The literal accessors are on every knowledge source's hot path (threat
// checks read them for each step and range they compare): inline.
inline std::span<const PlanLiteral> Plan::preconditions(StepId step) const {
  const StepRecord& record = steps_[step];
  return std::span<const PlanLiteral>(record.literals).first(record.precondition_count);
}

inline std::span<const PlanLiteral> Plan::effects(StepId step) const {
  if (step == kBeginStep) return begin_effects_;
  const StepRecord& record = steps_[step];
  return std::span<const PlanLiteral>(record.literals).subspan(record.precondition_count);
}

inline PlanLiteral Plan::consumed_literal(RangeId range) const {
  const Range& r = ranges_[range].range;
  return preconditions(r.consumer)[r.precondition];
}

}  // namespace ipem::blackboard

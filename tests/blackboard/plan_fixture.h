#pragma once
// A tiny typed blocks world built by hand (no PDDL reader), shared by the
// plan, well-formedness and graph tests, and the back door those tests use to
// build deliberately broken plans.

#include <random>
#include <string>
#include <vector>

#include "blackboard/plan.h"
#include "blackboard/schema.h"

namespace ipem::blackboard {

// Types: object, location < object, block < location, table < location,
// gripper < object (no object has it). Objects: t (domain constant, table),
// a, b, c (blocks).
namespace blocks {
inline constexpr TypeId kLocation = 1, kBlock = 2, kTable = 3, kGripper = 4;
inline constexpr ObjectId kT = 0, kA = 1, kB = 2, kC = 3;
inline constexpr PredicateId kOn = 0, kClear = 1, kHolding = 2, kHandEmpty = 3;
// pick(?x - block ?y - location), put(?x - block ?y - location),
// sense(?x - block) with ?x an Ivar, grab(?g - gripper), put-table(?x - block)
// whose effect names the constant t.
inline constexpr ActionId kPick = 0, kPut = 1, kSense = 2, kGrab = 3, kPutTable = 4;
inline constexpr CompoundTaskId kMove = 0;
// m-move(?x ?y ?z): pick(?x, ?z) < put(?x, ?y); m-stay(?x ?y): no subtasks.
inline constexpr MethodId kMoveMethod = 0, kStayMethod = 1;
}  // namespace blocks

// The kinds of the events a plan recorded after `mark`, in order.
inline std::vector<EventKind> kinds_since(const Plan& plan, std::size_t mark) {
  std::vector<EventKind> kinds;
  for (std::size_t i = mark; i < plan.events().size(); ++i) kinds.push_back(plan.events()[i].kind);
  return kinds;
}

inline Literal literal(PredicateId predicate, std::vector<Term> args, bool positive = true) {
  return Literal{Atom{predicate, std::move(args)}, positive};
}
inline Term param(std::uint32_t i) { return Term::parameter(i); }
inline Term constant(ObjectId o) { return Term::constant(o); }
inline TypeSpec type(TypeId t) { return TypeSpec{{t}}; }

// The blocks task; with `htn`, a problem network move(a, b) < move(?p, c)
// with ?p != c, else no network.
inline PlanningTask make_blocks_task(bool htn = false) {
  using namespace blocks;
  PlanningTask task;
  Domain& d = task.domain;
  d.name = "blocks";
  auto sym = [&](const char* name) { return d.symbols.intern(name); };
  d.types = {{sym("object"), {}},
             {sym("location"), {0}},
             {sym("block"), {kLocation}},
             {sym("table"), {kLocation}},
             {sym("gripper"), {0}}};
  d.compute_subtype_closure();
  d.constants = {{sym("t"), {kTable}, {}}};
  d.predicates = {{sym("on"), {{sym("x"), type(kBlock)}, {sym("y"), type(kLocation)}}},
                  {sym("clear"), {{sym("x"), type(kLocation)}}},
                  {sym("holding"), {{sym("x"), type(kBlock)}}},
                  {sym("handempty"), {}}};
  const std::vector<Parameter> xy = {{sym("x"), type(kBlock)}, {sym("y"), type(kLocation)}};

  ActionSchema pick{sym("pick"), xy, {}, {}, {}, {}};
  pick.precondition.literals = {literal(kOn, {param(0), param(1)}), literal(kClear, {param(0)}),
                                literal(kHandEmpty, {})};
  pick.precondition.equalities = {{param(0), param(1), false}};
  pick.effects = {literal(kHolding, {param(0)}), literal(kClear, {param(1)}),
                  literal(kOn, {param(0), param(1)}, false), literal(kClear, {param(0)}, false),
                  literal(kHandEmpty, {}, false)};
  ActionSchema put{sym("put"), xy, {}, {}, {}, {}};
  put.precondition.literals = {literal(kHolding, {param(0)}), literal(kClear, {param(1)})};
  put.precondition.equalities = {{param(0), param(1), false}};
  put.effects = {literal(kOn, {param(0), param(1)}), literal(kClear, {param(0)}),
                 literal(kHandEmpty, {}), literal(kHolding, {param(0)}, false),
                 literal(kClear, {param(1)}, false)};
  ActionSchema sense{sym("sense"), {{sym("x"), type(kBlock)}}, {}, {}, {0}, {}};
  sense.precondition.literals = {literal(kHandEmpty, {})};
  sense.effects = {literal(kClear, {param(0)})};
  ActionSchema grab{sym("grab"), {{sym("g"), type(kGripper)}}, {}, {}, {}, {}};
  grab.precondition.literals = {literal(kHandEmpty, {})};
  grab.effects = {literal(kHandEmpty, {}, false)};
  ActionSchema put_table{sym("put-table"), {{sym("x"), type(kBlock)}}, {}, {}, {}, {}};
  put_table.precondition.literals = {literal(kHolding, {param(0)})};
  put_table.effects = {literal(kOn, {param(0), constant(kT)}), literal(kHandEmpty, {})};
  d.actions = {pick, put, sense, grab, put_table};

  d.tasks = {{sym("move"), xy, {kMoveMethod, kStayMethod}, {}}};
  Method move_method;
  move_method.name = sym("m-move");
  move_method.parameters = {xy[0], xy[1], {sym("z"), type(kLocation)}};
  move_method.task = {TaskCall::Kind::kCompound, kMove, {param(0), param(1)}};
  move_method.network.subtasks = {
      {sym("t1"), {TaskCall::Kind::kPrimitive, kPick, {param(0), param(2)}}},
      {sym("t2"), {TaskCall::Kind::kPrimitive, kPut, {param(0), param(1)}}}};
  move_method.network.orderings = {{0, 1}};
  Method stay_method;
  stay_method.name = sym("m-stay");
  stay_method.parameters = xy;
  stay_method.task = {TaskCall::Kind::kCompound, kMove, {param(0), param(1)}};
  d.methods = {move_method, stay_method};
  d.requirements.strips = d.requirements.typing = d.requirements.equality = true;
  d.requirements.hierarchy = htn;

  Problem& p = task.problem;
  p.name = htn ? "blocks-htn" : "blocks-1";
  p.domain_name = d.name;
  p.objects = {
      d.constants[0], {sym("a"), {kBlock}, {}}, {sym("b"), {kBlock}, {}}, {sym("c"), {kBlock}, {}}};
  p.init = {{kOn, {kA, kT}}, {kOn, {kB, kT}},  {kOn, {kC, kA}}, {kClear, {kB}},
            {kClear, {kC}},  {kHandEmpty, {}}, {kClear, {kB}}};  // one repeat
  p.goal.literals = {literal(kOn, {constant(kA), constant(kB)}),
                     literal(kOn, {constant(kB), constant(kC)})};
  p.has_goal = true;
  if (htn) {
    p.has_htn = true;
    p.htn.parameters = {{sym("p"), type(kBlock)}};
    p.htn.subtasks = {{sym("t1"), {TaskCall::Kind::kCompound, kMove, {constant(kA), constant(kB)}}},
                      {sym("t2"), {TaskCall::Kind::kCompound, kMove, {param(0), constant(kC)}}}};
    p.htn.orderings = {{0, 1}};
    p.htn.constraints = {{param(0), constant(kC), false}};
  }
  return task;
}

// Reaches into a Plan to break it on purpose; never used outside tests.
struct PlanTestAccess {
  static void set_argument(Plan& plan, StepId step, std::uint32_t i, VarId node) {
    plan.steps_[step].args[i] = node;
    plan.instantiate(plan.steps_[step]);
  }
  static void push_range(Plan& plan, Range range) {
    range.id = static_cast<RangeId>(plan.ranges_.size());
    plan.ranges_.push_back({range, true});
    if (range.producer < plan.steps_.size())
      plan.steps_[range.producer].produced.push_back(range.id);
    if (range.consumer < plan.steps_.size())
      plan.steps_[range.consumer].consumed.push_back(range.id);
    if (range.producer == kBeginStep && range.effect < plan.cwd_.size())
      plan.cwd_[range.effect].ranges.push_back(range.id);
  }
  // A variable outside every step, typed by `type` (which must outlive the
  // plan), claimed to be argument `parameter` of `step`.
  static VarId add_raw_variable(Plan& plan, const TypeSpec& type, StepId step,
                                std::uint32_t parameter) {
    const VarId v = plan.bindings_.add_variable(type);
    plan.variables_.push_back({&type, step, parameter});
    return v;
  }
  static void unlist_consumed(Plan& plan, StepId step) { plan.steps_[step].consumed.clear(); }
  static bool remove_raw_order(Plan& plan, StepId before, StepId after) {
    return plan.order_.remove_edge(before, after);
  }
  static void mark_dead(Plan& plan, StepId step) { plan.steps_[step].alive = false; }
  static void push_constraint(Plan& plan, bool equal, VarId a, VarId b) {
    plan.constraints_.push_back({equal, a, b, kNoOwner, true});
  }
};

}  // namespace ipem::blackboard

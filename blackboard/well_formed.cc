#include "blackboard/well_formed.h"

#include <algorithm>
#include <set>

#include "blackboard/plan_names.h"

namespace ipem::blackboard {
namespace {

class Checker {
 public:
  explicit Checker(const Plan& plan) : plan_(plan), names_(plan) {}

  std::vector<std::string> run() {
    check_order();
    check_begin_and_end();
    for (RangeId r = 0; r < plan_.range_count(); ++r)
      if (plan_.range_alive(r)) check_range(r);
    check_classes();
    check_step_arguments();
    check_network_variables();
    check_constraints();
    return std::move(problems_);
  }

 private:
  void report(std::string message) { problems_.push_back(std::move(message)); }
  std::string step(StepId s) const { return names_.labelled_step(s); }

  void check_order() {
    const OrderGraph& order = plan_.orders();
    if (const auto cycle = find_order_cycle(order.node_count(), order.edges()))
      report(describe_order_cycle(plan_, *cycle));
    for (const auto& [before, after] : order.edges()) {
      for (StepId end : {before, after})
        if (!plan_.alive(end))
          report("order: s" + std::to_string(before) + " < s" + std::to_string(after) +
                 " mentions s" + std::to_string(end) + ", which is not a live step");
    }
    for (StepId s = 0; s < plan_.step_count(); ++s)
      if (plan_.alive(s) != order.alive(s))
        report("order: " + step(s) +
               (plan_.alive(s) ? " is live but has no order node"
                               : " is not live but keeps an order node"));
  }

  void check_begin_and_end() {
    if (!plan_.alive(kBeginStep)) report("order: BEGIN is not live");
    if (!plan_.alive(kEndStep)) report("order: END is not live");
    for (StepId s : plan_.live_steps()) {
      if (s != kBeginStep && !plan_.necessarily_before(kBeginStep, s))
        report("order: BEGIN is not necessarily before " + step(s));
      if (s != kEndStep && !plan_.necessarily_before(s, kEndStep))
        report("order: " + step(s) + " is not necessarily before END");
    }
  }

  void check_range(RangeId r) {
    const Range& range = plan_.range(r);
    const std::string where = "range r" + std::to_string(r) + ": ";
    bool steps_exist = true;
    for (const auto& [role, s] :
         {std::pair{"producer", range.producer}, std::pair{"consumer", range.consumer}}) {
      if (!plan_.alive(s)) {
        report(where + role + " s" + std::to_string(s) + " is not a live step");
        steps_exist = steps_exist && s < plan_.step_count();
      }
    }
    if (!steps_exist) return;
    if (range.producer == kEndStep) report(where + "END cannot produce");
    if (range.consumer == kBeginStep) report(where + "BEGIN cannot consume");
    if (plan_.alive(range.producer) && plan_.alive(range.consumer) &&
        !plan_.necessarily_before(range.producer, range.consumer))
      report(where + "producer " + step(range.producer) + " is not necessarily before consumer " +
             step(range.consumer));
    check_range_indexes(r, where);
    if (range.effect == kClosedWorldEffect) {
      check_closed_world_range(r, where);
      return;
    }

    if (range.effect >= plan_.effects(range.producer).size()) {
      report(where +
             (range.producer == kBeginStep
                  ? "CWD fact f" + std::to_string(range.effect) + " does not exist"
                  : step(range.producer) + " has no effect " + std::to_string(range.effect)));
      return;
    }
    if (range.precondition >= plan_.preconditions(range.consumer).size()) {
      report(where + step(range.consumer) + " has no precondition " +
             std::to_string(range.precondition));
      return;
    }
    const PlanLiteral supplied = plan_.produced_literal(r);
    const PlanLiteral needed = plan_.consumed_literal(r);
    const std::string pair = "effect " + names_.literal(supplied) + " of s" +
                             std::to_string(range.producer) + " and precondition " +
                             names_.literal(needed) + " of s" + std::to_string(range.consumer);
    if (supplied.predicate != needed.predicate || supplied.args.size() != needed.args.size()) {
      report(where + pair + " are different predicates");
      return;
    }
    if (supplied.positive != needed.positive) report(where + pair + " have opposite signs");
    for (std::size_t i = 0; i < supplied.args.size(); ++i)
      if (!plan_.bindings().necessarily_codesignate(supplied.args[i], needed.args[i]))
        report(where + "argument " + std::to_string(i + 1) + " of " + pair +
               " does not necessarily codesignate");
  }

  // BEGIN supports `not p(...)` while p(...) differs from the CWD facts the
  // range was made against; later facts are the world's news (a necessary
  // match is the unsupported-range flaw, a possible one is fine for now).
  void check_closed_world_range(RangeId r, const std::string& where) {
    const Range& range = plan_.range(r);
    if (range.producer != kBeginStep) {
      report(where + "only BEGIN can support by the closed world, not " + step(range.producer));
      return;
    }
    if (range.precondition >= plan_.preconditions(range.consumer).size()) {
      report(where + step(range.consumer) + " has no precondition " +
             std::to_string(range.precondition));
      return;
    }
    const PlanLiteral needed = plan_.consumed_literal(r);
    if (needed.positive) {
      report(where + "the closed world cannot support the positive precondition " +
             names_.literal(needed) + " of s" + std::to_string(range.consumer));
      return;
    }
    const CwdFactId horizon =
        std::min<CwdFactId>(plan_.closed_world_horizon(r), plan_.cwd_slot_count());
    for (CwdFactId f = 0; f < horizon; ++f) {
      const GroundAtom& fact = plan_.cwd_fact(f);
      if (!plan_.cwd_fact_alive(f) || fact.predicate != needed.predicate ||
          fact.args.size() != needed.args.size())
        continue;
      if (plan_.open_positions(needed.args, f))
        report(where + "precondition " + names_.literal(needed) + " of s" +
               std::to_string(range.consumer) + " does not necessarily differ from CWD fact f" +
               std::to_string(f) + " " + names_.atom(fact));
    }
  }

  // The per-step and per-fact lists that answer "ranges of s" quickly.
  void check_range_indexes(RangeId r, const std::string& where) {
    const Range& range = plan_.range(r);
    auto listed = [r](std::span<const RangeId> list) {
      return std::find(list.begin(), list.end(), r) != list.end();
    };
    if (!listed(plan_.ranges_produced_by(range.producer)))
      report(where + "missing from the ranges produced by s" + std::to_string(range.producer));
    if (!listed(plan_.ranges_consumed_by(range.consumer)))
      report(where + "missing from the ranges consumed by s" + std::to_string(range.consumer));
    if (range.producer == kBeginStep && range.effect < plan_.cwd_slot_count() &&
        !listed(plan_.ranges_from_cwd_fact(range.effect)))
      report(where + "missing from the ranges of CWD fact f" + std::to_string(range.effect));
  }

  std::string describe_variable(VarId v) const {
    std::string text = names_.raw_node(v);
    if (const auto origin = plan_.variable_origin(v)) {
      const auto [s, parameter] = *origin;
      if (s == kNoStep && parameter == Plan::kNoParameter) {
        text += " (a variable of no step)";
      } else if (s == kNoStep) {
        text += " (:htn parameter " + std::to_string(parameter + 1) + ")";
      } else {
        text += " (argument " + std::to_string(parameter + 1) + " of " + step(s) + ")";
      }
    }
    return text;
  }

  void check_classes() {
    const Codesignation& bindings = plan_.bindings();
    std::set<VarId> seen;
    for (VarId v = static_cast<VarId>(bindings.object_count()); v < bindings.node_count(); ++v) {
      if (!seen.insert(bindings.find(v)).second) continue;
      if (bindings.domain(v).empty())
        report("binding: the class of " + describe_variable(v) + " can denote no object");
    }
  }

  // Bound constant against the declared type, and Ivars, per live step.
  void check_step_arguments() {
    const Domain& domain = plan_.domain();
    for (StepId s : plan_.live_steps()) {
      const StepKind kind = plan_.kind(s);
      if (kind == StepKind::kBegin) continue;
      const bool primitive = kind == StepKind::kPrimitive;
      // END's arguments are the goal's variables (Problem::goal_parameters).
      const std::vector<Parameter>& parameters =
          kind == StepKind::kEnd ? plan_.problem().goal_parameters
          : primitive            ? domain.actions[plan_.schema(s)].parameters
                                 : domain.tasks[plan_.schema(s)].parameters;
      const std::span<const VarId> args = plan_.args(s);
      for (std::uint32_t i = 0; i < args.size() && i < parameters.size(); ++i) {
        const std::optional<ObjectId> value = plan_.bindings().value(args[i]);
        if (!value) continue;
        const std::string what = "argument " + std::to_string(i + 1) + " (?" +
                                 domain.symbols.name(parameters[i].name) + ") of " + step(s);
        if (!fits(*value, parameters[i].type))
          report("binding: " + what + " is bound to " + names_.object(*value) +
                 ", which does not fit its type");
        const std::vector<std::uint32_t>* ivars =
            primitive ? &domain.actions[plan_.schema(s)].ivars : nullptr;
        // An Ivar the world has answered (Plan::settle_ivar) may be bound.
        const bool settled =
            !plan_.bindings().is_constant(args[i]) && !plan_.bindings().declared_ivar(args[i]);
        if (ivars != nullptr && std::binary_search(ivars->begin(), ivars->end(), i) && !settled)
          report("binding: Ivar " + what + " is bound to the constant " + names_.object(*value));
      }
    }
  }

  void check_network_variables() {
    for (VarId v : plan_.network_variables()) {
      const std::optional<ObjectId> value = plan_.bindings().value(v);
      const TypeSpec* type = plan_.variable_type(v);
      if (value && type != nullptr && !fits(*value, *type))
        report("binding: " + describe_variable(v) + " is bound to " + names_.object(*value) +
               ", which does not fit its type");
    }
  }

  void check_constraints() {
    const Codesignation& bindings = plan_.bindings();
    for (const Plan::Constraint& c : plan_.constraints()) {
      if (!c.live) continue;
      const bool together = bindings.necessarily_codesignate(c.lhs, c.rhs);
      const bool apart = !bindings.possibly_codesignate(c.lhs, c.rhs);
      if (c.equal ? together : apart) continue;
      report("binding: " + names_.raw_node(c.lhs) + (c.equal ? " = " : " != ") +
             names_.raw_node(c.rhs) + " posted by " + PlanNamer::owner(c.owner) + " does not hold");
    }
  }

  bool fits(ObjectId object, const TypeSpec& type) const {
    return object < plan_.problem().objects.size() &&
           plan_.domain().fits(plan_.problem().objects[object].types, type);
  }

  const Plan& plan_;
  const PlanNamer names_;
  std::vector<std::string> problems_;
};

}  // namespace

std::vector<std::string> check_well_formed(const Plan& plan) { return Checker(plan).run(); }

std::optional<std::vector<StepId>> find_order_cycle(
    std::size_t node_count, std::span<const std::pair<StepId, StepId>> edges) {
  for (const auto& [before, after] : edges)
    node_count = std::max<std::size_t>(node_count, std::max(before, after) + std::size_t{1});
  std::vector<std::vector<StepId>> successors(node_count);
  for (const auto& [before, after] : edges) successors[before].push_back(after);
  for (auto& list : successors) std::sort(list.begin(), list.end());  // deterministic answer

  // Iterative depth-first search; a grey successor closes a cycle, which
  // the stack of grey nodes spells out.
  enum class Colour : std::uint8_t { kWhite, kGrey, kBlack };
  std::vector<Colour> colour(node_count, Colour::kWhite);
  std::vector<std::pair<StepId, std::size_t>> stack;  // node, next successor
  for (StepId root = 0; root < node_count; ++root) {
    if (colour[root] != Colour::kWhite) continue;
    stack.emplace_back(root, 0);
    colour[root] = Colour::kGrey;
    while (!stack.empty()) {
      auto& [node, next] = stack.back();
      if (next == successors[node].size()) {
        colour[node] = Colour::kBlack;
        stack.pop_back();
        continue;
      }
      const StepId successor = successors[node][next++];
      if (colour[successor] == Colour::kGrey) {
        std::vector<StepId> cycle;
        auto it = std::find_if(stack.begin(), stack.end(),
                               [successor](const auto& entry) { return entry.first == successor; });
        for (; it != stack.end(); ++it) cycle.push_back(it->first);
        cycle.push_back(successor);
        return cycle;
      }
      if (colour[successor] == Colour::kWhite) {
        colour[successor] = Colour::kGrey;
        stack.emplace_back(successor, 0);
      }
    }
  }
  return std::nullopt;
}

std::string describe_order_cycle(const Plan& plan, const std::vector<StepId>& cycle) {
  const PlanNamer names(plan);
  std::string text = "order: cycle";
  for (std::size_t i = 0; i < cycle.size(); ++i)
    text += (i == 0 ? " " : " < ") + names.labelled_step(cycle[i]);
  return text;
}

}  // namespace ipem::blackboard

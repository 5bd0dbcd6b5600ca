// Grounding for the progression HTN search: ground actions and compound
// tasks interned on first use, and the method instances that pass the
// static pruning (htn_network.h, design notes).
#include <algorithm>
#include <functional>

#include "plugins/guides/htn_engine.h"

namespace ipem::plugins::guides::htn {

std::uint32_t HtnSearch::intern_action(bb::ActionId a, std::vector<bb::ObjectId> args) {
  std::vector<std::uint32_t> key{a};
  key.insert(key.end(), args.begin(), args.end());
  const auto [it, inserted] = action_ids_.emplace(key, static_cast<std::uint32_t>(actions_.size()));
  if (!inserted) return it->second;
  GroundAction ground{a, std::move(args), true, {}, {}, {}, {}};
  const bb::ActionSchema& schema = domain_.actions[a];
  for (std::size_t p = 0; p < schema.parameters.size(); ++p)
    if (!fits(ground.args[p], schema.parameters[p].type)) ground.possible = false;
  for (const bb::Equality& e : schema.precondition.equalities) {
    const bb::ObjectId lhs = e.lhs.is_constant() ? e.lhs.index : ground.args[e.lhs.index];
    const bb::ObjectId rhs = e.rhs.is_constant() ? e.rhs.index : ground.args[e.rhs.index];
    if ((lhs == rhs) != e.equal) ground.possible = false;
  }
  bb::GroundAtom probe;
  for (const bb::Literal& literal : schema.precondition.literals) {
    common::ground_atom(literal.atom, ground.args, probe);
    const std::optional<common::AtomId> id = exploration_.atoms.find(probe);
    if (!id) {
      if (literal.positive) ground.possible = false;
      continue;
    }
    (literal.positive ? ground.positive : ground.negative).push_back(*id);
    if (!literal.positive && static_[literal.atom.predicate] && holds(start_, *id))
      ground.possible = false;
  }
  for (const bb::Literal& effect : schema.effects) {
    common::ground_atom(effect.atom, ground.args, probe);
    const std::optional<common::AtomId> id = exploration_.atoms.find(probe);
    // An applicable instance adds only reachable atoms; a delete of an
    // unreachable atom changes nothing.
    if (id) (effect.positive ? ground.adds : ground.deletes).push_back(*id);
  }
  actions_.push_back(std::move(ground));
  return it->second;
}

std::uint32_t HtnSearch::intern_compound(bb::CompoundTaskId t, std::vector<bb::ObjectId> args) {
  std::vector<std::uint32_t> key{t};
  key.insert(key.end(), args.begin(), args.end());
  const auto [it, inserted] =
      compound_ids_.emplace(key, static_cast<std::uint32_t>(compounds_.size()));
  if (inserted)
    compounds_.push_back(GroundCompound{t, std::move(args), false, {}, heuristics::kInfiniteCost});
  return it->second;
}

void HtnSearch::expand_compound(std::uint32_t id) {
  if (compounds_[id].expanded) return;
  compounds_[id].expanded = true;
  const bb::CompoundTaskId t = compounds_[id].task;
  const std::vector<bb::ObjectId> args = compounds_[id].args;
  std::vector<MethodInstance> instances;
  bool typed = args.size() == domain_.tasks[t].parameters.size();
  for (std::size_t p = 0; typed && p < args.size(); ++p)
    typed = fits(args[p], domain_.tasks[t].parameters[p].type);
  if (typed)
    for (bb::MethodId m : domain_.tasks[t].methods)
      instantiate(domain_.methods[m], m, args, instances);
  // instantiate() may have added compounds: index again.
  GroundCompound& compound = compounds_[id];
  compound.instances = std::move(instances);
  for (const MethodInstance& instance : compound.instances)
    compound.cost = std::min(compound.cost, instance.cost);
}

void HtnSearch::instantiate(const bb::Method& method, bb::MethodId id,
                            std::span<const bb::ObjectId> args, std::vector<MethodInstance>& out) {
  const std::size_t n = method.parameters.size();
  std::vector<bb::ObjectId> binding(n, kUnbound);
  for (std::size_t i = 0; i < method.task.args.size() && i < args.size(); ++i) {
    const bb::Term& term = method.task.args[i];
    if (term.is_constant()) {
      if (term.index != args[i]) return;
    } else if (binding[term.index] == kUnbound) {
      binding[term.index] = args[i];
    } else if (binding[term.index] != args[i]) {
      return;
    }
  }
  for (std::size_t p = 0; p < n; ++p)
    if (binding[p] != kUnbound && !fits(binding[p], method.parameters[p].type)) return;
  const std::optional<bb::ActionId> precondition =
      id == kNone ? std::nullopt : method_precondition_action(domain_, id);
  for (const bb::Subtask& subtask : method.network.subtasks)
    if (!subtask.call.is_primitive() &&
        costs_.min_primitive_steps(subtask.call.index) == heuristics::kInfiniteCost)
      return;

  // The checks on parameters, each made once its last parameter is bound:
  // equalities and literals over method parameters (the method's
  // precondition, and those of its primitive subtasks rewritten).
  struct Check {
    bool literal = false;
    bb::Equality equality;
    bb::Literal atom;
  };
  std::vector<std::vector<Check>> checks(n + 1);  // [n]: no free parameter in it
  std::vector<std::uint32_t> free;
  for (std::uint32_t p = 0; p < n; ++p)
    if (binding[p] == kUnbound) free.push_back(p);
  std::vector<std::size_t> level(n, n);  // position among the free parameters, n if bound
  for (std::size_t k = 0; k < free.size(); ++k) level[free[k]] = k;
  auto last_level = [&](std::span<const bb::Term> terms) {
    std::size_t last = n;
    for (const bb::Term& term : terms)
      if (term.is_parameter() && level[term.index] != n)
        last = last == n ? level[term.index] : std::max(last, level[term.index]);
    return last;
  };
  auto add_equality = [&](const bb::Equality& e) {
    const bb::Term terms[2] = {e.lhs, e.rhs};
    checks[last_level(terms)].push_back(Check{false, e, {}});
  };
  auto add_literal = [&](const bb::Literal& literal) {
    // Only literals that can be refuted statically: positive ones (the atom
    // must be relaxed-reachable) and negative ones of static predicates.
    if (!literal.positive && !static_[literal.atom.predicate]) return;
    checks[last_level(literal.atom.args)].push_back(Check{true, {}, literal});
  };
  auto rewrite = [](const bb::Term& term, const bb::TaskCall& call) {
    return term.is_constant() ? term : call.args[term.index];
  };
  for (const bb::Equality& e : method.precondition.equalities) add_equality(e);
  for (const bb::Equality& e : method.network.constraints) add_equality(e);
  for (const bb::Literal& literal : method.precondition.literals) add_literal(literal);
  for (const bb::Subtask& subtask : method.network.subtasks) {
    if (!subtask.call.is_primitive()) continue;
    const bb::ActionSchema& action = domain_.actions[subtask.call.index];
    for (const bb::Equality& e : action.precondition.equalities)
      add_equality({rewrite(e.lhs, subtask.call), rewrite(e.rhs, subtask.call), e.equal});
    for (const bb::Literal& literal : action.precondition.literals) {
      bb::Literal rewritten = literal;
      for (bb::Term& term : rewritten.atom.args) term = rewrite(term, subtask.call);
      add_literal(rewritten);
    }
  }

  bb::GroundAtom probe;
  auto value = [&](const bb::Term& term) {
    return term.is_constant() ? term.index : binding[term.index];
  };
  auto passes = [&](std::size_t at) {
    for (const Check& check : checks[at]) {
      if (!check.literal) {
        if ((value(check.equality.lhs) == value(check.equality.rhs)) != check.equality.equal)
          return false;
        continue;
      }
      probe.predicate = check.atom.atom.predicate;
      probe.args.clear();
      for (const bb::Term& term : check.atom.atom.args) probe.args.push_back(value(term));
      const std::optional<common::AtomId> atom = exploration_.atoms.find(probe);
      if (check.atom.positive ? !atom : (atom && holds(start_, *atom))) return false;
    }
    return true;
  };

  auto emit = [&]() {
    MethodInstance instance;
    instance.method = id;
    instance.binding = binding;
    if (precondition) {
      instance.precondition = intern_action(*precondition, binding);
      if (!actions_[instance.precondition].possible) return;
    }
    instance.cost = 0;
    std::vector<bb::ObjectId> call_args;
    for (const bb::Subtask& subtask : method.network.subtasks) {
      call_args.clear();
      for (const bb::Term& term : subtask.call.args) call_args.push_back(value(term));
      if (subtask.call.is_primitive()) {
        const std::uint32_t a = intern_action(subtask.call.index, call_args);
        if (!actions_[a].possible) return;
        instance.subtasks.push_back(primitive_ref(a));
        instance.cost += costs_.primitive_steps(subtask.call.index);
      } else {
        const bb::CompoundTask& called = domain_.tasks[subtask.call.index];
        for (std::size_t p = 0; p < called.parameters.size(); ++p)
          if (!fits(call_args[p], called.parameters[p].type)) return;
        instance.subtasks.push_back(compound_ref(intern_compound(subtask.call.index, call_args)));
        instance.cost += costs_.min_primitive_steps(subtask.call.index);
      }
    }
    instance.orderings = method.network.orderings;
    std::sort(instance.orderings.begin(), instance.orderings.end());
    instance.orderings.erase(std::unique(instance.orderings.begin(), instance.orderings.end()),
                             instance.orderings.end());
    const std::size_t k = instance.subtasks.size();
    if (total_order_) instance.orderings = chain(instance.orderings, k);
    std::vector<bool> has_successor(k, false), has_predecessor(k, false);
    for (const auto& [a, b] : instance.orderings) {
      has_successor[a] = true;
      has_predecessor[b] = true;
    }
    std::uint32_t first = kNone;
    std::size_t firsts = 0;
    for (std::uint32_t s = 0; s < k; ++s) {
      if (!has_successor[s]) instance.sinks.push_back(s);
      if (!has_predecessor[s]) {
        first = s;
        ++firsts;
      }
    }
    if (firsts == 1 && !is_compound(instance.subtasks[first]))
      instance.first_primitive = ref_id(instance.subtasks[first]);
    out.push_back(std::move(instance));
  };

  if (!passes(n)) return;
  std::function<void(std::size_t)> bind = [&](std::size_t k) {
    if (k == free.size()) {
      emit();
      return;
    }
    const std::uint32_t p = free[k];
    const std::vector<bb::ObjectId> candidates = objects_of(method.parameters[p].type);
    for (bb::ObjectId o : candidates) {
      binding[p] = o;
      if (passes(k)) bind(k + 1);
    }
    binding[p] = kUnbound;
  };
  bind(0);
}

}  // namespace ipem::plugins::guides::htn

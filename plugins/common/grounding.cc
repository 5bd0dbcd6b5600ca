#include "plugins/common/grounding.h"

namespace ipem::plugins::common {

namespace bb = ipem::blackboard;

std::pair<AtomId, bool> GroundAtomIndex::add(const bb::GroundAtom& atom) {
  if (atom.predicate >= by_predicate_.size()) return {kNoAtom, false};
  const auto id = static_cast<AtomId>(atoms_.size());
  const auto [it, inserted] = ids_.emplace(atom, id);
  if (!inserted) return {it->second, false};
  atoms_.push_back(atom);
  by_predicate_[atom.predicate].push_back(id);
  return {id, true};
}

std::optional<AtomId> GroundAtomIndex::find(const bb::GroundAtom& atom) const {
  const auto it = ids_.find(atom);
  if (it == ids_.end()) return std::nullopt;
  return it->second;
}

std::span<const AtomId> GroundAtomIndex::of_predicate(bb::PredicateId predicate) const {
  if (predicate >= by_predicate_.size()) return {};
  return by_predicate_[predicate];
}

void ground_atom(const bb::Atom& atom, std::span<const bb::ObjectId> binding, bb::GroundAtom& out) {
  out.predicate = atom.predicate;
  out.args.resize(atom.args.size());
  for (std::size_t i = 0; i < atom.args.size(); ++i) {
    const bb::Term& term = atom.args[i];
    out.args[i] = term.is_constant() ? term.index : binding[term.index];
  }
}

InstanceEnumerator::InstanceEnumerator(const bb::Domain& domain, const bb::Problem& problem,
                                       const bb::ActionSchema& action, const GroundAtomIndex& atoms)
    : action_(action), atoms_(atoms), binding_(action.parameters.size(), kUnbound) {
  for (const bb::Literal& literal : action.precondition.literals)
    if (literal.positive) literals_.push_back(&literal);
  used_.assign(literals_.size(), false);
  fitting_.resize(action.parameters.size());
  fits_.resize(action.parameters.size());
  for (std::size_t p = 0; p < action.parameters.size(); ++p) {
    fits_[p].assign(problem.objects.size(), false);
    for (bb::ObjectId o = 0; o < problem.objects.size(); ++o) {
      if (!domain.fits(problem.objects[o].types, action.parameters[p].type)) continue;
      fits_[p][o] = true;
      fitting_[p].push_back(o);
    }
  }
}

bool InstanceEnumerator::run(const Callback& on_instance) {
  on_instance_ = &on_instance;
  return join(0);
}

bool InstanceEnumerator::equalities_hold() const {
  for (const bb::Equality& equality : action_.precondition.equalities) {
    const bb::ObjectId lhs = value(equality.lhs);
    const bb::ObjectId rhs = value(equality.rhs);
    if (lhs != kUnbound && rhs != kUnbound && (lhs == rhs) != equality.equal) return false;
  }
  return true;
}

bool InstanceEnumerator::join(std::size_t matched) {
  if (matched == literals_.size()) return bind_rest(0);
  std::size_t best = literals_.size();
  std::size_t best_bound = 0;
  for (std::size_t i = 0; i < literals_.size(); ++i) {
    if (used_[i]) continue;
    std::size_t bound = 0;
    for (const bb::Term& term : literals_[i]->atom.args) bound += value(term) != kUnbound;
    if (best == literals_.size() || bound > best_bound) {
      best = i;
      best_bound = bound;
    }
  }
  const bb::Atom& atom = literals_[best]->atom;
  used_[best] = true;
  bool go_on = true;
  if (best_bound == atom.args.size()) {
    // The probe is only read before recursing, so deeper levels may reuse it.
    ground_atom(atom, binding_, probe_);
    if (atoms_.contains(probe_)) go_on = join(matched + 1);
  } else {
    // Index-based: the index does not grow while an action is enumerated.
    const std::span<const AtomId> candidates = atoms_.of_predicate(atom.predicate);
    std::vector<std::uint32_t> newly_bound;
    for (std::size_t c = 0; go_on && c < candidates.size(); ++c) {
      if (unify(atom, atoms_.atom(candidates[c]), newly_bound) && equalities_hold())
        go_on = join(matched + 1);
      for (std::uint32_t p : newly_bound) binding_[p] = kUnbound;
      newly_bound.clear();
    }
  }
  used_[best] = false;
  return go_on;
}

// Binds the atom's unbound parameters to the fact's objects; false when a
// bound argument, a type or a repeated parameter disagrees.
bool InstanceEnumerator::unify(const bb::Atom& atom, const bb::GroundAtom& fact,
                               std::vector<std::uint32_t>& newly_bound) {
  if (fact.args.size() != atom.args.size()) return false;
  for (std::size_t i = 0; i < atom.args.size(); ++i) {
    const bb::Term& term = atom.args[i];
    const bb::ObjectId have = value(term);
    if (have != kUnbound) {
      if (have != fact.args[i]) return false;
      continue;
    }
    if (!fits_[term.index][fact.args[i]]) return false;
    binding_[term.index] = fact.args[i];
    newly_bound.push_back(term.index);
  }
  return true;
}

bool InstanceEnumerator::bind_rest(std::uint32_t parameter) {
  while (parameter < binding_.size() && binding_[parameter] != kUnbound) ++parameter;
  if (parameter == binding_.size()) return (*on_instance_)(binding_);
  bool go_on = true;
  for (std::size_t i = 0; go_on && i < fitting_[parameter].size(); ++i) {
    binding_[parameter] = fitting_[parameter][i];
    if (equalities_hold()) go_on = bind_rest(parameter + 1);
  }
  binding_[parameter] = kUnbound;
  return go_on;
}

RelaxedExploration explore_relaxed(const bb::PlanningTask& task) {
  return explore_relaxed(task, task.problem.init);
}

RelaxedExploration explore_relaxed(const bb::PlanningTask& task,
                                   std::span<const bb::GroundAtom> start) {
  const bb::Domain& domain = task.domain;
  RelaxedExploration result(domain.predicates.size());
  GroundAtomIndex& atoms = result.atoms;
  for (const bb::GroundAtom& atom : start) atoms.add(atom);
  result.init_count = atoms.size();
  result.reachable.assign(domain.actions.size(), false);

  std::vector<InstanceEnumerator> enumerators;
  enumerators.reserve(domain.actions.size());
  for (const bb::ActionSchema& action : domain.actions)
    enumerators.emplace_back(domain, task.problem, action, atoms);

  std::vector<bb::GroundAtom> discovered;
  bb::GroundAtom effect_atom;
  bool grew = true;
  while (grew) {
    grew = false;
    for (bb::ActionId a = 0; a < domain.actions.size(); ++a) {
      const bb::ActionSchema& action = domain.actions[a];
      bool adds = false;
      for (const bb::Literal& effect : action.effects) adds = adds || effect.positive;
      // Once reachable, an action without add effects has nothing more to say.
      if (result.reachable[a] && !adds) continue;
      enumerators[a].run([&](std::span<const bb::ObjectId> binding) {
        result.reachable[a] = true;
        for (const bb::Literal& effect : action.effects) {
          if (!effect.positive) continue;
          ground_atom(effect.atom, binding, effect_atom);
          if (!atoms.contains(effect_atom)) discovered.push_back(effect_atom);
        }
        return adds;
      });
      // Added after the run: the enumerator walks the index by position.
      for (const bb::GroundAtom& atom : discovered) grew = atoms.add(atom).second || grew;
      discovered.clear();
    }
  }
  return result;
}

}  // namespace ipem::plugins::common

#include "plugins/reduce/reachability.h"

#include <functional>
#include <limits>

namespace ipem::plugins::reduce {
namespace {

namespace bb = ipem::blackboard;

constexpr bb::ObjectId kUnbound = std::numeric_limits<bb::ObjectId>::max();

// The atoms reached so far, by predicate for scanning and hashed for lookup.
struct AtomStore {
  std::vector<std::vector<bb::GroundAtom>> by_predicate;
  std::unordered_set<bb::GroundAtom, bb::GroundAtomHash> all;

  bool add(const bb::GroundAtom& atom) {
    if (atom.predicate >= by_predicate.size() || !all.insert(atom).second) return false;
    by_predicate[atom.predicate].push_back(atom);
    return true;
  }
};

// Enumerates the instances of one action whose positive preconditions are
// all reached: a backtracking join that always extends the literal with
// the most arguments already bound (a fully bound one is a hash lookup).
class InstanceEnumerator {
 public:
  // `on_instance` returns false to stop the enumeration.
  using Callback = std::function<bool(const std::vector<bb::ObjectId>&)>;

  InstanceEnumerator(const bb::Domain& domain, const bb::Problem& problem,
                     const bb::ActionSchema& action, const AtomStore& store)
      : action_(action), store_(store), binding_(action.parameters.size(), kUnbound) {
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

  // False when the callback stopped the enumeration.
  bool run(const Callback& on_instance) {
    on_instance_ = &on_instance;
    return join(0);
  }

 private:
  bb::ObjectId value(const bb::Term& term) const {
    return term.is_constant() ? term.index : binding_[term.index];
  }

  bool equalities_hold() const {
    for (const bb::Equality& equality : action_.precondition.equalities) {
      const bb::ObjectId lhs = value(equality.lhs);
      const bb::ObjectId rhs = value(equality.rhs);
      if (lhs != kUnbound && rhs != kUnbound && (lhs == rhs) != equality.equal) return false;
    }
    return true;
  }

  bool join(std::size_t matched) {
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
      bb::GroundAtom ground{atom.predicate, {}};
      for (const bb::Term& term : atom.args) ground.args.push_back(value(term));
      if (store_.all.contains(ground)) go_on = join(matched + 1);
    } else if (atom.predicate < store_.by_predicate.size()) {
      // Index-based: the store does not grow while an action is enumerated.
      const std::vector<bb::GroundAtom>& candidates = store_.by_predicate[atom.predicate];
      std::vector<std::uint32_t> newly_bound;
      for (std::size_t c = 0; go_on && c < candidates.size(); ++c) {
        if (unify(atom, candidates[c], newly_bound) && equalities_hold()) go_on = join(matched + 1);
        for (std::uint32_t p : newly_bound) binding_[p] = kUnbound;
        newly_bound.clear();
      }
    }
    used_[best] = false;
    return go_on;
  }

  // Binds the atom's unbound parameters to the fact's objects; false when a
  // bound argument, a type or a repeated parameter disagrees.
  bool unify(const bb::Atom& atom, const bb::GroundAtom& fact,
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

  // Parameters no positive precondition mentions range over their types.
  bool bind_rest(std::uint32_t parameter) {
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

  const bb::ActionSchema& action_;
  const AtomStore& store_;
  std::vector<const bb::Literal*> literals_;
  std::vector<bool> used_;
  std::vector<std::vector<bool>> fits_;             // per parameter, per object
  std::vector<std::vector<bb::ObjectId>> fitting_;  // per parameter
  std::vector<bb::ObjectId> binding_;
  const Callback* on_instance_ = nullptr;
};

std::string fingerprint(const bb::PlanningTask& task) {
  // Enough to tell two tasks apart that could share an address in one run.
  const bb::Domain& d = task.domain;
  const bb::Problem& p = task.problem;
  std::size_t init_hash = p.init.size();
  for (const bb::GroundAtom& atom : p.init)
    init_hash = init_hash * 1000003u ^ bb::GroundAtomHash{}(atom);
  return d.name + "|" + p.name + "|" + std::to_string(d.actions.size()) + "|" +
         std::to_string(d.predicates.size()) + "|" + std::to_string(p.objects.size()) + "|" +
         std::to_string(init_hash);
}

}  // namespace

RelaxedReachability::RelaxedReachability(const bb::PlanningTask& task) {
  const bb::Domain& domain = task.domain;
  AtomStore store;
  store.by_predicate.resize(domain.predicates.size());
  for (const bb::GroundAtom& atom : task.problem.init) store.add(atom);
  reachable_.assign(domain.actions.size(), false);

  std::vector<InstanceEnumerator> enumerators;
  enumerators.reserve(domain.actions.size());
  for (const bb::ActionSchema& action : domain.actions)
    enumerators.emplace_back(domain, task.problem, action, store);

  std::vector<bb::GroundAtom> discovered;
  bool grew = true;
  while (grew) {
    grew = false;
    for (bb::ActionId a = 0; a < domain.actions.size(); ++a) {
      const bb::ActionSchema& action = domain.actions[a];
      bool adds = false;
      for (const bb::Literal& effect : action.effects) adds = adds || effect.positive;
      // Once reachable, an action without add effects has nothing more to say.
      if (reachable_[a] && !adds) continue;
      enumerators[a].run([&](const std::vector<bb::ObjectId>& binding) {
        reachable_[a] = true;
        for (const bb::Literal& effect : action.effects) {
          if (!effect.positive) continue;
          bb::GroundAtom atom{effect.atom.predicate, {}};
          for (const bb::Term& term : effect.atom.args)
            atom.args.push_back(term.is_constant() ? term.index : binding[term.index]);
          if (!store.all.contains(atom)) discovered.push_back(std::move(atom));
        }
        return adds;
      });
      for (const bb::GroundAtom& atom : discovered) grew = store.add(atom) || grew;
      discovered.clear();
    }
  }
  reached_ = std::move(store.all);
}

std::shared_ptr<const RelaxedReachability> ReachabilityCache::get(
    const bb::PlanningTask& task) const {
  const std::string print = fingerprint(task);
  std::shared_ptr<Entry> entry;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::shared_ptr<Entry>& slot = entries_[&task];
    if (!slot || slot->fingerprint != print) {
      slot = std::make_shared<Entry>();
      slot->fingerprint = print;
    }
    entry = slot;
  }
  std::call_once(entry->once,
                 [&] { entry->value = std::make_shared<const RelaxedReachability>(task); });
  return entry->value;
}

}  // namespace ipem::plugins::reduce

#include "plugins/guides/ground_task.h"

#include <algorithm>
#include <optional>
#include <unordered_map>

#include "blackboard/method_preconditions.h"
#include "plugins/common/grounding.h"
#include "plugins/guides/invariants.h"

namespace ipem::plugins::guides::ground {

namespace bb = ipem::blackboard;

namespace {

void sort_unique(std::vector<std::uint32_t>& ids) {
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
}

struct KeyHash {
  std::size_t operator()(const std::vector<std::uint32_t>& key) const noexcept {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (const std::uint32_t v : key) {
      h ^= v;
      h *= 0x100000001b3ULL;
    }
    return static_cast<std::size_t>(h ^ (h >> 32));
  }
};

bool equalities_hold(const bb::ActionSchema& action, std::span<const bb::ObjectId> binding) {
  for (const bb::Equality& e : action.precondition.equalities) {
    const bb::ObjectId lhs = e.lhs.is_constant() ? e.lhs.index : binding[e.lhs.index];
    const bb::ObjectId rhs = e.rhs.is_constant() ? e.rhs.index : binding[e.rhs.index];
    if ((lhs == rhs) != e.equal) return false;
  }
  return true;
}

// Every atom's mutex groups: one group per invariant and objects of its
// parameters.
void ground_mutex_groups(const bb::Domain& domain, const common::GroundAtomIndex& atoms,
                         std::size_t atom_count, GroundTask& out) {
  std::vector<std::vector<std::uint32_t>> groups(atom_count);
  std::unordered_map<std::vector<std::uint32_t>, std::uint32_t, KeyHash> ids;
  std::vector<std::uint32_t> key;
  const std::vector<Invariant> invariants = find_invariants(domain);
  for (std::uint32_t i = 0; i < invariants.size(); ++i)
    for (const InvariantPart& part : invariants[i].parts)
      for (const common::AtomId atom : atoms.of_predicate(part.predicate)) {
        key.assign(1, i);
        for (const std::uint32_t position : part.order)
          key.push_back(atoms.atom(atom).args[position]);
        const auto [it, inserted] = ids.emplace(key, static_cast<std::uint32_t>(ids.size()));
        groups[atom].push_back(it->second);
      }
  for (std::vector<std::uint32_t>& list : groups) {
    sort_unique(list);
    out.groups_of_atom.add(list);
  }
  out.mutex_group_count = ids.size();
}

}  // namespace

bool ground_task(const bb::PlanningTask& task, std::span<const bb::GroundAtom> state,
                 std::span<const GroundGoal> goals, const LiftedGoal* lifted, GroundTask& out,
                 std::vector<std::uint32_t>& start) {
  const bb::Domain& domain = task.domain;
  common::RelaxedExploration exploration = common::explore_relaxed(task, state);
  const common::GroundAtomIndex& atoms = exploration.atoms;
  const auto goal_atom = static_cast<std::uint32_t>(atoms.size());
  out.atom_count = atoms.size() + (lifted != nullptr ? 1 : 0);
  for (common::AtomId id = 0; id < exploration.init_count; ++id) start.push_back(id);

  for (const GroundGoal& goal : goals) {
    const std::optional<common::AtomId> id = atoms.find(goal.atom);
    if (goal.positive && !id) return false;
    if (id) (goal.positive ? out.positive_goals : out.negative_goals).push_back(*id);
  }
  if (lifted != nullptr) out.positive_goals.assign(1, goal_atom);
  sort_unique(out.positive_goals);
  sort_unique(out.negative_goals);

  std::vector<bool> mentioned_negatively(out.atom_count, false);
  for (std::uint32_t atom : out.negative_goals) mentioned_negatively[atom] = true;
  std::vector<std::uint32_t> pos, neg, add, del;
  bb::GroundAtom probe;
  auto add_instances = [&](bb::ActionId a, const bb::ActionSchema& action) {
    std::size_t instances = 0;
    common::InstanceEnumerator enumerator(domain, task.problem, action, atoms);
    enumerator.run([&](std::span<const bb::ObjectId> binding) {
      if (!equalities_hold(action, binding)) return true;
      for (std::vector<std::uint32_t>* list : {&pos, &neg, &add, &del}) list->clear();
      for (const bb::Literal& literal : action.precondition.literals) {
        common::ground_atom(literal.atom, binding, probe);
        const std::optional<common::AtomId> id = atoms.find(probe);
        // An atom outside the index never holds: the condition is true.
        if (id) (literal.positive ? pos : neg).push_back(*id);
      }
      for (const bb::Literal& effect : action.effects) {
        common::ground_atom(effect.atom, binding, probe);
        const std::optional<common::AtomId> id = atoms.find(probe);
        if (id) (effect.positive ? add : del).push_back(*id);
      }
      if (a == kGoalAction) add.push_back(goal_atom);
      for (std::vector<std::uint32_t>* list : {&pos, &neg, &add, &del}) sort_unique(*list);
      // PDDL applies the deletes first: an atom both deleted and added holds.
      std::erase_if(del,
                    [&](std::uint32_t d) { return std::binary_search(add.begin(), add.end(), d); });
      for (std::uint32_t atom : neg) mentioned_negatively[atom] = true;
      out.schema.push_back(a);
      out.bindings.add(binding);
      out.positive.add(pos);
      out.negative.add(neg);
      out.adds.add(add);
      out.deletes.add(del);
      ++instances;
      return true;
    });
    return instances;
  };
  for (bb::ActionId a = 0; a < domain.actions.size(); ++a)
    if (!is_synthetic_action(domain, a)) add_instances(a, domain.actions[a]);
  if (lifted != nullptr) {
    // The goal as a schema without effects: its instances are enumerated
    // as an action's are, against the relaxed-reachable atoms.
    bb::ActionSchema goal_schema;
    goal_schema.parameters.assign(lifted->parameters.begin(), lifted->parameters.end());
    goal_schema.precondition = *lifted->condition;
    if (add_instances(kGoalAction, goal_schema) == 0) return false;
  }

  out.negation.assign(out.atom_count, kNone);
  out.fact_count = out.atom_count;
  for (std::uint32_t atom = 0; atom < out.atom_count; ++atom) {
    if (!mentioned_negatively[atom]) continue;
    out.negation[atom] = static_cast<std::uint32_t>(out.fact_count++);
    out.negated.push_back(atom);
  }
  std::vector<std::vector<std::uint32_t>> consumers(out.fact_count), achievers(out.fact_count);
  std::vector<std::uint32_t> facts;
  for (std::uint32_t a = 0; a < out.action_count(); ++a) {
    facts.assign(out.positive[a].begin(), out.positive[a].end());
    for (std::uint32_t atom : out.negative[a]) facts.push_back(out.negation[atom]);
    out.pre_facts.add(facts);
    for (std::uint32_t f : facts) consumers[f].push_back(a);
    if (facts.empty()) out.no_pre.push_back(a);
    facts.assign(out.adds[a].begin(), out.adds[a].end());
    for (std::uint32_t atom : out.deletes[a])
      if (out.negation[atom] != kNone) facts.push_back(out.negation[atom]);
    out.add_facts.add(facts);
    for (std::uint32_t f : facts) achievers[f].push_back(a);
  }
  for (const std::vector<std::uint32_t>& list : consumers) out.consumers.add(list);
  for (const std::vector<std::uint32_t>& list : achievers) out.achievers.add(list);
  out.goal_facts = out.positive_goals;
  for (std::uint32_t atom : out.negative_goals) out.goal_facts.push_back(out.negation[atom]);
  ground_mutex_groups(domain, atoms, out.atom_count, out);
  out.atoms = std::make_shared<const common::GroundAtomIndex>(std::move(exploration.atoms));
  return true;
}

}  // namespace ipem::plugins::guides::ground

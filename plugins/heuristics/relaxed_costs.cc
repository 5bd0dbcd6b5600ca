// Building the h_add tables: grounding the achievers, a Dijkstra-style
// fixpoint over their instances, then the per-predicate tables the lifted
// estimate scans (relaxed_estimate.cc).

#include "plugins/heuristics/relaxed_costs.h"

#include <algorithm>
#include <cassert>
#include <functional>
#include <numeric>
#include <queue>
#include <utility>

#include "blackboard/method_preconditions.h"
#include "plugins/common/grounding.h"

namespace ipem::plugins::heuristics {
namespace {

namespace bb = ipem::blackboard;

bool has_add_effect(const bb::ActionSchema& action) {
  return std::any_of(action.effects.begin(), action.effects.end(),
                     [](const bb::Literal& effect) { return effect.positive; });
}

// What the fixpoint needs of the ground instances of the achievers, back to
// back: instance i's distinct positive preconditions, add effects and the
// init atoms it deletes.
struct InstanceTable {
  std::vector<bb::ActionId> action;
  std::vector<std::uint32_t> begin{0};  // 3 entries per instance, then the end
  std::vector<common::AtomId> atoms;

  std::size_t size() const { return action.size(); }
  std::span<const common::AtomId> part(std::size_t instance, std::size_t which) const {
    const std::uint32_t* b = begin.data() + 3 * instance + which;
    return {atoms.data() + b[0], atoms.data() + b[1]};
  }
  std::span<const common::AtomId> preconditions(std::size_t i) const { return part(i, 0); }
  std::span<const common::AtomId> adds(std::size_t i) const { return part(i, 1); }
  std::span<const common::AtomId> deletes(std::size_t i) const { return part(i, 2); }
  void close_part() { begin.push_back(static_cast<std::uint32_t>(atoms.size())); }
};

// Grounds one instance's literals to atom ids of the exploration. A
// precondition or add effect of an enumerated instance is always among the
// reached atoms: the exploration stopped at a fixpoint over exactly these
// instances.
class InstanceGrounder {
 public:
  explicit InstanceGrounder(const common::RelaxedExploration& exploration)
      : exploration_(exploration) {}

  void preconditions(const bb::ActionSchema& action, std::span<const bb::ObjectId> binding,
                     std::vector<common::AtomId>& out) {
    const std::size_t first = out.size();
    for (const bb::Literal& literal : action.precondition.literals)
      if (literal.positive) out.push_back(reached(literal.atom, binding));
    // (clear ?x) and (clear ?y) with ?x = ?y are one condition, counted once.
    std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
    out.erase(std::unique(out.begin() + static_cast<std::ptrdiff_t>(first), out.end()), out.end());
  }
  void effects(const bb::ActionSchema& action, std::span<const bb::ObjectId> binding, bool positive,
               std::vector<common::AtomId>& out) {
    for (const bb::Literal& effect : action.effects) {
      if (effect.positive != positive) continue;
      if (positive) {
        out.push_back(reached(effect.atom, binding));
        continue;
      }
      // Only deleting an init atom can make a negative literal true that
      // was false in init.
      common::ground_atom(effect.atom, binding, scratch_);
      const std::optional<common::AtomId> id = exploration_.atoms.find(scratch_);
      if (id && *id < exploration_.init_count) out.push_back(*id);
    }
  }

 private:
  common::AtomId reached(const bb::Atom& atom, std::span<const bb::ObjectId> binding) {
    common::ground_atom(atom, binding, scratch_);
    const std::optional<common::AtomId> id = exploration_.atoms.find(scratch_);
    assert(id.has_value());
    return *id;
  }

  const common::RelaxedExploration& exploration_;
  bb::GroundAtom scratch_;
};

constexpr std::uint32_t kNoInstance = std::numeric_limits<std::uint32_t>::max();

struct FixpointResult {
  std::vector<double> atom_cost;
  std::vector<double> instance_cost;
  // Per atom, the instance that first reached its final cost; kNoInstance
  // for init and unreached atoms.
  std::vector<std::uint32_t> best_instance;
};

// Knuth's generalisation of Dijkstra: an atom's cost is final when it
// leaves the queue, since an instance never costs less than any of its
// preconditions.
FixpointResult fixpoint(const common::RelaxedExploration& exploration,
                        const InstanceTable& instances) {
  const std::size_t atom_count = exploration.atoms.size();
  std::vector<double> atom_cost(atom_count, kInfiniteCost);
  std::vector<double> instance_cost(instances.size(), kInfiniteCost);
  std::vector<std::uint32_t> best_instance(atom_count, kNoInstance);

  // consumers[consumer_begin[a], consumer_begin[a + 1]): instances needing a.
  std::vector<std::uint32_t> consumer_begin(atom_count + 1, 0);
  std::vector<std::uint32_t> remaining(instances.size());
  for (std::size_t i = 0; i < instances.size(); ++i) {
    remaining[i] = static_cast<std::uint32_t>(instances.preconditions(i).size());
    for (common::AtomId a : instances.preconditions(i)) ++consumer_begin[a + 1];
  }
  std::partial_sum(consumer_begin.begin(), consumer_begin.end(), consumer_begin.begin());
  std::vector<std::uint32_t> consumers(consumer_begin.back());
  {
    std::vector<std::uint32_t> next(consumer_begin.begin(), consumer_begin.end() - 1);
    for (std::size_t i = 0; i < instances.size(); ++i)
      for (common::AtomId a : instances.preconditions(i))
        consumers[next[a]++] = static_cast<std::uint32_t>(i);
  }

  using Entry = std::pair<double, common::AtomId>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  std::vector<double> precondition_sum(instances.size(), 0.0);
  auto fire = [&](std::size_t i) {
    const double cost = 1.0 + precondition_sum[i];
    instance_cost[i] = cost;
    for (common::AtomId a : instances.adds(i)) {
      if (cost >= atom_cost[a]) continue;
      atom_cost[a] = cost;
      best_instance[a] = static_cast<std::uint32_t>(i);
      queue.emplace(cost, a);
    }
  };
  for (common::AtomId a = 0; a < exploration.init_count; ++a) {
    atom_cost[a] = 0.0;
    queue.emplace(0.0, a);
  }
  for (std::size_t i = 0; i < instances.size(); ++i)
    if (remaining[i] == 0) fire(i);

  std::vector<bool> final_cost(atom_count, false);
  while (!queue.empty()) {
    const auto [cost, a] = queue.top();
    queue.pop();
    if (final_cost[a]) continue;  // a stale, dearer entry
    final_cost[a] = true;
    for (std::uint32_t c = consumer_begin[a]; c < consumer_begin[a + 1]; ++c) {
      const std::uint32_t i = consumers[c];
      precondition_sum[i] += cost;
      if (--remaining[i] == 0) fire(i);
    }
  }
  return {std::move(atom_cost), std::move(instance_cost), std::move(best_instance)};
}

}  // namespace

RelaxedCosts::RelaxedCosts(const bb::PlanningTask& task)
    : object_count_(task.problem.objects.size()) {
  const bb::Domain& domain = task.domain;
  const common::RelaxedExploration exploration = common::explore_relaxed(task);
  InstanceGrounder grounder(exploration);
  schema_costs_.assign(domain.actions.size(), kInfiniteCost);

  InstanceTable instances;
  for (bb::ActionId a = 0; a < domain.actions.size(); ++a) {
    const bb::ActionSchema& action = domain.actions[a];
    if (!exploration.reachable[a] || is_synthetic_action(domain, a) || !has_add_effect(action))
      continue;
    common::InstanceEnumerator enumerator(domain, task.problem, action, exploration.atoms);
    enumerator.run([&](std::span<const bb::ObjectId> binding) {
      instances.action.push_back(a);
      grounder.preconditions(action, binding, instances.atoms);
      instances.close_part();
      grounder.effects(action, binding, true, instances.atoms);
      instances.close_part();
      grounder.effects(action, binding, false, instances.atoms);
      instances.close_part();
      return true;
    });
  }
  achiever_instance_count_ = instances.size();

  const auto [atom_costs, instance_costs, best_instance] = fixpoint(exploration, instances);
  std::vector<double> delete_costs(exploration.init_count, kInfiniteCost);
  for (std::size_t i = 0; i < instances.size(); ++i) {
    double& schema = schema_costs_[instances.action[i]];
    schema = std::min(schema, instance_costs[i]);
    for (common::AtomId a : instances.deletes(i))
      delete_costs[a] = std::min(delete_costs[a], instance_costs[i]);
  }

  // The other actions achieve nothing, so they only need their own costs
  // (and what they delete), now that the atoms' costs are known.
  std::vector<common::AtomId> scratch;
  for (bb::ActionId a = 0; a < domain.actions.size(); ++a) {
    const bb::ActionSchema& action = domain.actions[a];
    if (!exploration.reachable[a] || (!is_synthetic_action(domain, a) && has_add_effect(action)))
      continue;
    const bool deletes = std::any_of(action.effects.begin(), action.effects.end(),
                                     [](const bb::Literal& effect) { return !effect.positive; });
    common::InstanceEnumerator enumerator(domain, task.problem, action, exploration.atoms);
    enumerator.run([&](std::span<const bb::ObjectId> binding) {
      scratch.clear();
      grounder.preconditions(action, binding, scratch);
      double cost = 1.0;
      for (common::AtomId p : scratch) cost += atom_costs[p];
      schema_costs_[a] = std::min(schema_costs_[a], cost);
      if (!deletes) return cost > 1.0;  // 1 is as cheap as an instance gets
      scratch.clear();
      grounder.effects(action, binding, false, scratch);
      for (common::AtomId d : scratch) delete_costs[d] = std::min(delete_costs[d], cost);
      return true;
    });
  }

  std::vector<std::vector<std::uint32_t>> by_predicate(domain.predicates.size());
  for (bb::PredicateId p = 0; p < domain.predicates.size(); ++p)
    for (common::AtomId a : exploration.atoms.of_predicate(p))
      if (atom_costs[a] < kInfiniteCost) by_predicate[p].push_back(a);
  const std::vector<ReachedAtom> reached =
      build_tables(domain, exploration, by_predicate, atom_costs, delete_costs);

  // Keep only the instances some atom has as its best achiever, numbered in
  // the order of the atoms they achieve, so the graph is as deterministic as
  // the tables.
  best_achiever_.assign(reached_count_, kNoAchiever);
  std::vector<AchieverId> kept(instances.size(), kNoAchiever);
  std::vector<common::AtomId> by_reached(reached_count_);
  for (common::AtomId a = 0; a < reached.size(); ++a)
    if (reached[a] != common::kNoAtom) by_reached[reached[a]] = a;
  for (ReachedAtom r = 0; r < reached_count_; ++r) {
    const std::uint32_t instance = best_instance[by_reached[r]];
    if (instance == kNoInstance) continue;
    if (kept[instance] == kNoAchiever) {
      kept[instance] = static_cast<AchieverId>(achiever_actions_.size());
      achiever_actions_.push_back(instances.action[instance]);
      for (common::AtomId p : instances.preconditions(instance))
        achiever_preconditions_.push_back(reached[p]);
      achiever_begin_.push_back(static_cast<std::uint32_t>(achiever_preconditions_.size()));
    }
    best_achiever_[r] = kept[instance];
  }
}

std::vector<ReachedAtom> RelaxedCosts::build_tables(
    const bb::Domain& domain, const common::RelaxedExploration& exploration,
    const std::vector<std::vector<common::AtomId>>& by_predicate,
    const std::vector<double>& atom_costs, const std::vector<double>& delete_costs) {
  std::vector<ReachedAtom> reached(exploration.atoms.size(), common::kNoAtom);
  predicates_.resize(by_predicate.size());
  first_reached_.assign(by_predicate.size() + 1, 0);
  for (bb::PredicateId p = 0; p < by_predicate.size(); ++p) {
    PredicateTable& table = predicates_[p];
    std::vector<common::AtomId> ids = by_predicate[p];
    first_reached_[p] = static_cast<ReachedAtom>(reached_count_);
    reached_count_ += ids.size();
    // Ties by objects, so that the tables do not depend on grounding order.
    std::sort(ids.begin(), ids.end(), [&](common::AtomId x, common::AtomId y) {
      if (atom_costs[x] != atom_costs[y]) return atom_costs[x] < atom_costs[y];
      return exploration.atoms.atom(x).args < exploration.atoms.atom(y).args;
    });
    table.arity = static_cast<std::uint32_t>(domain.predicates[p].parameters.size());
    for (common::AtomId id : ids) {
      reached[id] = first_reached_[p] + static_cast<ReachedAtom>(table.costs.size());
      const bb::GroundAtom& atom = exploration.atoms.atom(id);
      table.args.insert(table.args.end(), atom.args.begin(), atom.args.end());
      table.costs.push_back(atom_costs[id]);
      table.delete_costs.push_back(id < exploration.init_count ? delete_costs[id] : kInfiniteCost);
    }
    table.lexicographic.resize(ids.size());
    std::iota(table.lexicographic.begin(), table.lexicographic.end(), 0u);
    std::sort(table.lexicographic.begin(), table.lexicographic.end(),
              [&](std::uint32_t x, std::uint32_t y) {
                return std::ranges::lexicographical_compare(table.atom(x), table.atom(y));
              });
    // Counting sort per position; atom numbers stay ascending in each list.
    const std::size_t stride = object_count_ + 1;
    table.posting_begin.assign(table.arity * stride, 0);
    table.postings.resize(table.arity * ids.size());
    for (std::uint32_t i = 0; i < table.arity; ++i) {
      std::uint32_t* begin = table.posting_begin.data() + i * stride;
      for (std::uint32_t k = 0; k < ids.size(); ++k) ++begin[table.atom(k)[i] + 1];
      std::partial_sum(begin, begin + stride, begin);
      std::vector<std::uint32_t> next(begin, begin + object_count_);
      std::uint32_t* postings = table.postings.data() + i * ids.size();
      for (std::uint32_t k = 0; k < ids.size(); ++k) postings[next[table.atom(k)[i]]++] = k;
    }
  }
  first_reached_.back() = static_cast<ReachedAtom>(reached_count_);
  return reached;
}

}  // namespace ipem::plugins::heuristics

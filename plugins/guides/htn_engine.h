#pragma once
// The progression HTN search itself (see htn_search.h for what it finds and
// htn_network.h for how): one search over one task, its ground tasks
// interned lazily, its nodes deduplicated on (state, network). Members are
// defined in htn_grounding.cc (interning, method instances) and
// htn_search.cc (the search loop, reconstruction).

#include <deque>
#include <numeric>
#include <optional>
#include <set>
#include <span>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "blackboard/method_preconditions.h"
#include "blackboard/schema.h"
#include "blackboard/topological_order.h"
#include "plugins/common/grounding.h"
#include "plugins/guides/forward_search.h"
#include "plugins/guides/htn_network.h"
#include "plugins/guides/htn_search.h"
#include "plugins/heuristics/task_costs.h"

namespace ipem::plugins::guides::htn {

class HtnSearch {
 public:
  // `total_order`: search only the networks in which every method's
  // subtasks, and the initial network's, run one after another in a
  // topological order of their orderings (the lowest index first).
  HtnSearch(const bb::PlanningTask& task, std::span<const bb::GroundAtom> state,
            std::span<const GroundGoal> goals, const ForwardSearchLimits& limits, bool total_order)
      : domain_(task.domain),
        problem_(task.problem),
        limits_(limits),
        total_order_(total_order),
        exploration_(common::explore_relaxed(task, state)),
        costs_(task),
        words_(std::max<std::size_t>(1, (exploration_.atoms.size() + 63) / 64)),
        node_ids_(1024, NodeHash{this}, NodeEqual{this}) {
    static_.assign(domain_.predicates.size(), true);
    for (const bb::ActionSchema& action : domain_.actions)
      for (const bb::Literal& effect : action.effects) static_[effect.atom.predicate] = false;
    start_.assign(words_, 0);
    for (common::AtomId id = 0; id < exploration_.init_count; ++id) set(start_, id);
    has_precondition_method_.assign(domain_.tasks.size(), false);
    for (bb::CompoundTaskId t = 0; t < domain_.tasks.size(); ++t)
      for (bb::MethodId m : domain_.tasks[t].methods)
        if (method_precondition_action(domain_, m)) has_precondition_method_[t] = true;
    for (const GroundGoal& goal : goals) {
      const std::optional<common::AtomId> id = exploration_.atoms.find(goal.atom);
      if (!id) {
        if (goal.positive) unreachable_goal_ = true;
        continue;
      }
      goals_.emplace_back(*id, goal.positive);
    }
    objects_of_.resize(domain_.types.size());
  }
  HtnSearch(const HtnSearch&) = delete;
  HtnSearch& operator=(const HtnSearch&) = delete;

  HtnSearchResult run();
  // Whether total_order imposed an ordering the domain does not: only then
  // can the unrestricted search find more.
  bool restricted() const { return restricted_; }

 private:
  struct NodeHash {
    const HtnSearch* search;
    std::size_t operator()(std::uint32_t id) const { return search->hash_node(id); }
  };
  struct NodeEqual {
    const HtnSearch* search;
    bool operator()(std::uint32_t a, std::uint32_t b) const { return search->equal_nodes(a, b); }
  };

  static void set(std::vector<std::uint64_t>& s, std::uint32_t atom) {
    s[atom >> 6] |= std::uint64_t{1} << (atom & 63);
  }
  static void clear(std::vector<std::uint64_t>& s, std::uint32_t atom) {
    s[atom >> 6] &= ~(std::uint64_t{1} << (atom & 63));
  }

  std::size_t hash_node(std::uint32_t id) const {
    const SearchNode& node = nodes_[id];
    std::vector<std::uint32_t> key;
    key.reserve(1 + node.network.tasks.size() + 2 * node.network.edges.size());
    key.push_back(node.state);
    key.insert(key.end(), node.network.tasks.begin(), node.network.tasks.end());
    for (const auto& [a, b] : node.network.edges) {
      key.push_back(a);
      key.push_back(b);
    }
    return KeyHash{}(key);
  }
  bool equal_nodes(std::uint32_t a, std::uint32_t b) const {
    const SearchNode& x = nodes_[a];
    const SearchNode& y = nodes_[b];
    return x.state == y.state && x.network.tasks == y.network.tasks &&
           x.network.edges == y.network.edges;
  }

  std::uint32_t intern_state(const std::vector<std::uint64_t>& s) {
    const auto [it, inserted] = state_ids_.emplace(s, static_cast<std::uint32_t>(states_.size()));
    if (inserted) states_.push_back(s);
    return it->second;
  }

  const std::vector<bb::ObjectId>& objects_of(const bb::TypeSpec& spec) {
    // Cached per single-type spec; `either` specs are computed each time.
    if (spec.alternatives.size() == 1) {
      std::optional<std::vector<bb::ObjectId>>& cached = objects_of_[spec.alternatives[0]];
      if (!cached) {
        cached.emplace();
        for (bb::ObjectId o = 0; o < problem_.objects.size(); ++o)
          if (domain_.fits(problem_.objects[o].types, spec)) cached->push_back(o);
      }
      return *cached;
    }
    either_scratch_.clear();
    for (bb::ObjectId o = 0; o < problem_.objects.size(); ++o)
      if (domain_.fits(problem_.objects[o].types, spec)) either_scratch_.push_back(o);
    return either_scratch_;
  }
  bool fits(bb::ObjectId o, const bb::TypeSpec& spec) const {
    return o < problem_.objects.size() && domain_.fits(problem_.objects[o].types, spec);
  }

  std::uint32_t intern_action(bb::ActionId a, std::vector<bb::ObjectId> args);
  std::uint32_t intern_compound(bb::CompoundTaskId t, std::vector<bb::ObjectId> args);
  void expand_compound(std::uint32_t id);
  double task_cost(std::uint32_t ref) {
    if (!is_compound(ref)) return costs_.primitive_steps(actions_[ref_id(ref)].action);
    expand_compound(ref_id(ref));
    return compounds_[ref_id(ref)].cost;
  }
  // Every binding of `method` that agrees with `args` (one per task
  // parameter; empty for the initial network) and passes the static
  // pruning, as instances.
  void instantiate(const bb::Method& method, bb::MethodId id, std::span<const bb::ObjectId> args,
                   std::vector<MethodInstance>& out);
  bool applicable(std::uint32_t ground_action, const std::vector<std::uint64_t>& s) const {
    const GroundAction& a = actions_[ground_action];
    if (!a.possible) return false;
    for (std::uint32_t atom : a.positive)
      if (!holds(s, atom)) return false;
    for (std::uint32_t atom : a.negative)
      if (holds(s, atom)) return false;
    return true;
  }
  std::vector<std::uint64_t> apply(std::uint32_t ground_action,
                                   const std::vector<std::uint64_t>& s) const {
    std::vector<std::uint64_t> next = s;
    for (std::uint32_t atom : actions_[ground_action].deletes) clear(next, atom);
    for (std::uint32_t atom : actions_[ground_action].adds) set(next, atom);
    return next;
  }
  bool goals_hold(const std::vector<std::uint64_t>& s) const {
    for (const auto& [atom, positive] : goals_)
      if (holds(s, atom) != positive) return false;
    return true;
  }
  // h of a network in a state; kInfiniteCost for a dead end.
  double evaluate(const Network& net, const std::vector<std::uint64_t>& s) {
    double h = 0;
    for (std::uint32_t ref : net.tasks) h += task_cost(ref);
    // A primitive task without predecessors that is not applicable now
    // needs at least one other step first (not admissible: greedy search).
    open_scratch_.assign(net.tasks.size(), true);
    for (const auto& edge : net.edges) open_scratch_[edge.second] = false;
    for (std::uint32_t i = 0; i < net.tasks.size(); ++i)
      if (open_scratch_[i] && !is_compound(net.tasks[i]) && !applicable(ref_id(net.tasks[i]), s))
        h += 1;
    for (const auto& [atom, positive] : goals_)
      if (holds(s, atom) != positive) h += 1;
    return h;
  }
  // Adds the node unless known or a dead end; true when it is a solution.
  bool add_node(SearchNode node, std::size_t& generated_goal);
  HtnSearchResult reconstruct(std::uint32_t goal);

  const bb::Domain& domain_;
  const bb::Problem& problem_;
  ForwardSearchLimits limits_;
  bool total_order_ = false;
  bool restricted_ = false;

  // The orderings of a network of k subtasks made total: consecutive pairs
  // of a topological order (the lowest index first). Notes in restricted_
  // when the order was not total already.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> chain(
      const std::vector<std::pair<std::uint32_t, std::uint32_t>>& orderings, std::size_t k) {
    std::vector<std::uint32_t> subtasks(k);
    std::iota(subtasks.begin(), subtasks.end(), 0u);
    const std::vector<std::uint32_t> order =
        bb::topological_order(subtasks, orderings, [this](const std::set<std::uint32_t>& ready) {
          if (ready.size() > 1) restricted_ = true;
          return *ready.begin();
        });
    if (order.size() != k) return orderings;  // a cycle: leave it to the search
    std::vector<std::pair<std::uint32_t, std::uint32_t>> result;
    for (std::size_t i = 1; i < k; ++i) result.emplace_back(order[i - 1], order[i]);
    return result;
  }
  common::RelaxedExploration exploration_;
  heuristics::TaskDecompositionCosts costs_;
  std::size_t words_;
  std::vector<bool> static_;  // per predicate: no action changes it
  std::vector<std::uint64_t> start_;
  std::vector<bool> has_precondition_method_;
  std::vector<std::pair<std::uint32_t, bool>> goals_;
  bool unreachable_goal_ = false;
  std::vector<std::optional<std::vector<bb::ObjectId>>> objects_of_;
  std::vector<bb::ObjectId> either_scratch_;
  std::vector<bool> open_scratch_;
  std::size_t expansions_ = 0;

  std::vector<GroundAction> actions_;
  std::unordered_map<std::vector<std::uint32_t>, std::uint32_t, KeyHash> action_ids_;
  std::vector<GroundCompound> compounds_;
  std::unordered_map<std::vector<std::uint32_t>, std::uint32_t, KeyHash> compound_ids_;
  std::vector<MethodInstance> root_instances_;
  bb::Method root_;

  std::vector<std::vector<std::uint64_t>> states_;
  std::unordered_map<std::vector<std::uint64_t>, std::uint32_t, KeyHash> state_ids_;
  std::vector<SearchNode> nodes_;
  std::unordered_set<std::uint32_t, NodeHash, NodeEqual> node_ids_;
  std::vector<std::deque<std::uint32_t>> buckets_;
  std::size_t min_bucket_ = 0;
  std::size_t queued_ = 0;
};

}  // namespace ipem::plugins::guides::htn

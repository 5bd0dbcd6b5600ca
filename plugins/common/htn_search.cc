#include "plugins/common/htn_search.h"

#include <algorithm>
#include <deque>
#include <functional>
#include <numeric>
#include <optional>
#include <set>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "blackboard/topological_order.h"
#include "plugins/common/grounding.h"
#include "plugins/common/method_preconditions.h"
#include "plugins/common/task_costs.h"

namespace ipem::plugins::common {

namespace bb = ipem::blackboard;

namespace {

// Design notes.
//
// Ground tasks are interned lazily: a ground action (schema + objects) once
// with its precondition and effects as atom ids of the relaxed exploration
// from the start state (an atom outside it never holds); a ground compound
// task (task + objects) once with the list of its method instances, made
// the first time a network holds it. A method instance is a method and a
// binding that pass the static pruning; its subtasks are ground.
//
// Networks: tasks (ground references, compound ones tagged in the lowest
// bit) and the ordering as sorted (before, after) index pairs. A
// decomposed task's successors are inherited only by the method's last
// subtasks (those no other subtask of the method follows), which keeps the
// transitive closure without piling up implied pairs.
//
// Branching (after Höller et al. 2020): when a task without predecessors is
// compound and none of its methods has a precondition, its decompositions
// commute with every other progression, so the node's children are just
// its method instances. Otherwise the children are every applicable
// primitive task without predecessors, and every method instance of every
// compound task without predecessors whose precondition holds in the
// node's state: the synthetic precondition action is applied at once, as
// the next step of the sequence. The decomposition found is valid: the
// precondition action follows the compound task's predecessors (the task
// had none left) and precedes its subtasks. Nothing is lost either: a
// solution applying it at some later point is found by decomposing the
// task at that point, which the search tries too. When the decomposed task
// is the only task without predecessors and the method's subtasks begin
// with a single primitive one, that one must be applied next; an instance
// for which it is not applicable in the state is left out.
//
// Search: greedy best-first on h = the least number of primitive steps the
// network's tasks need (task_costs.h; per ground compound task the least
// over its instances) plus the number of goals that do not hold, FIFO
// among equals, with duplicate detection on (state, network).

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr bb::ObjectId kUnbound = std::numeric_limits<bb::ObjectId>::max();

bool holds(const std::vector<std::uint64_t>& state, std::uint32_t atom) {
  return (state[atom >> 6] >> (atom & 63)) & 1U;
}

struct GroundAction {
  bb::ActionId action = 0;
  std::vector<bb::ObjectId> args;
  bool possible = true;  // relaxed-reachable preconditions, equalities hold
  std::vector<std::uint32_t> positive, negative, adds, deletes;
};

struct MethodInstance {
  bb::MethodId method = 0;
  std::vector<bb::ObjectId> binding;
  std::uint32_t precondition = kNone;   // ground action
  std::vector<std::uint32_t> subtasks;  // task references, in the method's order
  std::vector<std::pair<std::uint32_t, std::uint32_t>> orderings;
  std::vector<std::uint32_t> sinks;       // subtasks no other subtask follows
  std::uint32_t first_primitive = kNone;  // the only first subtask, when primitive
  double cost = 0;
};

struct GroundCompound {
  bb::CompoundTaskId task = 0;
  std::vector<bb::ObjectId> args;
  bool expanded = false;
  std::vector<MethodInstance> instances;
  double cost = kInfiniteCost;
};

bool is_compound(std::uint32_t ref) { return ref & 1U; }
std::uint32_t ref_id(std::uint32_t ref) { return ref >> 1; }
std::uint32_t primitive_ref(std::uint32_t id) { return id << 1; }
std::uint32_t compound_ref(std::uint32_t id) { return (id << 1) | 1U; }

struct KeyHash {
  template <typename Word>
  std::size_t operator()(const std::vector<Word>& key) const noexcept {
    std::uint64_t h = 0x9e3779b97f4a7c15ULL;
    for (const std::uint64_t v : key) {
      h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
      h *= 0xff51afd7ed558ccdULL;
    }
    return static_cast<std::size_t>(h ^ (h >> 33));
  }
};

struct Network {
  std::vector<std::uint32_t> tasks;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;  // sorted, unique
  std::vector<std::uint32_t> tags;  // decomposition nodes, when reconstructing
};

// Removes task i, which has no predecessors; returns its successors'
// indices after the removal.
std::vector<std::uint32_t> remove_task(Network& net, std::uint32_t i) {
  std::vector<std::uint32_t> successors;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  auto renumber = [i](std::uint32_t x) { return x > i ? x - 1 : x; };
  for (const auto& [a, b] : net.edges) {
    if (a == i) {
      successors.push_back(renumber(b));
      continue;
    }
    edges.emplace_back(renumber(a), renumber(b));
  }
  net.edges = std::move(edges);
  net.tasks.erase(net.tasks.begin() + i);
  if (!net.tags.empty()) net.tags.erase(net.tags.begin() + i);
  return successors;
}

void normalize(Network& net) {
  std::sort(net.edges.begin(), net.edges.end());
  net.edges.erase(std::unique(net.edges.begin(), net.edges.end()), net.edges.end());
}

// Replaces task i by the instance's subtasks; `tags` (if reconstructing)
// are their decomposition nodes.
void decompose_task(Network& net, std::uint32_t i, const MethodInstance& instance,
                    std::span<const std::uint32_t> tags) {
  const std::vector<std::uint32_t> successors = remove_task(net, i);
  const auto base = static_cast<std::uint32_t>(net.tasks.size());
  net.tasks.insert(net.tasks.end(), instance.subtasks.begin(), instance.subtasks.end());
  if (!tags.empty()) net.tags.insert(net.tags.end(), tags.begin(), tags.end());
  for (const auto& [a, b] : instance.orderings) net.edges.emplace_back(base + a, base + b);
  for (std::uint32_t s : instance.sinks)
    for (std::uint32_t x : successors) net.edges.emplace_back(base + s, x);
  normalize(net);
}

struct SearchNode {
  std::uint32_t state = 0;
  Network network;
  std::uint32_t parent = kNone;
  // How it was made from its parent: the task progressed, and for a
  // decomposition the instance (kNone for a primitive task). For a root,
  // `instance` is the binding of the initial network.
  std::uint32_t task = kNone;
  std::uint32_t instance = kNone;
};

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
        exploration_(explore_relaxed(task, state)),
        costs_(task),
        words_(std::max<std::size_t>(1, (exploration_.atoms.size() + 63) / 64)),
        node_ids_(1024, NodeHash{this}, NodeEqual{this}) {
    static_.assign(domain_.predicates.size(), true);
    for (const bb::ActionSchema& action : domain_.actions)
      for (const bb::Literal& effect : action.effects) static_[effect.atom.predicate] = false;
    start_.assign(words_, 0);
    for (AtomId id = 0; id < exploration_.init_count; ++id) set(start_, id);
    has_precondition_method_.assign(domain_.tasks.size(), false);
    for (bb::CompoundTaskId t = 0; t < domain_.tasks.size(); ++t)
      for (bb::MethodId m : domain_.tasks[t].methods)
        if (method_precondition_action(domain_, m)) has_precondition_method_[t] = true;
    for (const GroundGoal& goal : goals) {
      const std::optional<AtomId> id = exploration_.atoms.find(goal.atom);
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
  RelaxedExploration exploration_;
  TaskDecompositionCosts costs_;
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
    ground_atom(literal.atom, ground.args, probe);
    const std::optional<AtomId> id = exploration_.atoms.find(probe);
    if (!id) {
      if (literal.positive) ground.possible = false;
      continue;
    }
    (literal.positive ? ground.positive : ground.negative).push_back(*id);
    if (!literal.positive && static_[literal.atom.predicate] && holds(start_, *id))
      ground.possible = false;
  }
  for (const bb::Literal& effect : schema.effects) {
    ground_atom(effect.atom, ground.args, probe);
    const std::optional<AtomId> id = exploration_.atoms.find(probe);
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
  if (inserted) compounds_.push_back(GroundCompound{t, std::move(args), false, {}, kInfiniteCost});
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
        costs_.min_primitive_steps(subtask.call.index) == kInfiniteCost)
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
      const std::optional<AtomId> atom = exploration_.atoms.find(probe);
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

bool HtnSearch::add_node(SearchNode node, std::size_t& goal) {
  const std::vector<std::uint64_t>& s = states_[node.state];
  const double h = evaluate(node.network, s);
  if (h == kInfiniteCost) return false;
  const auto id = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back(std::move(node));
  if (!node_ids_.insert(id).second) {
    nodes_.pop_back();
    return false;
  }
  if (nodes_[id].network.tasks.empty() && goals_hold(s)) {
    goal = id;
    return true;
  }
  const auto key = static_cast<std::size_t>(h);
  if (key >= buckets_.size()) buckets_.resize(key + 1);
  buckets_[key].push_back(id);
  min_bucket_ = std::min(min_bucket_, key);
  ++queued_;
  return false;
}

HtnSearchResult HtnSearch::run() {
  HtnSearchResult result;
  result.outcome = ForwardSearchResult::Outcome::kExhausted;
  if (unreachable_goal_) return result;
  root_.parameters = problem_.htn.parameters;
  root_.network = problem_.htn;
  root_.network.parameters.clear();
  instantiate(root_, kNone, {}, root_instances_);
  const std::uint32_t start = intern_state(start_);
  std::size_t goal = kNone;
  for (std::uint32_t r = 0; r < root_instances_.size(); ++r) {
    SearchNode node;
    node.state = start;
    node.network.tasks = root_instances_[r].subtasks;
    node.network.edges = root_instances_[r].orderings;
    normalize(node.network);
    node.instance = r;
    if (add_node(std::move(node), goal)) return reconstruct(static_cast<std::uint32_t>(goal));
  }

  std::vector<std::uint32_t> predecessors;
  while (queued_ > 0) {
    if (result.expansions >= limits_.max_expansions || limits_.past_deadline(result.expansions)) {
      result.outcome = ForwardSearchResult::Outcome::kLimit;
      return result;
    }
    while (buckets_[min_bucket_].empty()) ++min_bucket_;
    const std::uint32_t id = buckets_[min_bucket_].front();
    buckets_[min_bucket_].pop_front();
    --queued_;
    ++result.expansions;
    expansions_ = result.expansions;
    const Network net = nodes_[id].network;
    const std::vector<std::uint64_t> s = states_[nodes_[id].state];
    predecessors.assign(net.tasks.size(), 0);
    for (const auto& edge : net.edges) ++predecessors[edge.second];
    std::vector<std::uint32_t> open;
    for (std::uint32_t i = 0; i < net.tasks.size(); ++i)
      if (predecessors[i] == 0) open.push_back(i);
    const bool sole = open.size() == 1;

    auto decompose = [&](std::uint32_t i, bool check_precondition) {
      const std::uint32_t c = ref_id(net.tasks[i]);
      expand_compound(c);
      for (std::uint32_t k = 0; k < compounds_[c].instances.size(); ++k) {
        const MethodInstance& instance = compounds_[c].instances[k];
        if (check_precondition && instance.precondition != kNone &&
            !applicable(instance.precondition, s))
          continue;
        if (sole && instance.first_primitive != kNone && !applicable(instance.first_primitive, s))
          continue;
        SearchNode child;
        child.state = nodes_[id].state;
        child.network = net;
        decompose_task(child.network, i, instance, {});
        child.parent = id;
        child.task = i;
        child.instance = k;
        if (add_node(std::move(child), goal)) return true;
      }
      return false;
    };

    // Decompositions by methods without preconditions commute with every
    // other progression, so one such compound task is decomposed (the
    // oldest, which measured best on transport-po), beside
    // the applicable primitive tasks and the compound tasks with
    // preconditions.
    std::uint32_t free_compound = kNone;
    for (std::uint32_t i : open)
      if (is_compound(net.tasks[i]) &&
          !has_precondition_method_[compounds_[ref_id(net.tasks[i])].task]) {
        free_compound = i;
        break;
      }
    if (free_compound != kNone && decompose(free_compound, false))
      return reconstruct(static_cast<std::uint32_t>(goal));
    for (std::uint32_t i : open) {
      if (is_compound(net.tasks[i])) {
        if (i != free_compound && decompose(i, true))
          return reconstruct(static_cast<std::uint32_t>(goal));
        continue;
      }
      const std::uint32_t a = ref_id(net.tasks[i]);
      if (!applicable(a, s)) continue;
      SearchNode child;
      child.state = intern_state(apply(a, s));
      child.network = net;
      remove_task(child.network, i);
      child.parent = id;
      child.task = i;
      if (add_node(std::move(child), goal)) return reconstruct(static_cast<std::uint32_t>(goal));
    }
  }
  return result;
}

HtnSearchResult HtnSearch::reconstruct(std::uint32_t goal) {
  HtnSearchResult result;
  result.outcome = ForwardSearchResult::Outcome::kFound;
  result.expansions = expansions_;
  std::vector<std::uint32_t> path;
  for (std::uint32_t n = goal; n != kNone; n = nodes_[n].parent) path.push_back(n);
  std::reverse(path.begin(), path.end());

  auto make_node = [&](std::uint32_t ref) {
    DecompositionNode node;
    if (is_compound(ref)) {
      node.primitive = false;
      node.index = compounds_[ref_id(ref)].task;
      node.args = compounds_[ref_id(ref)].args;
    } else {
      node.index = actions_[ref_id(ref)].action;
      node.args = actions_[ref_id(ref)].args;
    }
    result.nodes.push_back(std::move(node));
    return static_cast<std::uint32_t>(result.nodes.size() - 1);
  };
  auto place = [&](std::uint32_t node) {
    result.nodes[node].position = static_cast<std::uint32_t>(result.sequence.size());
    result.sequence.push_back(node);
  };

  const MethodInstance& root = root_instances_[nodes_[path.front()].instance];
  Network net;
  net.tasks = root.subtasks;
  net.edges = root.orderings;
  normalize(net);
  for (std::uint32_t ref : root.subtasks) {
    net.tags.push_back(make_node(ref));
    result.roots.push_back(net.tags.back());
  }
  for (std::size_t step = 1; step < path.size(); ++step) {
    const SearchNode& node = nodes_[path[step]];
    const std::uint32_t i = node.task;
    const std::uint32_t tag = net.tags[i];
    if (node.instance == kNone) {
      place(tag);
      remove_task(net, i);
      continue;
    }
    const MethodInstance& instance = compounds_[ref_id(net.tasks[i])].instances[node.instance];
    if (instance.precondition != kNone) {
      const std::uint32_t pre = make_node(primitive_ref(instance.precondition));
      result.nodes[tag].precondition = pre;
      place(pre);
    }
    std::vector<std::uint32_t> children;
    for (std::uint32_t ref : instance.subtasks) children.push_back(make_node(ref));
    result.nodes[tag].method = instance.method;
    result.nodes[tag].method_binding = instance.binding;
    result.nodes[tag].children = children;
    decompose_task(net, i, instance, children);
  }
  return result;
}

}  // namespace

HtnSearchResult htn_search(const bb::PlanningTask& task, std::span<const bb::GroundAtom> state,
                           std::span<const GroundGoal> goals, const ForwardSearchLimits& limits) {
  // Total orders first: a solution of a network made total is one of the
  // network, and without the interleavings the search is far smaller
  // (transport with its deliveries in any order). Only if that fails, and
  // the restriction did restrict, the whole space.
  HtnSearchResult result;
  bool restricted = false;
  {
    ForwardSearchLimits first = limits;
    first.max_expansions = limits.max_expansions / 2;
    HtnSearch search(task, state, goals, first, true);
    result = search.run();
    restricted = search.restricted();
  }
  if (result.outcome == ForwardSearchResult::Outcome::kFound || !restricted) return result;
  if (limits.deadline && std::chrono::steady_clock::now() >= *limits.deadline) return result;
  ForwardSearchLimits rest = limits;
  rest.max_expansions = limits.max_expansions - std::min(limits.max_expansions, result.expansions);
  const std::size_t spent = result.expansions;
  HtnSearch search(task, state, goals, rest, false);
  result = search.run();
  result.expansions += spent;
  return result;
}

}  // namespace ipem::plugins::common

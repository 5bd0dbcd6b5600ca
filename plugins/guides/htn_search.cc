#include "plugins/guides/htn_search.h"

#include <algorithm>
#include <chrono>

#include "plugins/guides/htn_engine.h"

namespace ipem::plugins::guides {

namespace htn {

bool HtnSearch::add_node(SearchNode node, std::size_t& goal) {
  const std::vector<std::uint64_t>& s = states_[node.state];
  const double h = evaluate(node.network, s);
  if (h == heuristics::kInfiniteCost) return false;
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

}  // namespace htn

namespace bb = ipem::blackboard;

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
    htn::HtnSearch search(task, state, goals, first, true);
    result = search.run();
    restricted = search.restricted();
  }
  if (result.outcome == ForwardSearchResult::Outcome::kFound || !restricted) return result;
  if (limits.deadline && std::chrono::steady_clock::now() >= *limits.deadline) return result;
  ForwardSearchLimits rest = limits;
  rest.max_expansions = limits.max_expansions - std::min(limits.max_expansions, result.expansions);
  const std::size_t spent = result.expansions;
  htn::HtnSearch search(task, state, goals, rest, false);
  result = search.run();
  result.expansions += spent;
  return result;
}

}  // namespace ipem::plugins::guides

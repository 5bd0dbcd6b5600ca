// Throughput of the two constraint stores every knowledge source queries:
// OrderGraph (orders between steps) and Codesignation (variable bindings),
// on plans of 100, 1,000 and 5,000 steps.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "blackboard/codesignation.h"
#include "blackboard/ordering.h"

namespace ipem::blackboard {
namespace {

constexpr int kOrdersPerStep = 2;  // explicit orders per step: a plan's typical density

// Random pairs oriented by a hidden random permutation of the steps, so every
// set of them is acyclic and add_edge never refuses one: the benchmark times
// closure maintenance, not cycle refusals.
std::vector<std::pair<StepId, StepId>> acyclic_pairs(std::size_t steps, std::size_t count,
                                                     unsigned seed) {
  std::mt19937 random(seed);
  std::vector<StepId> rank(steps);
  std::iota(rank.begin(), rank.end(), 0);
  std::shuffle(rank.begin(), rank.end(), random);
  std::vector<std::pair<StepId, StepId>> pairs;
  pairs.reserve(count);
  while (pairs.size() < count) {
    const auto a = static_cast<StepId>(random() % steps);
    const auto b = static_cast<StepId>(random() % steps);
    if (a == b) continue;
    pairs.push_back(rank[a] < rank[b] ? std::make_pair(a, b) : std::make_pair(b, a));
  }
  return pairs;
}

std::vector<std::pair<StepId, StepId>> random_pairs(std::size_t nodes, std::size_t count,
                                                    unsigned seed) {
  std::mt19937 random(seed);
  std::vector<std::pair<StepId, StepId>> pairs(count);
  for (auto& [a, b] : pairs) {
    a = static_cast<StepId>(random() % nodes);
    b = static_cast<StepId>(random() % nodes);
  }
  return pairs;
}

OrderGraph graph_with_nodes(std::size_t steps) {
  OrderGraph graph;
  for (std::size_t i = 0; i < steps; ++i) graph.add_node();
  return graph;
}

void BM_OrderAddEdges(benchmark::State& state) {
  const auto steps = static_cast<std::size_t>(state.range(0));
  OrderGraph graph = graph_with_nodes(steps);
  const auto orders = acyclic_pairs(steps, kOrdersPerStep * steps, 1);
  for (auto _ : state) {
    const std::size_t mark = graph.mark();
    for (const auto& [a, b] : orders) benchmark::DoNotOptimize(graph.add_edge(a, b));
    state.PauseTiming();
    graph.undo_to(mark);
    state.ResumeTiming();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * orders.size()));
}

void BM_OrderQueries(benchmark::State& state) {
  const auto steps = static_cast<std::size_t>(state.range(0));
  OrderGraph graph = graph_with_nodes(steps);
  for (const auto& [a, b] : acyclic_pairs(steps, kOrdersPerStep * steps, 2)) graph.add_edge(a, b);
  const auto queries = random_pairs(steps, 1 << 14, 3);
  for (auto _ : state)
    for (const auto& [a, b] : queries) {
      benchmark::DoNotOptimize(graph.necessarily_before(a, b));
      benchmark::DoNotOptimize(graph.possibly_before(a, b));
    }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * queries.size() * 2));
}

// The baseline the closure replaces: answer "necessarily before" by a
// depth-first search over the explicit edges, as a planner without a
// maintained closure must. Same graph and queries as BM_OrderQueries, so the
// ratio of the two is the closure's payoff at each size.
void BM_OrderQueriesBySearch(benchmark::State& state) {
  const auto steps = static_cast<std::size_t>(state.range(0));
  std::vector<std::vector<StepId>> successors(steps);
  for (const auto& [a, b] : acyclic_pairs(steps, kOrdersPerStep * steps, 2))
    successors[a].push_back(b);
  const auto queries = random_pairs(steps, 1 << 14, 3);
  std::vector<std::uint32_t> seen(steps, 0);
  std::uint32_t epoch = 0;
  std::vector<StepId> stack;
  auto reaches = [&](StepId from, StepId to) {
    ++epoch;
    stack.assign(successors[from].begin(), successors[from].end());
    while (!stack.empty()) {
      const StepId node = stack.back();
      stack.pop_back();
      if (node == to) return true;
      if (seen[node] == epoch) continue;
      seen[node] = epoch;
      stack.insert(stack.end(), successors[node].begin(), successors[node].end());
    }
    return false;
  };
  for (auto _ : state)
    for (const auto& [a, b] : queries) {
      benchmark::DoNotOptimize(reaches(a, b));
      benchmark::DoNotOptimize(a != b && !reaches(b, a));
    }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * queries.size() * 2));
}

void BM_OrderUndo(benchmark::State& state) {
  const auto steps = static_cast<std::size_t>(state.range(0));
  OrderGraph graph = graph_with_nodes(steps);
  const auto orders = acyclic_pairs(steps, kOrdersPerStep * steps, 4);
  for (auto _ : state) {
    state.PauseTiming();
    const std::size_t mark = graph.mark();
    for (const auto& [a, b] : orders) graph.add_edge(a, b);
    state.ResumeTiming();
    graph.undo_to(mark);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * orders.size()));
}

// Removal recomputes the rows that may lose bits; each removal is undone
// (untimed) so every iteration sees the same dense plan.
void BM_OrderRemoveEdge(benchmark::State& state) {
  const auto steps = static_cast<std::size_t>(state.range(0));
  OrderGraph graph = graph_with_nodes(steps);
  for (const auto& [a, b] : acyclic_pairs(steps, kOrdersPerStep * steps, 5)) graph.add_edge(a, b);
  const auto edges = graph.edges();
  std::size_t next = 0;
  for (auto _ : state) {
    const std::size_t mark = graph.mark();
    const auto& [a, b] = edges[next++ % edges.size()];
    benchmark::DoNotOptimize(graph.remove_edge(a, b));
    state.PauseTiming();
    graph.undo_to(mark);
    state.ResumeTiming();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}

// ---------------------------------------------------------------------------
// Codesignation: 50 objects of five types (one an `either` of two others'
// parents), 3 variables per step of mixed types.

struct BindingWorld {
  Domain domain;
  Problem problem;
  std::vector<TypeSpec> specs;

  BindingWorld() {
    auto add_type = [&](const std::string& name, std::vector<TypeId> parents) {
      domain.types.push_back({domain.symbols.intern(name), std::move(parents)});
      return static_cast<TypeId>(domain.types.size() - 1);
    };
    add_type("object", {});
    const TypeId place = add_type("place", {0});
    const TypeId vehicle = add_type("vehicle", {0});
    const TypeId truck = add_type("truck", {vehicle});
    const TypeId plane = add_type("plane", {vehicle});
    const TypeId package = add_type("package", {0});
    const TypeId depot = add_type("depot", {place, package});
    domain.compute_subtype_closure();
    const std::vector<TypeId> object_types{place, truck, plane, package, depot};
    for (int i = 0; i < 50; ++i)
      problem.objects.push_back({domain.symbols.intern(std::string("o") + std::to_string(i)),
                                 {object_types[static_cast<std::size_t>(i) % 5]},
                                 {}});
    specs = {TypeSpec{{0}},
             TypeSpec{{place}},
             TypeSpec{{vehicle}},
             TypeSpec{{truck}},
             TypeSpec{{truck, plane}},
             TypeSpec{{package}},
             TypeSpec{{place, package}}};
  }

  Codesignation store_for(std::size_t steps) const {
    Codesignation store(domain, problem);
    std::mt19937 random(11);
    for (std::size_t i = 0; i < 3 * steps; ++i) store.add_variable(specs[random() % specs.size()]);
    return store;
  }
};

// Variable pairs, and about one in four a variable with an object.
std::vector<std::pair<VarId, VarId>> binding_pairs(const Codesignation& store, std::size_t count,
                                                   unsigned seed) {
  std::mt19937 random(seed);
  const std::size_t objects = store.object_count();
  const std::size_t variables = store.node_count() - objects;
  std::vector<std::pair<VarId, VarId>> pairs(count);
  for (auto& [a, b] : pairs) {
    a = static_cast<VarId>(objects + random() % variables);
    b = random() % 4 == 0 ? static_cast<VarId>(random() % objects)
                          : static_cast<VarId>(objects + random() % variables);
  }
  return pairs;
}

void BM_Codesignate(benchmark::State& state) {
  const auto steps = static_cast<std::size_t>(state.range(0));
  const BindingWorld world;
  Codesignation store = world.store_for(steps);
  const auto pairs = binding_pairs(store, steps, 21);
  std::size_t accepted = 0;
  for (auto _ : state) {
    const std::size_t mark = store.mark();
    for (const auto& [a, b] : pairs) benchmark::DoNotOptimize(store.codesignate(a, b));
    state.PauseTiming();
    accepted += store.mark() - mark;
    store.undo_to(mark);
    state.ResumeTiming();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * pairs.size()));
  // The share of posts that were consistent (the others are refusals).
  state.counters["accepted"] =
      static_cast<double>(accepted) / static_cast<double>(state.iterations() * pairs.size());
}

void BM_CodesignationQueries(benchmark::State& state) {
  const auto steps = static_cast<std::size_t>(state.range(0));
  const BindingWorld world;
  Codesignation store = world.store_for(steps);
  for (const auto& [a, b] : binding_pairs(store, steps, 22)) store.codesignate(a, b);
  for (const auto& [a, b] : binding_pairs(store, steps / 4, 23)) store.separate(a, b);
  const auto queries = binding_pairs(store, 1 << 14, 24);
  for (auto _ : state)
    for (const auto& [a, b] : queries) {
      benchmark::DoNotOptimize(store.necessarily_codesignate(a, b));
      benchmark::DoNotOptimize(store.possibly_codesignate(a, b));
    }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * queries.size() * 2));
}

void BM_CodesignationUndo(benchmark::State& state) {
  const auto steps = static_cast<std::size_t>(state.range(0));
  const BindingWorld world;
  Codesignation store = world.store_for(steps);
  const auto pairs = binding_pairs(store, steps, 25);
  std::size_t posted = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const std::size_t mark = store.mark();
    for (const auto& [a, b] : pairs) store.codesignate(a, b);
    posted += store.mark() - mark;
    state.ResumeTiming();
    store.undo_to(mark);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(posted));
}

void plan_sizes(benchmark::internal::Benchmark* benchmark) {
  benchmark->Arg(100)->Arg(1000)->Arg(5000)->Unit(benchmark::kMicrosecond);
}
BENCHMARK(BM_OrderAddEdges)->Apply(plan_sizes);
BENCHMARK(BM_OrderQueries)->Apply(plan_sizes);
BENCHMARK(BM_OrderQueriesBySearch)->Apply(plan_sizes);
BENCHMARK(BM_OrderUndo)->Apply(plan_sizes);
BENCHMARK(BM_OrderRemoveEdge)->Apply(plan_sizes);
BENCHMARK(BM_Codesignate)->Apply(plan_sizes);
BENCHMARK(BM_CodesignationQueries)->Apply(plan_sizes);
BENCHMARK(BM_CodesignationUndo)->Apply(plan_sizes);

}  // namespace
}  // namespace ipem::blackboard

BENCHMARK_MAIN();

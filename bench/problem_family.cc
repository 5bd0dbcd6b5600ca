#include "bench/problem_family.h"

#include <algorithm>
#include <array>
#include <stdexcept>

#include "bench/blocks_problems.h"
#include "bench/depot_problems.h"
#include "bench/logistics_problems.h"

namespace ipem::bench {

namespace bb = blackboard;

std::span<const ProblemFamily* const> all_families() {
  static const std::array<const ProblemFamily*, 4> families{&arm_family(), &places_family(),
                                                            &logistics_family(), &depot_family()};
  return families;
}

const ProblemFamily* find_family(std::string_view name) {
  for (const ProblemFamily* family : all_families())
    if (family->name() == name) return family;
  return nullptr;
}

std::string family_names() {
  std::string names;
  for (const ProblemFamily* family : all_families())
    names += (names.empty() ? "" : ", ") + std::string(family->name());
  return names;
}

bb::PredicateId predicate_named(const bb::PlanningTask& task, std::string_view name) {
  const auto& predicates = task.domain.predicates;
  for (std::uint32_t i = 0; i < predicates.size(); ++i)
    if (task.domain.symbols.name(predicates[i].name) == name) return i;
  throw std::invalid_argument("the domain has no predicate '" + std::string(name) + "'");
}

std::string object_name(const bb::PlanningTask& task, bb::ObjectId object) {
  return task.domain.symbols.name(task.problem.objects[object].name);
}

bool is_a(const bb::PlanningTask& task, bb::ObjectId object, std::string_view type) {
  const bb::Domain& domain = task.domain;
  for (bb::TypeId id = 0; id < domain.types.size(); ++id)
    if (domain.symbols.name(domain.types[id].name) == type)
      for (bb::TypeId declared : task.problem.objects[object].types)
        if (domain.is_subtype(declared, id)) return true;
  return false;
}

std::vector<const bb::GroundAtom*> atoms_of(const WorldState& state, bb::PredicateId predicate) {
  std::vector<const bb::GroundAtom*> atoms;
  // The state is ordered by predicate first: one contiguous run.
  for (auto it = state.lower_bound(bb::GroundAtom{predicate, {}});
       it != state.end() && it->predicate == predicate; ++it)
    atoms.push_back(&*it);
  return atoms;
}

std::vector<Tower> random_towers(int items, int most, int bases, std::mt19937& random) {
  std::vector<int> order(items);
  for (int i = 0; i < items; ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), random);
  const int count = std::uniform_int_distribution<int>(1, std::min(items, most))(random);
  // count-1 distinct cut points in 1..items-1 split the order into towers.
  std::vector<int> cuts(items - 1);
  for (int i = 0; i < items - 1; ++i) cuts[i] = i + 1;
  std::shuffle(cuts.begin(), cuts.end(), random);
  cuts.resize(count - 1);
  cuts.push_back(0);
  cuts.push_back(items);
  std::sort(cuts.begin(), cuts.end());
  std::vector<int> base_order(bases);
  for (int i = 0; i < bases; ++i) base_order[i] = i;
  std::shuffle(base_order.begin(), base_order.end(), random);
  std::vector<Tower> towers;
  for (int t = 0; t < count; ++t)
    towers.push_back({base_order[t % bases],
                      std::vector<int>(order.begin() + cuts[t], order.begin() + cuts[t + 1])});
  return towers;
}

}  // namespace ipem::bench

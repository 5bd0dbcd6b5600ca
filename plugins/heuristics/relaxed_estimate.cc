// The queries of RelaxedCosts: ground lookups and the lifted estimate of a
// plan literal, which runs for every open condition of every partial plan
// the search rates, so it works on the stack and stops at the first match.

#include <algorithm>

#include <boost/container/small_vector.hpp>

#include "plugins/heuristics/relaxed_costs.h"

namespace ipem::plugins::heuristics {
namespace {

namespace bb = ipem::blackboard;

constexpr bb::ObjectId kUnbound = std::numeric_limits<bb::ObjectId>::max();
constexpr std::size_t kInlineArity = 8;

// What the bindings say about one argument position of a literal.
struct Position {
  bb::VarId node = 0;
  bb::VarId root = 0;
  bb::ObjectId bound = kUnbound;  // the object, when the class has one
  std::uint32_t same_as = 0;      // the first position in the same class
};

using Positions = boost::container::small_vector<Position, kInlineArity>;
// Room for every pair of positions of an inline-sized literal.
constexpr std::size_t kInlinePairs = kInlineArity * (kInlineArity - 1) / 2;
using SeparatedPairs =
    boost::container::small_vector<std::pair<std::uint32_t, std::uint32_t>, kInlinePairs>;

// Whether the atom's objects are a grounding the literal may still take.
bool admits(const bb::Codesignation& bindings, const Positions& positions,
            const SeparatedPairs& separated, std::span<const bb::ObjectId> objects) {
  // Integer tests first; the domain test walks the class.
  for (std::uint32_t i = 0; i < positions.size(); ++i) {
    const Position& position = positions[i];
    if (position.same_as != i) {
      if (objects[i] != objects[position.same_as]) return false;
    } else if (position.bound != kUnbound && objects[i] != position.bound) {
      return false;
    }
  }
  for (const auto& [i, j] : separated)
    if (objects[i] == objects[j]) return false;
  for (std::uint32_t i = 0; i < positions.size(); ++i) {
    const Position& position = positions[i];
    if (position.same_as == i && position.bound == kUnbound &&
        !bindings.can_denote(position.node, objects[i]))
      return false;
  }
  return true;
}

}  // namespace

std::span<const std::uint32_t> RelaxedCosts::PredicateTable::with_object(
    std::uint32_t position, bb::ObjectId object, std::size_t object_count) const {
  if (object >= object_count) return {};
  const std::uint32_t* begin = posting_begin.data() + position * (object_count + 1);
  const std::uint32_t* base = postings.data() + position * size();
  return {base + begin[object], base + begin[object + 1]};
}

std::optional<std::uint32_t> RelaxedCosts::find(const PredicateTable& table,
                                                std::span<const bb::ObjectId> objects) {
  if (objects.size() != table.arity) return std::nullopt;
  const auto it = std::ranges::lower_bound(
      table.lexicographic, objects,
      [](std::span<const bb::ObjectId> a, std::span<const bb::ObjectId> b) {
        return std::ranges::lexicographical_compare(a, b);
      },
      [&](std::uint32_t k) { return table.atom(k); });
  if (it == table.lexicographic.end() || !std::ranges::equal(table.atom(*it), objects))
    return std::nullopt;
  return *it;
}

double RelaxedCosts::cost(const bb::GroundAtom& atom) const {
  if (atom.predicate >= predicates_.size()) return kInfiniteCost;
  const PredicateTable& table = predicates_[atom.predicate];
  const std::optional<std::uint32_t> k = find(table, atom.args);
  return k ? table.costs[*k] : kInfiniteCost;
}

double RelaxedCosts::negated_cost(const bb::GroundAtom& atom) const {
  if (atom.predicate >= predicates_.size()) return 0.0;
  const PredicateTable& table = predicates_[atom.predicate];
  const std::optional<std::uint32_t> k = find(table, atom.args);
  return k && table.costs[*k] == 0.0 ? table.delete_costs[*k] : 0.0;
}

double RelaxedCosts::schema_cost(bb::ActionId action) const {
  return action < schema_costs_.size() ? schema_costs_[action] : kInfiniteCost;
}

std::optional<ReachedAtom> RelaxedCosts::reached_atom(const bb::GroundAtom& atom) const {
  if (atom.predicate >= predicates_.size()) return std::nullopt;
  const std::optional<std::uint32_t> k = find(predicates_[atom.predicate], atom.args);
  if (!k) return std::nullopt;
  return first_reached_[atom.predicate] + *k;
}

double RelaxedCosts::cost(ReachedAtom atom) const {
  const auto next = std::ranges::upper_bound(first_reached_, atom);
  const auto predicate = static_cast<std::size_t>(next - first_reached_.begin() - 1);
  return predicates_[predicate].costs[atom - first_reached_[predicate]];
}

bb::GroundAtom RelaxedCosts::ground(ReachedAtom atom) const {
  const auto next = std::ranges::upper_bound(first_reached_, atom);
  const auto predicate = static_cast<bb::PredicateId>(next - first_reached_.begin() - 1);
  const std::span<const bb::ObjectId> objects =
      predicates_[predicate].atom(atom - first_reached_[predicate]);
  return {predicate, {objects.begin(), objects.end()}};
}

double RelaxedCosts::estimate(const bb::Plan& plan, const bb::PlanLiteral& literal) const {
  const double none = literal.positive ? kInfiniteCost : 0.0;
  if (literal.predicate >= predicates_.size()) return none;
  const PredicateTable& table = predicates_[literal.predicate];
  if (literal.args.size() != table.arity) return none;
  if (literal.positive) {
    const std::optional<std::uint32_t> k = cheapest_in_table(table, plan, literal);
    return k ? table.costs[*k] : kInfiniteCost;
  }
  // Optimistic: a literal not fully bound is taken to have some grounding
  // that is false in init.
  const bb::Codesignation& bindings = plan.bindings();
  boost::container::small_vector<bb::ObjectId, kInlineArity> objects;
  for (bb::VarId arg : literal.args) {
    const std::optional<bb::ObjectId> bound = bindings.value(arg);
    if (!bound) return 0.0;
    objects.push_back(*bound);
  }
  const std::optional<std::uint32_t> k = find(table, {objects.data(), objects.size()});
  return k && table.costs[*k] == 0.0 ? table.delete_costs[*k] : 0.0;
}

std::optional<ReachedAtom> RelaxedCosts::cheapest_atom(const bb::Plan& plan,
                                                       const bb::PlanLiteral& literal) const {
  if (!literal.positive || literal.predicate >= predicates_.size()) return std::nullopt;
  const PredicateTable& table = predicates_[literal.predicate];
  if (literal.args.size() != table.arity) return std::nullopt;
  const std::optional<std::uint32_t> k = cheapest_in_table(table, plan, literal);
  if (!k) return std::nullopt;
  return first_reached_[literal.predicate] + *k;
}

std::optional<std::uint32_t> RelaxedCosts::cheapest_in_table(const PredicateTable& table,
                                                             const bb::Plan& plan,
                                                             const bb::PlanLiteral& literal) const {
  const std::size_t arity = literal.args.size();
  const bb::Codesignation& bindings = plan.bindings();
  Positions positions(arity);
  bool all_bound = true;
  for (std::uint32_t i = 0; i < arity; ++i) {
    Position& position = positions[i];
    position.node = literal.args[i];
    position.root = bindings.find(position.node);
    position.bound = bindings.value(position.node).value_or(kUnbound);
    all_bound = all_bound && position.bound != kUnbound;
    position.same_as = i;
    for (std::uint32_t j = 0; j < i; ++j)
      if (positions[j].root == position.root) {
        position.same_as = j;
        break;
      }
  }

  if (all_bound) {
    boost::container::small_vector<bb::ObjectId, kInlineArity> objects(arity);
    for (std::uint32_t i = 0; i < arity; ++i) objects[i] = positions[i].bound;
    return find(table, {objects.data(), objects.size()});
  }

  // Distinct classes explicitly kept apart need distinct objects (a bound
  // class's constant has already left the other class's domain).
  SeparatedPairs separated;
  for (std::uint32_t i = 0; i < arity; ++i) {
    if (positions[i].same_as != i || positions[i].bound != kUnbound) continue;
    for (std::uint32_t j = i + 1; j < arity; ++j)
      if (positions[j].same_as == j && positions[j].bound == kUnbound &&
          bindings.separated(positions[i].node, positions[j].node))
        separated.emplace_back(i, j);
  }

  // Scan the shortest list of atoms that agree with one bound position, or
  // all of them; both are in ascending cost, so the first admitted wins.
  std::span<const std::uint32_t> candidates;
  bool narrowed = false;
  for (std::uint32_t i = 0; i < arity; ++i) {
    if (positions[i].bound == kUnbound) continue;
    const std::span<const std::uint32_t> list =
        table.with_object(i, positions[i].bound, object_count_);
    if (!narrowed || list.size() < candidates.size()) candidates = list;
    narrowed = true;
  }
  if (narrowed) {
    for (std::uint32_t k : candidates)
      if (admits(bindings, positions, separated, table.atom(k))) return k;
    return std::nullopt;
  }
  for (std::uint32_t k = 0; k < table.size(); ++k)
    if (admits(bindings, positions, separated, table.atom(k))) return k;
  return std::nullopt;
}

}  // namespace ipem::plugins::heuristics

#pragma once
// Third parties for the executive's property test: changes of the world
// behind the plan's back that a person (the paper's mischievous baby)
// could make, one formulation of each project domain. Each picks, with
// `random`, one physically possible change of `world` (the world as it
// would be if nothing else happened), applies it to `world` and returns
// it; nullopt when none is possible.

#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "blackboard/plan.h"
#include "sim/settings.h"

namespace ipem::scheduler::testing {

namespace bb = ipem::blackboard;

inline std::optional<bb::PredicateId> find_predicate(const bb::Domain& domain,
                                                     const std::string& name) {
  for (bb::PredicateId p = 0; p < domain.predicates.size(); ++p)
    if (domain.symbols.name(domain.predicates[p].name) == name) return p;
  return std::nullopt;
}

// One of `changes`, applied to `world`.
inline std::optional<std::vector<sim::GroundLiteral>> apply_one_of(
    std::vector<std::vector<sim::GroundLiteral>> changes, std::set<bb::GroundAtom>& world,
    std::mt19937_64& random) {
  if (changes.empty()) return std::nullopt;
  std::vector<sim::GroundLiteral> chosen =
      changes[std::uniform_int_distribution<std::size_t>(0, changes.size() - 1)(random)];
  for (const sim::GroundLiteral& change : chosen)
    if (!change.positive) world.erase(change.atom);
  for (const sim::GroundLiteral& change : chosen)
    if (change.positive) world.insert(change.atom);
  return chosen;
}

// Indexed places (on/clear): a clear block from where it stands onto
// another clear place.
inline std::optional<std::vector<sim::GroundLiteral>> baby_move(const bb::PlanningTask& task,
                                                                std::set<bb::GroundAtom>& world,
                                                                std::mt19937_64& random) {
  const bb::Domain& domain = task.domain;
  const auto on = find_predicate(domain, "on");
  const auto clear = find_predicate(domain, "clear");
  if (!on || !clear) return std::nullopt;
  std::vector<std::vector<sim::GroundLiteral>> moves;
  for (const bb::GroundAtom& standing : world) {
    if (standing.predicate != *on) continue;
    const bb::ObjectId block = standing.args[0], from = standing.args[1];
    if (!world.contains(bb::GroundAtom{*clear, {block}})) continue;
    for (const bb::GroundAtom& free : world) {
      if (free.predicate != *clear) continue;
      const bb::ObjectId to = free.args[0];
      if (to == block || to == from) continue;
      if (!domain.fits(task.problem.objects[to].types, domain.predicates[*on].parameters[1].type))
        continue;
      moves.push_back({{bb::GroundAtom{*on, {block, from}}, false},
                       {bb::GroundAtom{*clear, {to}}, false},
                       {bb::GroundAtom{*on, {block, to}}, true},
                       {bb::GroundAtom{*clear, {from}}, true}});
    }
  }
  return apply_one_of(std::move(moves), world, random);
}

// One arm (on/on-table/clear/arm-empty), while the arm holds nothing: a
// clear block on a block put on the table, or a clear block on the table
// put on another clear block.
inline std::optional<std::vector<sim::GroundLiteral>> arm_baby_move(const bb::PlanningTask& task,
                                                                    std::set<bb::GroundAtom>& world,
                                                                    std::mt19937_64& random) {
  const bb::Domain& domain = task.domain;
  const auto on = find_predicate(domain, "on"), on_table = find_predicate(domain, "on-table");
  const auto clear = find_predicate(domain, "clear"), empty = find_predicate(domain, "arm-empty");
  if (!on || !on_table || !clear || !empty || !world.contains(bb::GroundAtom{*empty, {}}))
    return std::nullopt;
  std::vector<std::vector<sim::GroundLiteral>> moves;
  for (const bb::GroundAtom& fact : world) {
    if (fact.predicate == *on && world.contains(bb::GroundAtom{*clear, {fact.args[0]}}))
      moves.push_back({{fact, false},
                       {bb::GroundAtom{*on_table, {fact.args[0]}}, true},
                       {bb::GroundAtom{*clear, {fact.args[1]}}, true}});
    if (fact.predicate != *on_table || !world.contains(bb::GroundAtom{*clear, {fact.args[0]}}))
      continue;
    for (const bb::GroundAtom& top : world)
      if (top.predicate == *clear && top.args[0] != fact.args[0])
        moves.push_back({{fact, false},
                         {top, false},
                         {bb::GroundAtom{*on, {fact.args[0], top.args[0]}}, true}});
  }
  return apply_one_of(std::move(moves), world, random);
}

// Logistics (at ?thing ?location): a package lying at a location carried
// to another location of a type it may be at.
inline std::optional<std::vector<sim::GroundLiteral>> package_carried(
    const bb::PlanningTask& task, std::set<bb::GroundAtom>& world, std::mt19937_64& random) {
  const bb::Domain& domain = task.domain;
  const auto at = find_predicate(domain, "at");
  if (!at) return std::nullopt;
  const bb::TypeSpec& location_type = domain.predicates[*at].parameters[1].type;
  std::vector<bb::TypeId> package_type;
  for (bb::TypeId t = 0; t < domain.types.size(); ++t)
    if (domain.symbols.name(domain.types[t].name) == "package") package_type.push_back(t);
  if (package_type.empty()) return std::nullopt;
  std::vector<std::vector<sim::GroundLiteral>> moves;
  for (const bb::GroundAtom& fact : world) {
    if (fact.predicate != *at) continue;
    const bb::ObjectId thing = fact.args[0];
    if (!domain.fits(task.problem.objects[thing].types, bb::TypeSpec{package_type})) continue;
    for (bb::ObjectId to = 0; to < task.problem.objects.size(); ++to)
      if (to != fact.args[1] && domain.fits(task.problem.objects[to].types, location_type))
        moves.push_back({{fact, false}, {bb::GroundAtom{*at, {thing, to}}, true}});
  }
  return apply_one_of(std::move(moves), world, random);
}

}  // namespace ipem::scheduler::testing

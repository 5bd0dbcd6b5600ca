#include "bench/depot_problems.h"

#include <algorithm>
#include <map>
#include <sstream>
#include <vector>

namespace ipem::bench {
namespace {

namespace bb = blackboard;

std::string generate(int crates, int seed) {
  std::mt19937 random(static_cast<std::uint32_t>(seed * 7919 + crates * 37 + 2));
  const int depots = 1 + crates / 10;
  std::vector<std::string> places;
  for (int d = 1; d <= depots; ++d) places.push_back("depot" + std::to_string(d));
  for (int d = 1; d <= depots; ++d) places.push_back("shop" + std::to_string(d));
  constexpr int kPalletsPerPlace = 2;
  const int pallets = static_cast<int>(places.size()) * kPalletsPerPlace;
  const auto pallet = [&](int i) {
    return places[i / kPalletsPerPlace] + "-pallet" + std::to_string(i % kPalletsPerPlace + 1);
  };
  const auto crate = [](int i) { return "crate" + std::to_string(i + 1); };
  const int trucks = 2 + crates / 20;

  std::ostringstream out;
  out << "(define (problem depot-" << crates << "-" << seed << ") (:domain depot)\n (:objects";
  for (int d = 1; d <= depots; ++d) out << " depot" << d;
  out << " - depot\n  ";
  for (int d = 1; d <= depots; ++d) out << " shop" << d;
  out << " - distributor\n  ";
  for (int p = 0; p < pallets; ++p) out << " " << pallet(p);
  out << " - pallet\n  ";
  for (const std::string& place : places) out << " " << place << "-hoist";
  out << " - hoist\n  ";
  for (int t = 1; t <= trucks; ++t) out << " truck" << t;
  out << " - truck\n  ";
  for (int c = 0; c < crates; ++c) out << " " << crate(c);
  out << " - crate)\n (:init";
  for (int p = 0; p < pallets; ++p)
    out << " (at " << pallet(p) << " " << places[p / kPalletsPerPlace] << ")";
  for (const std::string& place : places)
    out << " (at " << place << "-hoist " << place << ") (available " << place << "-hoist)";
  for (int t = 1; t <= trucks; ++t) out << " (at truck" << t << " " << pick(places, random) << ")";
  const std::vector<Tower> init = random_towers(crates, pallets, pallets, random);
  std::vector<bool> used(pallets, false);
  for (const Tower& tower : init) {
    used[tower.base] = true;
    const std::string& place = places[tower.base / kPalletsPerPlace];
    std::string below = pallet(tower.base);
    for (int c : tower.items) {
      out << " (at " << crate(c) << " " << place << ") (on " << crate(c) << " " << below << ")";
      below = crate(c);
    }
    out << " (clear " << below << ")";
  }
  for (int p = 0; p < pallets; ++p)
    if (!used[p]) out << " (clear " << pallet(p) << ")";
  // The goal: about two crates in three, in random stacks of their own.
  std::vector<int> chosen(crates);
  for (int c = 0; c < crates; ++c) chosen[c] = c;
  std::shuffle(chosen.begin(), chosen.end(), random);
  chosen.resize(std::max(1, (2 * crates + 2) / 3));
  const std::vector<Tower> goal =
      random_towers(static_cast<int>(chosen.size()), pallets, pallets, random);
  out << ")\n (:goal (and";
  for (const Tower& tower : goal) {
    std::string below = pallet(tower.base);
    for (int c : tower.items) {
      out << " (on " << crate(chosen[c]) << " " << below << ")";
      below = crate(chosen[c]);
    }
  }
  out << ")))\n";
  return out.str();
}

class DepotFamily final : public ProblemFamily {
 public:
  std::string_view name() const override { return "depot"; }
  std::string_view domain_file() const override { return "examples/domains/depot/domain.pddl"; }
  std::string_view size_unit() const override { return "crates"; }
  int min_size() const override { return 1; }
  std::vector<int> default_effectors() const override { return {2, 4}; }
  std::string generate_problem(int size, int seed) const override { return generate(size, seed); }

  std::optional<WorldEvent> third_party_move(const bb::PlanningTask& task, const WorldState& state,
                                             const std::set<bb::ObjectId>& busy,
                                             std::mt19937& random) const override {
    const bb::PredicateId at = predicate_named(task, "at");
    const bb::PredicateId on = predicate_named(task, "on");
    const bb::PredicateId clear = predicate_named(task, "clear");
    std::map<bb::ObjectId, bb::ObjectId> place_of;  // surfaces standing somewhere
    for (const bb::GroundAtom* atom : atoms_of(state, at))
      if (is_a(task, atom->args[0], "surface")) place_of[atom->args[0]] = atom->args[1];
    std::vector<bb::ObjectId> clear_surfaces;  // in a stack or an empty pallet
    for (const bb::GroundAtom* atom : atoms_of(state, clear))
      if (place_of.contains(atom->args[0]) && !busy.contains(atom->args[0]))
        clear_surfaces.push_back(atom->args[0]);
    std::vector<std::pair<bb::ObjectId, bb::ObjectId>> movable;  // (crate, below)
    for (const bb::GroundAtom* atom : atoms_of(state, on))
      if (std::binary_search(clear_surfaces.begin(), clear_surfaces.end(), atom->args[0]) &&
          !busy.contains(atom->args[1]))
        movable.emplace_back(atom->args[0], atom->args[1]);
    std::shuffle(movable.begin(), movable.end(), random);
    for (const auto& [crate, below] : movable) {
      std::vector<bb::ObjectId> targets;
      for (bb::ObjectId surface : clear_surfaces)
        if (surface != crate && surface != below) targets.push_back(surface);
      if (targets.empty()) continue;
      const bb::ObjectId target = pick(targets, random);
      WorldEvent event;
      event.removed = {{on, {crate, below}}, {at, {crate, place_of[crate]}}, {clear, {target}}};
      event.added = {{clear, {below}}, {on, {crate, target}}, {at, {crate, place_of[target]}}};
      event.text = "move " + object_name(task, crate) + " from " + object_name(task, below) +
                   " to " + object_name(task, target) + " at " +
                   object_name(task, place_of[target]);
      return event;
    }
    return std::nullopt;
  }
};

}  // namespace

const ProblemFamily& depot_family() {
  static const DepotFamily family;
  return family;
}

}  // namespace ipem::bench

#include "bench/blocks_problems.h"

#include <algorithm>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

namespace ipem::bench {
namespace {

namespace bb = blackboard;

std::string block_name(int block) { return "b" + std::to_string(block + 1); }
std::string place_name(int place) { return "t" + std::to_string(place + 1); }

// A few table places, growing slowly with the problem: 3 for 5 blocks, 8 for
// 50. One more place than towers, so that some place is always free.
int places_for(int blocks) { return 3 + blocks / 10; }

std::string places_problem(int blocks, int seed, std::mt19937& random) {
  const int places = places_for(blocks);
  const std::vector<Tower> init = random_towers(blocks, places - 1, places, random);
  const std::vector<Tower> goal = random_towers(blocks, places - 1, places, random);
  std::ostringstream out;
  out << "(define (problem blocks-" << blocks << "-" << seed << ") (:domain blocks)\n (:objects";
  for (int b = 0; b < blocks; ++b) out << " " << block_name(b);
  out << " - block";
  for (int p = 0; p < places; ++p) out << " " << place_name(p);
  out << " - location)\n (:init";
  std::vector<bool> place_used(places, false);
  for (const Tower& tower : init) {
    place_used[tower.base] = true;
    std::string below = place_name(tower.base);
    for (int b : tower.items) {
      out << " (on " << block_name(b) << " " << below << ")";
      below = block_name(b);
    }
    out << " (clear " << below << ")";
  }
  for (int p = 0; p < places; ++p)
    if (!place_used[p]) out << " (clear " << place_name(p) << ")";
  out << ")\n (:goal (and";
  for (const Tower& tower : goal) {
    std::string below = place_name(tower.base);
    for (int b : tower.items) {
      out << " (on " << block_name(b) << " " << below << ")";
      below = block_name(b);
    }
  }
  out << ")))\n";
  return out.str();
}

// Towers three blocks high on average; the table holds any number. As in
// the competitions' problems, the goal says nothing of the table.
std::string arm_problem(int blocks, int seed, std::mt19937& random) {
  const int most = std::max(1, blocks / 3);
  const std::vector<Tower> init = random_towers(blocks, most, 1, random);
  const std::vector<Tower> goal = random_towers(blocks, most, 1, random);
  std::ostringstream out;
  out << "(define (problem blocks-arm-" << blocks << "-" << seed
      << ") (:domain blocks-arm)\n (:objects";
  for (int b = 0; b < blocks; ++b) out << " " << block_name(b);
  out << " - block)\n (:init (arm-empty)";
  for (const Tower& tower : init) {
    out << " (on-table " << block_name(tower.items.front()) << ")";
    for (std::size_t i = 1; i < tower.items.size(); ++i)
      out << " (on " << block_name(tower.items[i]) << " " << block_name(tower.items[i - 1]) << ")";
    out << " (clear " << block_name(tower.items.back()) << ")";
  }
  out << ")\n (:goal (and";
  for (const Tower& tower : goal)
    for (std::size_t i = 1; i < tower.items.size(); ++i)
      out << " (on " << block_name(tower.items[i]) << " " << block_name(tower.items[i - 1]) << ")";
  out << ")))\n";
  return out.str();
}

// The baby's choice, for both domains: a clear block with what it stands
// on (kTable: the arm's table), moved onto a clear block, a free place or
// the table. `on_table` is set for the arm domain only.
std::optional<WorldEvent> baby_move(const bb::PlanningTask& task, const WorldState& state,
                                    const std::set<bb::ObjectId>& busy,
                                    std::optional<bb::PredicateId> on_table, std::mt19937& random) {
  const bb::PredicateId on = predicate_named(task, "on");
  const bb::PredicateId clear = predicate_named(task, "clear");
  std::set<bb::ObjectId> clear_things;
  for (const bb::GroundAtom* atom : atoms_of(state, clear)) clear_things.insert(atom->args[0]);
  constexpr bb::ObjectId kTable = static_cast<bb::ObjectId>(-1);
  const auto free = [&](bb::ObjectId object) { return object == kTable || !busy.contains(object); };

  std::vector<std::pair<bb::ObjectId, bb::ObjectId>> movable;  // (block, below)
  for (const bb::GroundAtom* atom : atoms_of(state, on))
    if (clear_things.contains(atom->args[0])) movable.emplace_back(atom->args[0], atom->args[1]);
  if (on_table)
    for (const bb::GroundAtom* atom : atoms_of(state, *on_table))
      if (clear_things.contains(atom->args[0])) movable.emplace_back(atom->args[0], kTable);
  std::sort(movable.begin(), movable.end());
  std::shuffle(movable.begin(), movable.end(), random);
  for (const auto& [block, below] : movable) {
    if (!free(block) || !free(below)) continue;
    std::vector<bb::ObjectId> targets;
    for (bb::ObjectId place : clear_things)
      if (place != block && place != below && free(place)) targets.push_back(place);
    if (on_table && below != kTable) targets.push_back(kTable);
    if (targets.empty()) continue;
    const bb::ObjectId target = pick(targets, random);
    WorldEvent event;
    if (below == kTable) {
      event.removed.push_back({*on_table, {block}});
    } else {
      event.removed.push_back({on, {block, below}});
      event.added.push_back({clear, {below}});
    }
    if (target == kTable) {
      event.added.push_back({*on_table, {block}});
    } else {
      event.removed.push_back({clear, {target}});
      event.added.push_back({on, {block, target}});
    }
    const auto name = [&](bb::ObjectId object) {
      return object == kTable ? std::string("the table") : object_name(task, object);
    };
    event.text = "move " + name(block) + " from " + name(below) + " to " + name(target);
    return event;
  }
  return std::nullopt;
}

class PlacesFamily final : public ProblemFamily {
 public:
  std::string_view name() const override { return "places"; }
  std::string_view domain_file() const override { return "examples/domains/blocks/domain.pddl"; }
  std::string_view size_unit() const override { return "blocks"; }
  int min_size() const override { return 2; }
  std::vector<int> default_effectors() const override { return {1}; }
  std::string generate_problem(int size, int seed) const override {
    std::mt19937 random(static_cast<std::uint32_t>(seed * 7919 + size));
    return places_problem(size, seed, random);
  }
  std::optional<WorldEvent> third_party_move(const bb::PlanningTask& task, const WorldState& state,
                                             const std::set<bb::ObjectId>& busy,
                                             std::mt19937& random) const override {
    return baby_move(task, state, busy, std::nullopt, random);
  }
};

class ArmFamily final : public ProblemFamily {
 public:
  std::string_view name() const override { return "arm"; }
  std::string_view domain_file() const override {
    return "examples/domains/blocks-arm/domain.pddl";
  }
  std::string_view size_unit() const override { return "blocks"; }
  int min_size() const override { return 2; }
  std::vector<int> default_effectors() const override { return {1}; }
  std::string generate_problem(int size, int seed) const override {
    std::mt19937 random(static_cast<std::uint32_t>(seed * 7919 + size));
    return arm_problem(size, seed, random);
  }
  std::optional<WorldEvent> third_party_move(const bb::PlanningTask& task, const WorldState& state,
                                             const std::set<bb::ObjectId>& busy,
                                             std::mt19937& random) const override {
    return baby_move(task, state, busy, predicate_named(task, "on-table"), random);
  }
};

}  // namespace

const ProblemFamily& places_family() {
  static const PlacesFamily family;
  return family;
}

const ProblemFamily& arm_family() {
  static const ArmFamily family;
  return family;
}

}  // namespace ipem::bench

#include "bench/blocks_problems.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace ipem::bench {
namespace {

namespace bb = blackboard;

// A state of the blocks world: towers, bottom first. `place` is the table
// place a tower stands on (the places family only).
struct Tower {
  int place = 0;
  std::vector<int> blocks;
};

// `blocks` blocks in between 1 and `most` random towers, on distinct random
// places among `places`.
std::vector<Tower> random_towers(int blocks, int most, int places, std::mt19937& random) {
  std::vector<int> order(blocks);
  for (int i = 0; i < blocks; ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), random);
  const int count = std::uniform_int_distribution<int>(1, std::min(blocks, most))(random);
  // count-1 distinct cut points in 1..blocks-1 split the order into towers.
  std::vector<int> cuts(blocks - 1);
  for (int i = 0; i < blocks - 1; ++i) cuts[i] = i + 1;
  std::shuffle(cuts.begin(), cuts.end(), random);
  cuts.resize(count - 1);
  cuts.push_back(0);
  cuts.push_back(blocks);
  std::sort(cuts.begin(), cuts.end());
  std::vector<int> place_order(places);
  for (int i = 0; i < places; ++i) place_order[i] = i;
  std::shuffle(place_order.begin(), place_order.end(), random);
  std::vector<Tower> towers;
  for (int t = 0; t < count; ++t)
    towers.push_back({place_order[t % places],
                      std::vector<int>(order.begin() + cuts[t], order.begin() + cuts[t + 1])});
  return towers;
}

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
    place_used[tower.place] = true;
    std::string below = place_name(tower.place);
    for (int b : tower.blocks) {
      out << " (on " << block_name(b) << " " << below << ")";
      below = block_name(b);
    }
    out << " (clear " << below << ")";
  }
  for (int p = 0; p < places; ++p)
    if (!place_used[p]) out << " (clear " << place_name(p) << ")";
  out << ")\n (:goal (and";
  for (const Tower& tower : goal) {
    std::string below = place_name(tower.place);
    for (int b : tower.blocks) {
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
    out << " (on-table " << block_name(tower.blocks.front()) << ")";
    for (std::size_t i = 1; i < tower.blocks.size(); ++i)
      out << " (on " << block_name(tower.blocks[i]) << " " << block_name(tower.blocks[i - 1])
          << ")";
    out << " (clear " << block_name(tower.blocks.back()) << ")";
  }
  out << ")\n (:goal (and";
  for (const Tower& tower : goal)
    for (std::size_t i = 1; i < tower.blocks.size(); ++i)
      out << " (on " << block_name(tower.blocks[i]) << " " << block_name(tower.blocks[i - 1])
          << ")";
  out << ")))\n";
  return out.str();
}

bb::PredicateId predicate_named(const bb::PlanningTask& task, std::string_view name) {
  const auto& predicates = task.domain.predicates;
  for (std::uint32_t i = 0; i < predicates.size(); ++i)
    if (task.domain.symbols.name(predicates[i].name) == name) return i;
  throw std::invalid_argument("the domain has no predicate '" + std::string(name) + "'");
}

// The facts of the CWD, each kind sorted, so that the CWD's order never
// chooses.
struct BlocksState {
  std::vector<bb::ObjectId> clear, on_table;
  std::vector<std::pair<bb::ObjectId, bb::ObjectId>> on;  // (block, below)
};

BlocksState read_state(const bb::Plan& plan, bb::PredicateId on, bb::PredicateId clear,
                       std::optional<bb::PredicateId> on_table) {
  BlocksState state;
  for (bb::CwdFactId fact = 0; fact < plan.cwd_slot_count(); ++fact) {
    if (!plan.cwd_fact_alive(fact)) continue;
    const bb::GroundAtom& atom = plan.cwd_fact(fact);
    if (atom.predicate == clear) state.clear.push_back(atom.args[0]);
    if (atom.predicate == on) state.on.emplace_back(atom.args[0], atom.args[1]);
    if (on_table && atom.predicate == *on_table) state.on_table.push_back(atom.args[0]);
  }
  std::sort(state.clear.begin(), state.clear.end());
  std::sort(state.on.begin(), state.on.end());
  std::sort(state.on_table.begin(), state.on_table.end());
  return state;
}

bool contains(const std::vector<bb::ObjectId>& objects, bb::ObjectId object) {
  return std::binary_search(objects.begin(), objects.end(), object);
}

template <typename T>
const T& pick(const std::vector<T>& choices, std::mt19937& random) {
  return choices[std::uniform_int_distribution<std::size_t>(0, choices.size() - 1)(random)];
}

}  // namespace

std::string_view family_name(BlocksFamily family) {
  return family == BlocksFamily::kPlaces ? "places" : "arm";
}

std::optional<BlocksFamily> family_named(std::string_view name) {
  if (name == "places") return BlocksFamily::kPlaces;
  if (name == "arm") return BlocksFamily::kArm;
  return std::nullopt;
}

std::string_view domain_file(BlocksFamily family) {
  return family == BlocksFamily::kPlaces ? "examples/domains/blocks/domain.pddl"
                                         : "examples/domains/blocks-arm/domain.pddl";
}

std::string generate_problem(BlocksFamily family, int blocks, int seed) {
  std::mt19937 random(static_cast<std::uint32_t>(seed * 7919 + blocks));
  return family == BlocksFamily::kPlaces ? places_problem(blocks, seed, random)
                                         : arm_problem(blocks, seed, random);
}

WorldEvent baby_move(BlocksFamily family, const bb::Plan& plan, std::mt19937& random) {
  const bb::PlanningTask& task = plan.task();
  const bb::PredicateId on = predicate_named(task, "on");
  const bb::PredicateId clear = predicate_named(task, "clear");
  std::optional<bb::PredicateId> on_table;
  if (family == BlocksFamily::kArm) on_table = predicate_named(task, "on-table");
  const BlocksState state = read_state(plan, on, clear, on_table);
  const auto name = [&](bb::ObjectId object) {
    return std::string(task.domain.symbols.name(task.problem.objects[object].name));
  };

  // Clear blocks with what they stand on; kNoObject below: the arm's table.
  constexpr bb::ObjectId kTable = static_cast<bb::ObjectId>(-1);
  std::vector<std::pair<bb::ObjectId, bb::ObjectId>> movable;
  for (const auto& [block, below] : state.on)
    if (contains(state.clear, block)) movable.emplace_back(block, below);
  for (bb::ObjectId block : state.on_table)
    if (contains(state.clear, block)) movable.emplace_back(block, kTable);
  std::sort(movable.begin(), movable.end());
  std::shuffle(movable.begin(), movable.end(), random);
  for (const auto& [block, below] : movable) {
    std::vector<bb::ObjectId> targets;
    for (bb::ObjectId place : state.clear)
      if (place != block && place != below) targets.push_back(place);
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
    event.text = "move " + name(block) + " " + (below == kTable ? "table" : name(below)) + " " +
                 (target == kTable ? "table" : name(target));
    return event;
  }
  throw std::runtime_error("no clear block can be moved");
}

}  // namespace ipem::bench

#include "bench/detection_plans.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include "blackboard/ground_literal.h"
#include "pddl/reader.h"
#include "plugins/builtin/builtin_plugins.h"

namespace ipem::bench {
namespace {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Towers of the problem and the moves of the sequence, over object names.
struct World {
  std::size_t blocks = 0;
  std::size_t locations = 0;
  std::vector<std::size_t> support;  // per block: the place it stands on
  std::vector<bool> clear;           // per place (blocks, then locations)
  std::string name(std::size_t place) const {
    return place < blocks ? "b" + std::to_string(place + 1)
                          : "t" + std::to_string(place - blocks + 1);
  }
};

std::string problem_text(const World& world, const std::vector<std::size_t>& goal_blocks,
                         const World& final_world) {
  std::ostringstream out;
  out << "(define (problem detection) (:domain blocks)\n  (:objects";
  for (std::size_t b = 0; b < world.blocks; ++b) out << " " << world.name(b);
  out << " - block";
  for (std::size_t l = 0; l < world.locations; ++l) out << " " << world.name(world.blocks + l);
  out << " - location)\n  (:init";
  for (std::size_t b = 0; b < world.blocks; ++b)
    out << " (on " << world.name(b) << " " << world.name(world.support[b]) << ")";
  for (std::size_t p = 0; p < world.clear.size(); ++p)
    if (world.clear[p]) out << " (clear " << world.name(p) << ")";
  out << ")\n  (:goal (and";
  for (std::size_t b : goal_blocks)
    out << " (on " << final_world.name(b) << " " << final_world.name(final_world.support[b]) << ")";
  out << ")))\n";
  return out.str();
}

}  // namespace

std::unique_ptr<DetectionPlan> make_detection_plan(std::size_t steps, unsigned seed) {
  std::mt19937 random(seed);
  World world;
  world.blocks = std::max<std::size_t>(8, steps / 8);
  world.locations = world.blocks / 3 + 2;
  world.support.assign(world.blocks, 0);
  world.clear.assign(world.blocks + world.locations, true);
  // Random towers on all but the last location.
  std::vector<std::size_t> top(world.locations - 1);
  for (std::size_t l = 0; l < top.size(); ++l) top[l] = world.blocks + l;
  for (std::size_t b = 0; b < world.blocks; ++b) {
    const std::size_t l = random() % top.size();
    world.support[b] = top[l];
    world.clear[top[l]] = false;
    top[l] = b;
  }
  const World initial = world;

  // The sequence: a clear block onto another clear place, at random.
  struct Move {
    std::size_t block, from, to;
  };
  std::vector<Move> moves;
  while (moves.size() < steps) {
    std::vector<std::size_t> clear_blocks, clear_places;
    for (std::size_t p = 0; p < world.clear.size(); ++p)
      if (world.clear[p]) (p < world.blocks ? clear_blocks : clear_places).push_back(p);
    clear_places.insert(clear_places.end(), clear_blocks.begin(), clear_blocks.end());
    const std::size_t b = clear_blocks[random() % clear_blocks.size()];
    std::vector<std::size_t> to;
    for (std::size_t p : clear_places)
      if (p != b && p != world.support[b]) to.push_back(p);
    if (to.empty()) continue;
    const std::size_t destination = to[random() % to.size()];
    moves.push_back({b, world.support[b], destination});
    world.clear[world.support[b]] = true;
    world.clear[destination] = false;
    world.support[b] = destination;
  }
  std::vector<std::size_t> goal_blocks;
  for (std::size_t b = 0; b < world.blocks; b += 4) goal_blocks.push_back(b);

  auto out = std::make_unique<DetectionPlan>();
  const std::string domain_path =
      std::string(IPEM_SOURCE_DIR) + "/examples/domains/blocks/domain.pddl";
  out->task = std::make_unique<bb::PlanningTask>(
      pddl::read_strings(read_text(domain_path), problem_text(initial, goal_blocks, world)));
  const bb::PlanningTask& task = *out->task;
  out->plan = std::make_unique<bb::Plan>(task);
  bb::Plan& plan = *out->plan;
  std::map<std::string, bb::ObjectId> objects;
  for (bb::ObjectId o = 0; o < task.problem.objects.size(); ++o)
    objects[task.domain.symbols.name(task.problem.objects[o].name)] = o;

  // Ranges from each precondition's last achiever; deleters for threats.
  std::map<bb::GroundAtom, std::pair<bb::StepId, std::uint32_t>> achiever;
  for (bb::CwdFactId f = 0; f < plan.cwd_slot_count(); ++f) achiever[plan.cwd_fact(f)] = {0, f};
  std::map<bb::GroundAtom, std::vector<bb::StepId>> deleters;
  std::vector<std::size_t> position(2, 0);  // per step, its place in the sequence
  position[bb::kEndStep] = moves.size() + 1;
  const auto support = [&](bb::StepId step) {
    const std::span<const bb::PlanLiteral> needed = plan.preconditions(step);
    for (std::uint32_t i = 0; i < needed.size(); ++i) {
      const auto found = achiever.find(*bb::ground_literal(plan, needed[i]));
      if (found == achiever.end() ||
          !plan.add_range(found->second.first, found->second.second, step, i))
        throw std::logic_error("the detection plan's sequence is not valid");
    }
  };
  for (const Move& move : moves) {
    const std::vector<bb::VarId> bind = {objects.at(world.name(move.block)),
                                         objects.at(world.name(move.from)),
                                         objects.at(world.name(move.to))};
    const bb::StepId step = *plan.add_primitive_step(0, bind);
    position.push_back(position.size() - 1);
    support(step);
    const std::span<const bb::PlanLiteral> effects = plan.effects(step);
    for (std::uint32_t e = 0; e < effects.size(); ++e) {
      const bb::GroundAtom atom = *bb::ground_literal(plan, effects[e]);
      if (effects[e].positive) {
        achiever[atom] = {step, e};
      } else {
        achiever.erase(atom);
        deleters[atom].push_back(step);
      }
    }
  }
  support(bb::kEndStep);

  // Every threat resolved the way the sequence goes.
  std::vector<std::pair<bb::StepId, bb::StepId>> threat_orders;
  for (bb::RangeId r = 0; r < plan.range_count(); ++r) {
    const bb::Range range = plan.range(r);
    const auto found = deleters.find(*bb::ground_literal(plan, plan.consumed_literal(r)));
    if (found == deleters.end()) continue;
    for (bb::StepId d : found->second) {
      if (d == range.producer || d == range.consumer ||
          plan.necessarily_before(d, range.producer) || plan.necessarily_before(range.consumer, d))
        continue;
      const auto order = position[d] < position[range.producer] ? std::make_pair(d, range.producer)
                                                                : std::make_pair(range.consumer, d);
      if (!plan.add_order(order.first, order.second))
        throw std::logic_error("the detection plan's threat order closes a cycle");
      threat_orders.push_back(order);
    }
  }

  // Some work left: ranges and threat orders taken away again.
  const std::size_t open = std::max<std::size_t>(3, steps / 200);
  for (std::size_t k = 0; k < open; ++k) {
    const bb::RangeId r = static_cast<bb::RangeId>(random() % plan.range_count());
    if (plan.range_alive(r) && plan.range(r).producer != bb::kBeginStep) plan.remove_range(r);
    if (!threat_orders.empty()) {
      const auto [before, after] = threat_orders[random() % threat_orders.size()];
      plan.remove_order(before, after);
    }
  }

  plugins::register_builtin_plugins(out->registry);
  out->sources = ks::make_guarded_knowledge_sources(out->registry);
  for (const ks::GuardedKnowledgeSource& source : out->sources) out->list.push_back(&source);
  for (std::uint32_t k = 0; k < out->sources.size(); ++k) {
    const ks::GuardedKnowledgeSource& source = out->sources[k];
    if (source.info().name != "reduce" && source.info().name != "linearize") continue;
    std::vector<ks::Flaw> flaws;
    source.detect(plan, {0, static_cast<bb::StepId>(plan.step_count())}, flaws);
    for (const ks::Flaw& flaw : flaws) {
      const ks::FixesOutcome fixes = source.fixes(plan, flaw);
      if (fixes.fixes.empty()) continue;
      const std::size_t mark = plan.mark();
      if (source.apply(plan, flaw, fixes.fixes.front()).status != ks::ApplyStatus::kApplied)
        continue;
      plan.undo_to(mark);
      out->changes.push_back({k, flaw, fixes.fixes.front()});
    }
  }
  return out;
}

}  // namespace ipem::bench

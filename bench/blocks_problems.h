#pragma once
// Generated blocks problems and the world's random interference with them,
// for bench/repair_latency (docs/performance.md, "Repair latency").
//
// Two families, one per blocks domain of examples/domains:
//   places  examples/domains/blocks: the paper's Figure 1 world, blocks on
//           indexed table places (3 + N/10 of them); one move action whose
//           ground instances grow with N³, so its problems stay small;
//   arm     examples/domains/blocks-arm: the competitions' formulation, one
//           unbounded table and an arm (pick-up, put-down, stack, unstack);
//           its ground actions grow with N², so 50 blocks are in reach.
// In both the initial state and the goal are independent random towers
// drawn from a seed, so a run can be reproduced exactly.

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "blackboard/plan.h"

namespace ipem::bench {

enum class BlocksFamily : std::uint8_t { kPlaces, kArm };

std::string_view family_name(BlocksFamily family);
std::optional<BlocksFamily> family_named(std::string_view name);
// The domain file, relative to the project's source folder.
std::string_view domain_file(BlocksFamily family);

// The PDDL text of problem `seed` with `blocks` blocks.
std::string generate_problem(BlocksFamily family, int blocks, int seed);

// A change of the world behind the planner's back: what leaves the CWD and
// what enters it, and a line saying what happened.
struct WorldEvent {
  std::vector<blackboard::GroundAtom> removed;
  std::vector<blackboard::GroundAtom> added;
  std::string text;
};

// The paper's mischievous baby: a clear block, chosen at random, is moved
// from where it stands onto another clear block or a free place (the table,
// for the arm family), as if by a move nobody planned. The choice depends on
// `random` and on the CWD's facts, not on their order in the CWD. Throws
// std::runtime_error when no block can be moved.
WorldEvent baby_move(BlocksFamily family, const blackboard::Plan& plan, std::mt19937& random);

}  // namespace ipem::bench

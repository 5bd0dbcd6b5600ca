#pragma once
// The two blocks families of bench/repair_latency (bench/problem_family.h),
// one per blocks domain of examples/domains:
//   places  examples/domains/blocks: the paper's Figure 1 world, blocks on
//           indexed table places (3 + N/10 of them); one move action whose
//           ground instances grow with N³, so its problems stay small;
//   arm     examples/domains/blocks-arm: the competitions' formulation, one
//           unbounded table and an arm (pick-up, put-down, stack, unstack);
//           its ground actions grow with N², so 50 blocks are in reach.
// In both the initial state and the goal are independent random towers
// drawn from the seed. The third party is the paper's mischievous baby: a
// clear block is moved onto another clear block or a free place (the
// table, for arm).

#include "bench/problem_family.h"

namespace ipem::bench {

const ProblemFamily& places_family();
const ProblemFamily& arm_family();

}  // namespace ipem::bench

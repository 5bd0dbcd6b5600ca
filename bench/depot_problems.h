#pragma once
// The depot family of bench/repair_latency (bench/problem_family.h):
// examples/domains/depot, crates in stacks on pallets, hoists at every place
// and trucks between places. A problem of size N has N crates, 1 + N/10
// depots and as many distributors, two pallets and a hoist at each place
// and 2 + N/20 trucks; the crates start in random stacks and the goal puts
// about two crates in three (a random choice) in other random stacks. The
// third party moves a clear crate that no running action handles onto
// another clear surface, at the same place or another.

#include "bench/problem_family.h"

namespace ipem::bench {

const ProblemFamily& depot_family();

}  // namespace ipem::bench

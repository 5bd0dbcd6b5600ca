#pragma once
// The logistics family of bench/repair_latency (bench/problem_family.h):
// examples/domains/logistics, packages carried by trucks inside cities and
// by airplanes between airports. A problem of size N has N packages,
// 2 + N/5 cities (an airport and one or two other locations each), a truck
// in every city and 1 + N/10 airplanes; every package starts at a random
// location and must reach another random one. The third party carries one
// package that no running action handles to another location.

#include "bench/problem_family.h"

namespace ipem::bench {

const ProblemFamily& logistics_family();

}  // namespace ipem::bench

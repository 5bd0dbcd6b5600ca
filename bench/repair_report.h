#pragma once
// The Markdown that bench/repair_latency prints (docs/performance.md,
// "Repair latency"): one row per run as it ends, then one summary row per
// family, strategy, size, effector count and event kind.
//
// Summary columns, over the runs of a row:
//   runs; events: the runs where the event happened (the initial plan got
//   ready and the execution reached the event);
//   initial ready (of the runs); repair ready, scratch ready and fresh
//   starts (of the events; a fresh start is a repair during which the
//   executive started afresh);
//   repair median and p95: latency over the events, a repair that never got
//   ready counting as slower than any (the cell then says "not ready");
//   p95 is the nearest rank, so below 20 events it is the slowest one;
//   scratch median: likewise over the events;
//   scratch / repair: the median of the per-run ratios, over the events
//   where both got ready;
//   steps kept: the median share, over the ready repairs that had any, of
//   the unexecuted steps before the event still in the repaired plan;
//   repair and scratch cycles: medians over the ready ones.

#include <iosfwd>
#include <string>
#include <vector>

#include "bench/repair_phases.h"

namespace ipem::bench {

void print_row_header(std::ostream& out);
void print_row(std::ostream& out, const Run& run);

// `runs` in the order they ran; rows appear in that order too.
void print_summary(std::ostream& out, const std::vector<Run>& runs);

}  // namespace ipem::bench

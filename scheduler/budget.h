#pragma once
// The budgets of the control loop (--time-limit, --step-limit,
// --memory-limit) and the process measurements they are checked against.
// Budgets belong to the loop, never to a knowledge source or a strategy:
// the scheduler checks them between cycles, so a cycle is never cut short
// and the plan is always left in a consistent state.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string_view>

namespace ipem::scheduler {

struct Budget {
  std::optional<std::chrono::duration<double>> time;  // wall-clock time of run()
  std::optional<std::uint64_t> cycles;                // control-loop cycles in all
  std::optional<std::uint64_t> memory_bytes;          // resident set size of the process
};

// The largest resident set size the process has had so far (getrusage).
std::uint64_t peak_resident_bytes();
// The resident set size now (/proc/self/statm); 0 where it cannot be read.
std::uint64_t current_resident_bytes();

}  // namespace ipem::scheduler

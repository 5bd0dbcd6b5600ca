#pragma once
// Portable random draws. The standard distributions are implementation
// defined (libstdc++ and libc++ give different numbers for the same engine),
// so a seed would not name a run across standard libraries. These use only
// std::mt19937_64's raw output, which the standard fixes bit for bit.

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace ipem::sim {

// Uniform in [0, 1) with 53 random bits, the full precision of a double.
inline double uniform_unit(std::mt19937_64& engine) {
  return static_cast<double>(engine() >> 11) * 0x1.0p-53;
}

// Uniform in [0, n) for n > 0, by rejection so no value is favoured.
inline std::uint64_t uniform_index(std::mt19937_64& engine, std::uint64_t n) {
  const std::uint64_t max = std::numeric_limits<std::uint64_t>::max();
  const std::uint64_t limit = max - max % n;  // draws at or above are biased
  std::uint64_t x = engine();
  while (x >= limit) x = engine();
  return x % n;
}

// Exponential with the given rate (> 0): the gap between Poisson events.
// log1p is the one libm call in a draw; libms may differ in its last bit,
// which moves an event time by an ulp but never changes which candidate is
// drawn or how many draws are made.
inline double exponential(std::mt19937_64& engine, double rate) {
  return -std::log1p(-uniform_unit(engine)) / rate;
}

}  // namespace ipem::sim

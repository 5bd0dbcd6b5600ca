#include "plugins/guides/landmark_count.h"

#include <algorithm>
#include <bit>

namespace ipem::plugins::guides::ground {

namespace {

bool test(const std::uint64_t* bits, std::uint32_t i) { return (bits[i >> 6] >> (i & 63)) & 1U; }
void set(std::uint64_t* bits, std::uint32_t i) { bits[i >> 6] |= std::uint64_t{1} << (i & 63); }

}  // namespace

LandmarkCount::LandmarkCount(const GroundTask& task, const LandmarkGraph& graph)
    : task_(task), graph_(graph), words_(std::max<std::size_t>(1, (graph.size() + 63) / 64)) {
  holds_.resize(words_);
  std::vector<std::vector<std::uint32_t>> parents(graph.size());
  for (const auto& [first, then] : graph.greedy_necessary) parents[then].push_back(first);
  for (const auto& [first, then] : graph.reasonable) parents[then].push_back(first);
  parent_begin_.push_back(0);
  for (const std::vector<std::uint32_t>& list : parents) {
    parents_.insert(parents_.end(), list.begin(), list.end());
    parent_begin_.push_back(static_cast<std::uint32_t>(parents_.size()));
  }
}

void LandmarkCount::progress(std::uint32_t id, std::uint32_t parent, const std::uint64_t* state) {
  if (status_.size() < (id + 1) * 2 * words_) status_.resize((id + 1) * 2 * words_, 0);
  std::fill(holds_.begin(), holds_.end(), 0);
  for (std::uint32_t l = 0; l < graph_.size(); ++l)
    if (fact_holds(task_, state, graph_.facts[l])) set(holds_.data(), l);
  std::uint64_t* p = past(id);
  std::uint64_t* f = future(id);
  for (std::size_t w = 0; w < words_; ++w) {
    if (parent == kNone) {
      p[w] = holds_[w];
      f[w] = ~holds_[w];
    } else {
      p[w] = past(parent)[w] | holds_[w];
      f[w] = future(parent)[w] & ~holds_[w];
    }
  }
  const std::size_t tail = graph_.size() - (words_ - 1) * 64;  // bits used in the last word
  if (tail < 64) f[words_ - 1] &= (std::uint64_t{1} << tail) - 1;
  for (std::uint32_t l = 0; l < graph_.size(); ++l)
    if (graph_.goal[l] != 0 && !test(holds_.data(), l)) set(f, l);
  for (const auto& [first, then] : graph_.greedy_necessary)
    if (!test(p, then) && !test(holds_.data(), first)) set(f, first);
  for (const auto& [first, then] : graph_.reasonable)
    if (!test(p, first)) set(f, then);
}

std::uint64_t LandmarkCount::value(std::uint32_t id) const {
  const std::uint64_t* f = future(id);
  std::uint64_t count = 0;
  for (std::size_t w = 0; w < words_; ++w) count += std::popcount(f[w]);
  return count;
}

void LandmarkCount::preferred(std::uint32_t id, std::span<const std::uint32_t> applicable,
                              std::vector<std::uint32_t>& preferred) const {
  // The interesting landmarks (LAMA's): not past, and every landmark
  // ordered before them past; once all are past, the goals not holding.
  const std::uint64_t* p = &status_[id * 2 * words_];
  const std::uint64_t* f = future(id);
  interesting_.assign(words_, 0);
  bool all_past = true;
  for (std::uint32_t l = 0; l < graph_.size(); ++l) {
    if (test(p, l)) continue;
    all_past = false;
    bool leaf = true;
    for (std::uint32_t i = parent_begin_[l]; i < parent_begin_[l + 1] && leaf; ++i)
      leaf = test(p, parents_[i]);
    if (leaf) set(interesting_.data(), l);
  }
  if (all_past)
    for (std::uint32_t l = 0; l < graph_.size(); ++l)
      if (graph_.goal[l] != 0 && test(f, l)) set(interesting_.data(), l);
  for (const std::uint32_t a : applicable)
    for (const std::uint32_t fact : task_.add_facts[a]) {
      const std::uint32_t l = graph_.of_fact[fact];
      if (l != kNone && test(interesting_.data(), l)) {
        preferred.push_back(a);
        break;
      }
    }
}

}  // namespace ipem::plugins::guides::ground

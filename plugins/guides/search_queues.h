#pragma once
// The search's bookkeeping (ground_search.cc): the registry of the states
// it has seen and its open lists. Internal to plugins/common.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace ipem::plugins::guides::ground {

// States as bitsets of `words` words, stored back to back; each distinct
// state once, with the state and action it was first reached by.
class StateRegistry {
 public:
  explicit StateRegistry(std::size_t words) : words_(words), ids_(1024, Hash{this}, Equal{this}) {}
  // The hash set refers back to the registry.
  StateRegistry(const StateRegistry&) = delete;
  StateRegistry& operator=(const StateRegistry&) = delete;

  std::size_t words() const { return words_; }
  const std::uint64_t* state(std::uint32_t id) const { return &pool_[id * words_]; }
  std::uint64_t* scratch() {
    pool_.resize((parent_.size() + 1) * words_);
    return &pool_[parent_.size() * words_];
  }
  // Registers the state in scratch(), reached by `action` from `parent`
  // after `depth` steps; for a state already known, its id and false.
  std::pair<std::uint32_t, bool> insert_scratch(std::uint32_t parent, std::uint32_t action,
                                                std::uint32_t depth) {
    const auto id = static_cast<std::uint32_t>(parent_.size());
    parent_.push_back(parent);
    action_.push_back(action);
    depth_.push_back(depth);
    const auto [it, inserted] = ids_.insert(id);
    if (inserted) return {id, true};
    parent_.pop_back();
    action_.pop_back();
    depth_.pop_back();
    pool_.resize(parent_.size() * words_);
    return {*it, false};
  }
  // A shorter way to a known state.
  void reparent(std::uint32_t id, std::uint32_t parent, std::uint32_t action, std::uint32_t depth) {
    parent_[id] = parent;
    action_[id] = action;
    depth_[id] = depth;
  }
  std::uint32_t parent(std::uint32_t id) const { return parent_[id]; }
  std::uint32_t action(std::uint32_t id) const { return action_[id]; }
  std::uint32_t depth(std::uint32_t id) const { return depth_[id]; }

 private:
  struct Hash {
    const StateRegistry* registry;
    std::size_t operator()(std::uint32_t id) const {
      std::uint64_t h = 0x9e3779b97f4a7c15ULL;
      const std::uint64_t* s = registry->state(id);
      for (std::size_t w = 0; w < registry->words_; ++w) {
        h ^= s[w] + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
        h *= 0xff51afd7ed558ccdULL;
      }
      return static_cast<std::size_t>(h ^ (h >> 33));
    }
  };
  struct Equal {
    const StateRegistry* registry;
    bool operator()(std::uint32_t a, std::uint32_t b) const {
      return std::equal(registry->state(a), registry->state(a) + registry->words_,
                        registry->state(b));
    }
  };

  std::size_t words_;
  std::vector<std::uint64_t> pool_;
  std::vector<std::uint32_t> parent_, action_, depth_;
  std::unordered_set<std::uint32_t, Hash, Equal> ids_;
};

// A FIFO per heuristic value: ties go by insertion order.
class BucketQueue {
 public:
  struct Entry {
    std::uint32_t parent;
    std::uint32_t action;
  };
  bool empty() const { return size_ == 0; }
  void push(std::size_t key, Entry entry) {
    if (key >= buckets_.size()) buckets_.resize(key + 1);
    buckets_[key].push_back(entry);
    min_ = std::min(min_, key);
    ++size_;
  }
  Entry pop() {
    while (buckets_[min_].empty()) ++min_;
    const Entry entry = buckets_[min_].front();
    buckets_[min_].pop_front();
    --size_;
    return entry;
  }

 private:
  std::vector<std::deque<Entry>> buckets_;
  std::size_t min_ = 0;
  std::size_t size_ = 0;
};

// Type-based exploration (Xie, Mueller, Holte & Imai 2014): entries in
// buckets by a type (the parent's heuristic values); pop takes a bucket at
// random, then an entry of it at random. The generator has a fixed seed,
// so the search stays deterministic.
class TypeQueue {
 public:
  using Entry = BucketQueue::Entry;
  bool empty() const { return size_ == 0; }
  void push(std::uint64_t type, Entry entry) {
    const auto [it, inserted] = index_.emplace(type, static_cast<std::uint32_t>(buckets_.size()));
    if (inserted) buckets_.emplace_back();
    if (buckets_[it->second].empty()) live_.push_back(it->second);
    buckets_[it->second].push_back(entry);
    ++size_;
  }
  Entry pop() {
    const std::size_t k = next() % live_.size();
    std::vector<Entry>& bucket = buckets_[live_[k]];
    const std::size_t i = next() % bucket.size();
    const Entry entry = bucket[i];
    bucket[i] = bucket.back();
    bucket.pop_back();
    if (bucket.empty()) {
      live_[k] = live_.back();
      live_.pop_back();
    }
    --size_;
    return entry;
  }

 private:
  std::uint64_t next() {  // xorshift64*
    random_ ^= random_ >> 12;
    random_ ^= random_ << 25;
    random_ ^= random_ >> 27;
    return random_ * 0x2545f4914f6cdd1dULL;
  }
  std::unordered_map<std::uint64_t, std::uint32_t> index_;
  std::vector<std::vector<Entry>> buckets_;
  std::vector<std::uint32_t> live_;  // buckets not empty
  std::size_t size_ = 0;
  std::uint64_t random_ = 0x9e3779b97f4a7c15ULL;
};

}  // namespace ipem::plugins::guides::ground

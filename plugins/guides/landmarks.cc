#include "plugins/guides/landmarks.h"

#include <algorithm>
#include <span>

namespace ipem::plugins::guides::ground {

namespace {

// Mutexes of the start state: two distinct atoms share a mutex group
// (GroundTask::groups_of_atom) that holds in it.
class Mutexes {
 public:
  Mutexes(const GroundTask& task, const std::uint64_t* start)
      : task_(task), valid_(task.mutex_group_count, 1) {
    std::vector<std::uint8_t> seen(task.mutex_group_count, 0);
    for (std::uint32_t atom = 0; atom < task.groups_of_atom.size(); ++atom) {
      if (!holds(start, atom)) continue;
      for (const std::uint32_t g : task.groups_of_atom[atom])
        if (seen[g]++ > 0) valid_[g] = 0;
    }
  }

  bool mutex(std::uint32_t a, std::uint32_t b) const {
    if (a == b || a >= task_.groups_of_atom.size() || b >= task_.groups_of_atom.size())
      return false;
    const std::span<const std::uint32_t> x = task_.groups_of_atom[a];
    const std::span<const std::uint32_t> y = task_.groups_of_atom[b];
    for (auto i = x.begin(), j = y.begin(); i != x.end() && j != y.end();) {
      if (*i < *j) {
        ++i;
      } else if (*j < *i) {
        ++j;
      } else {
        if (valid_[*i] != 0) return true;
        ++i;
        ++j;
      }
    }
    return false;
  }

 private:
  const GroundTask& task_;
  std::vector<std::uint8_t> valid_;
};

class Builder {
 public:
  Builder(const GroundTask& task, const std::uint64_t* start)
      : task_(task),
        start_(start),
        mutexes_(task, start),
        reached_(task.fact_count, 0),
        unmet_(task.action_count()),
        count_(task.fact_count, 0) {
    graph_.of_fact.assign(task.fact_count, kNone);
    for (std::uint32_t f = 0; f < task.fact_count; ++f)
      if (fact_holds(task, start, f)) start_facts_.push_back(f);
  }

  LandmarkGraph build(const Goals& goals) {
    for (const std::uint32_t f : goals.facts) add(f, true);
    for (std::size_t next = 0; next < graph_.size(); ++next) {
      const std::uint32_t fact = graph_.facts[next];
      if (fact_holds(task_, start_, fact)) continue;
      for (const std::uint32_t p : shared_preconditions(fact)) {
        const std::uint32_t before = add(p, false);
        if (before != next) graph_.greedy_necessary.emplace_back(before, next);
      }
    }
    order_reasonably();
    for (std::vector<LandmarkGraph::Ordering>* list :
         {&graph_.greedy_necessary, &graph_.reasonable}) {
      std::sort(list->begin(), list->end());
      list->erase(std::unique(list->begin(), list->end()), list->end());
    }
    while (break_a_cycle()) {
    }
    return std::move(graph_);
  }

 private:
  std::uint32_t add(std::uint32_t fact, bool goal) {
    std::uint32_t& id = graph_.of_fact[fact];
    if (id == kNone) {
      id = static_cast<std::uint32_t>(graph_.size());
      graph_.facts.push_back(fact);
      graph_.goal.push_back(goal ? 1 : 0);
    }
    return id;
  }

  // The facts every possible first achiever of `fact` needs: the actions
  // adding it whose preconditions are reachable without it.
  std::vector<std::uint32_t> shared_preconditions(std::uint32_t fact) {
    explore_without(fact);
    auto possible_first = [&](std::uint32_t a) {
      const std::span<const std::uint32_t> pre = task_.pre_facts[a];
      return std::all_of(pre.begin(), pre.end(), [&](std::uint32_t p) { return reached_[p] != 0; });
    };
    std::uint32_t first = 0;
    ++stamp_;
    for (const std::uint32_t a : task_.achievers[fact]) {
      if (!possible_first(a)) continue;
      ++first;
      for (const std::uint32_t p : task_.pre_facts[a]) {
        if (count_stamp_.size() < task_.fact_count) count_stamp_.assign(task_.fact_count, 0);
        if (count_stamp_[p] != stamp_) {
          count_stamp_[p] = stamp_;
          count_[p] = 0;
        }
        ++count_[p];
      }
    }
    std::vector<std::uint32_t> shared;
    if (first == 0) return shared;  // unreachable: the search finds the dead end
    for (const std::uint32_t a : task_.achievers[fact]) {
      if (!possible_first(a)) continue;
      for (const std::uint32_t p : task_.pre_facts[a])
        if (count_[p] == first && p != fact) shared.push_back(p);
      break;
    }
    std::sort(shared.begin(), shared.end());
    return shared;
  }

  // Marks in reached_ the facts reachable from the start, relaxed, by
  // actions that do not add `fact`, or at least the preconditions of its
  // achievers among them: the exploration stops once those are reached.
  void explore_without(std::uint32_t fact) {
    std::fill(reached_.begin(), reached_.end(), 0);
    for (std::uint32_t a = 0; a < task_.action_count(); ++a)
      unmet_[a] = static_cast<std::uint32_t>(task_.pre_facts[a].size());
    if (needed_.size() < task_.fact_count) needed_.assign(task_.fact_count, 0);
    ++need_stamp_;
    std::size_t left = 0;
    for (const std::uint32_t a : task_.achievers[fact])
      for (const std::uint32_t p : task_.pre_facts[a])
        if (needed_[p] != need_stamp_) {
          needed_[p] = need_stamp_;
          ++left;
        }
    queue_.clear();
    auto reach = [&](std::uint32_t f) {
      if (reached_[f] != 0) return;
      reached_[f] = 1;
      queue_.push_back(f);
      if (needed_[f] == need_stamp_) --left;
    };
    auto fire = [&](std::uint32_t a) {
      const std::span<const std::uint32_t> adds = task_.add_facts[a];
      if (std::find(adds.begin(), adds.end(), fact) != adds.end()) return;
      for (const std::uint32_t f : adds) reach(f);
    };
    for (const std::uint32_t f : start_facts_) reach(f);
    for (const std::uint32_t a : task_.no_pre) fire(a);
    for (std::size_t next = 0; next < queue_.size() && left > 0; ++next)
      for (const std::uint32_t a : task_.consumers[queue_[next]])
        if (--unmet_[a] == 0) fire(a);
  }

  bool gn_ordered(std::uint32_t a, std::uint32_t b) const {
    return std::binary_search(gn_.begin(), gn_.end(), LandmarkGraph::Ordering{a, b}) ||
           std::binary_search(gn_.begin(), gn_.end(), LandmarkGraph::Ordering{b, a});
  }

  // Whether achieving landmark `a` is impossible while landmark `b` holds
  // (and no greedy-necessary ordering relates them already).
  bool interferes(std::uint32_t a, std::uint32_t b) {
    if (gn_ordered(a, b)) return false;
    const std::uint32_t fa = graph_.facts[a], fb = graph_.facts[b];
    if (mutexes_.mutex(fa, fb)) return true;
    for (const LandmarkGraph::Ordering& o : gn_before(a))
      if (graph_.facts[o.first] != fb && mutexes_.mutex(graph_.facts[o.first], fb)) return true;
    const std::span<const std::uint32_t> achievers = task_.achievers[fa];
    if (achievers.empty()) return false;
    bool all_delete = fb < task_.atom_count;
    for (const std::uint32_t action : achievers) {
      const std::span<const std::uint32_t> deletes = task_.deletes[action];
      if (!std::binary_search(deletes.begin(), deletes.end(), fb)) {
        all_delete = false;
        break;
      }
    }
    if (all_delete) return true;
    for (const std::uint32_t e : shared_effects(a))
      if (e != fa && e != fb && mutexes_.mutex(e, fb)) return true;
    return false;
  }

  // The facts every achiever of landmark `a` adds (memoised).
  const std::vector<std::uint32_t>& shared_effects(std::uint32_t a) {
    if (shared_effects_.size() < graph_.size()) shared_effects_.resize(graph_.size());
    if (effects_known_.size() < graph_.size()) effects_known_.resize(graph_.size(), 0);
    std::vector<std::uint32_t>& shared = shared_effects_[a];
    if (effects_known_[a] != 0) return shared;
    effects_known_[a] = 1;
    bool first = true;
    for (const std::uint32_t action : task_.achievers[graph_.facts[a]]) {
      const std::span<const std::uint32_t> adds = task_.add_facts[action];
      if (first) {
        shared.assign(adds.begin(), adds.end());
        std::sort(shared.begin(), shared.end());
        first = false;
      } else {
        std::erase_if(shared, [&](std::uint32_t f) {
          return std::find(adds.begin(), adds.end(), f) == adds.end();
        });
      }
      if (shared.empty()) break;
    }
    return shared;
  }

  std::span<const LandmarkGraph::Ordering> gn_before(std::uint32_t l) const {
    const auto range =
        std::equal_range(parents_.begin(), parents_.end(), LandmarkGraph::Ordering{0, l},
                         [](const LandmarkGraph::Ordering& x, const LandmarkGraph::Ordering& y) {
                           return x.second < y.second;
                         });
    return {range.first, range.second};
  }

  void order_reasonably() {
    // gn orderings by their second landmark, as (first, then).
    parents_ = graph_.greedy_necessary;
    gn_ = graph_.greedy_necessary;
    std::sort(gn_.begin(), gn_.end());
    std::stable_sort(parents_.begin(), parents_.end(),
                     [](const LandmarkGraph::Ordering& x, const LandmarkGraph::Ordering& y) {
                       return x.second < y.second;
                     });
    const auto n = static_cast<std::uint32_t>(graph_.size());
    for (std::uint32_t b = 0; b < n; ++b) {
      if (graph_.goal[b] != 0) {
        for (std::uint32_t a = 0; a < n; ++a)
          if (a != b && interferes(a, b)) graph_.reasonable.emplace_back(a, b);
        continue;
      }
      // b just before some c: c's other landmarks and what is before them.
      std::vector<std::uint8_t> candidate(n, 0);
      std::vector<std::uint32_t> stack;
      for (const LandmarkGraph::Ordering& child : graph_.greedy_necessary) {
        if (child.first != b) continue;
        for (const LandmarkGraph::Ordering& other : gn_before(child.second))
          if (other.first != b && candidate[other.first] == 0) {
            candidate[other.first] = 1;
            stack.push_back(other.first);
          }
      }
      while (!stack.empty()) {
        const std::uint32_t x = stack.back();
        stack.pop_back();
        for (const LandmarkGraph::Ordering& o : gn_before(x))
          if (o.first != b && candidate[o.first] == 0) {
            candidate[o.first] = 1;
            stack.push_back(o.first);
          }
      }
      for (std::uint32_t a = 0; a < n; ++a)
        if (candidate[a] != 0 && interferes(a, b)) graph_.reasonable.emplace_back(a, b);
    }
  }

  // Removes one ordering of a cycle of orderings, the last reasonable one
  // on it (a greedy-necessary one if it has none); false when acyclic.
  bool break_a_cycle() {
    const auto n = static_cast<std::uint32_t>(graph_.size());
    // Edges out of each landmark: (then, index), reasonable ones tagged.
    constexpr std::uint32_t kReasonable = 1U << 31;
    std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> out(n);
    for (std::uint32_t i = 0; i < graph_.greedy_necessary.size(); ++i)
      out[graph_.greedy_necessary[i].first].emplace_back(graph_.greedy_necessary[i].second, i);
    for (std::uint32_t i = 0; i < graph_.reasonable.size(); ++i)
      out[graph_.reasonable[i].first].emplace_back(graph_.reasonable[i].second, i | kReasonable);
    std::vector<std::uint8_t> colour(n, 0);                   // 0 new, 1 on the path, 2 done
    std::vector<std::pair<std::uint32_t, std::size_t>> path;  // (landmark, next edge)
    std::vector<std::uint32_t> via;                           // edge into path[i + 1]
    for (std::uint32_t root = 0; root < n; ++root) {
      if (colour[root] != 0) continue;
      path.assign(1, {root, 0});
      via.clear();
      colour[root] = 1;
      while (!path.empty()) {
        auto& [u, next] = path.back();
        if (next == out[u].size()) {
          colour[u] = 2;
          path.pop_back();
          if (!via.empty()) via.pop_back();
          continue;
        }
        const auto [v, edge] = out[u][next++];
        if (colour[v] == 2) continue;
        if (colour[v] == 0) {
          colour[v] = 1;
          via.push_back(edge);
          path.emplace_back(v, 0);
          continue;
        }
        // A cycle: from v along the path to u, then this edge.
        std::size_t from = 0;
        while (path[from].first != v) ++from;
        std::uint32_t remove = edge;
        if ((remove & kReasonable) == 0)
          for (std::size_t i = via.size(); i-- > from;)
            if ((via[i] & kReasonable) != 0) {
              remove = via[i];
              break;
            }
        if ((remove & kReasonable) != 0) {
          graph_.reasonable.erase(graph_.reasonable.begin() + (remove & ~kReasonable));
        } else {
          graph_.greedy_necessary.erase(graph_.greedy_necessary.begin() + remove);
        }
        return true;
      }
    }
    return false;
  }

  const GroundTask& task_;
  const std::uint64_t* start_;
  Mutexes mutexes_;
  LandmarkGraph graph_;
  std::vector<std::uint32_t> start_facts_;
  std::vector<std::uint8_t> reached_;
  std::vector<std::uint32_t> unmet_;
  std::vector<std::uint32_t> queue_;
  std::vector<std::uint32_t> count_, count_stamp_;
  std::uint32_t stamp_ = 0;
  std::vector<std::uint32_t> needed_;  // == need_stamp_: a precondition of an achiever
  std::uint32_t need_stamp_ = 0;
  std::vector<LandmarkGraph::Ordering> parents_;  // gn orderings by their second landmark
  std::vector<LandmarkGraph::Ordering> gn_;       // gn orderings ascending
  std::vector<std::vector<std::uint32_t>> shared_effects_;
  std::vector<std::uint8_t> effects_known_;
};

}  // namespace

LandmarkGraph find_landmarks(const GroundTask& task, const std::uint64_t* start,
                             const Goals& goals) {
  return Builder(task, start).build(goals);
}

}  // namespace ipem::plugins::guides::ground

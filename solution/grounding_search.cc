#include "solution/grounding_search.h"

#include <algorithm>

namespace ipem::solution {

namespace bb = ipem::blackboard;

GroundingSearch::GroundingSearch(
    std::vector<Domain> domains,
    const std::vector<std::pair<std::size_t, std::size_t>>& differences,
    std::vector<ForbiddenTuples> tuples)
    : initial_domains_(domains),
      domains_(std::move(domains)),
      neighbours_(domains_.size()),
      tuples_(std::move(tuples)),
      tuples_of_(domains_.size()),
      value_(domains_.size()),
      assigned_(domains_.size(), false) {
  for (const auto& [a, b] : differences) {
    neighbours_[a].push_back(b);
    neighbours_[b].push_back(a);
  }
  for (std::size_t t = 0; t < tuples_.size(); ++t)
    for (std::size_t v : tuples_[t].variables) tuples_of_[v].push_back(t);
}

std::optional<GroundingSearch::Failure> GroundingSearch::solve() {
  // Groups: connected through differences and shared forbidden tuples.
  std::vector<bool> visited(domains_.size(), false);
  for (std::size_t start = 0; start < domains_.size(); ++start) {
    if (visited[start]) continue;
    std::vector<std::size_t> group{start};
    visited[start] = true;
    auto visit = [&](std::size_t v) {
      if (visited[v]) return;
      visited[v] = true;
      group.push_back(v);
    };
    for (std::size_t i = 0; i < group.size(); ++i) {
      for (std::size_t n : neighbours_[group[i]]) visit(n);
      for (std::size_t t : tuples_of_[group[i]])
        for (std::size_t v : tuples_[t].variables) visit(v);
    }
    std::sort(group.begin(), group.end());
    if (solve_group(group)) continue;
    Failure failure{group, {}};
    for (std::size_t v : group)
      failure.tuples.insert(failure.tuples.end(), tuples_of_[v].begin(), tuples_of_[v].end());
    std::sort(failure.tuples.begin(), failure.tuples.end());
    failure.tuples.erase(std::unique(failure.tuples.begin(), failure.tuples.end()),
                         failure.tuples.end());
    return failure;
  }
  return std::nullopt;
}

bool GroundingSearch::solve_group(const std::vector<std::size_t>& group) {
  // A tuple over a single variable rules its values out before any choice.
  Trail unused;
  for (std::size_t v : group)
    for (std::size_t t : tuples_of_[v])
      if (!propagate_tuples(t, unused)) return false;
  return extend(group, 0);
}

bool GroundingSearch::extend(const std::vector<std::size_t>& group, std::size_t done) {
  if (done == group.size()) return true;
  std::size_t pick = domains_.size();
  for (std::size_t v : group)
    if (!assigned_[v] && (pick == domains_.size() || domains_[v].size() < domains_[pick].size()))
      pick = v;
  assigned_[pick] = true;
  const Domain choices = domains_[pick];
  for (bb::ObjectId choice : choices) {
    value_[pick] = choice;
    Trail trail;
    bool consistent = propagate_difference(pick, trail);
    for (std::size_t i = 0; consistent && i < tuples_of_[pick].size(); ++i)
      consistent = propagate_tuples(tuples_of_[pick][i], trail);
    if (consistent && extend(group, done + 1)) return true;
    // Newest first: a variable narrowed twice gets its oldest domain back.
    for (auto it = trail.rbegin(); it != trail.rend(); ++it)
      domains_[it->first] = std::move(it->second);
  }
  assigned_[pick] = false;
  return false;
}

bool GroundingSearch::propagate_difference(std::size_t variable, Trail& trail) {
  for (std::size_t n : neighbours_[variable])
    if (!assigned_[n] && !remove_value(n, value_[variable], trail)) return false;
  return true;
}

// With every variable of the tuple but one assigned, the rows that agree
// with the assignment each forbid one value of the last; with all assigned,
// a matching row is a conflict.
bool GroundingSearch::propagate_tuples(std::size_t tuple, Trail& trail) {
  const ForbiddenTuples& forbidden = tuples_[tuple];
  std::size_t open = forbidden.variables.size();
  for (std::size_t p = 0; p < forbidden.variables.size(); ++p) {
    if (assigned_[forbidden.variables[p]]) continue;
    if (open != forbidden.variables.size()) return true;  // two or more still open
    open = p;
  }
  for (const std::vector<bb::ObjectId>& row : forbidden.rows) {
    bool agrees = true;
    for (std::size_t p = 0; agrees && p < row.size(); ++p)
      agrees = p == open || value_[forbidden.variables[p]] == row[p];
    if (!agrees) continue;
    if (open == forbidden.variables.size()) return false;
    if (!remove_value(forbidden.variables[open], row[open], trail)) return false;
  }
  return true;
}

bool GroundingSearch::remove_value(std::size_t variable, bb::ObjectId object, Trail& trail) {
  Domain& domain = domains_[variable];
  const auto it = std::lower_bound(domain.begin(), domain.end(), object);
  if (it == domain.end() || *it != object) return true;
  trail.emplace_back(variable, domain);
  domain.erase(it);
  return !domain.empty();
}

}  // namespace ipem::solution

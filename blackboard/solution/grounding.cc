#include "blackboard/solution/grounding.h"

#include <algorithm>
#include <set>

#include "blackboard/plan_names.h"
#include "blackboard/solution/extract.h"

namespace ipem::solution {

namespace bb = ipem::blackboard;

namespace {

// One connected group of unbound classes linked by separations.
class ColouringSearch {
 public:
  ColouringSearch(std::vector<std::vector<bb::ObjectId>> domains,
                  std::vector<std::vector<std::size_t>> neighbours)
      : domains_(std::move(domains)),
        neighbours_(std::move(neighbours)),
        value_(domains_.size()),
        assigned_(domains_.size(), false) {}

  bool solve() { return extend(0); }
  bb::ObjectId value(std::size_t v) const { return value_[v]; }

 private:
  bool extend(std::size_t done) {
    if (done == domains_.size()) return true;
    std::size_t pick = domains_.size();
    for (std::size_t v = 0; v < domains_.size(); ++v)
      if (!assigned_[v] && (pick == domains_.size() || domains_[v].size() < domains_[pick].size()))
        pick = v;
    assigned_[pick] = true;
    const std::vector<bb::ObjectId> choices = domains_[pick];
    for (bb::ObjectId choice : choices) {
      // Forward checking: take the object from every unassigned neighbour,
      // keeping their old domains to put back.
      std::vector<std::pair<std::size_t, std::vector<bb::ObjectId>>> saved;
      bool wiped_out = false;
      for (std::size_t n : neighbours_[pick]) {
        if (assigned_[n]) continue;
        auto it = std::lower_bound(domains_[n].begin(), domains_[n].end(), choice);
        if (it == domains_[n].end() || *it != choice) continue;
        saved.emplace_back(n, domains_[n]);
        domains_[n].erase(it);
        if (domains_[n].empty()) {
          wiped_out = true;
          break;
        }
      }
      value_[pick] = choice;
      if (!wiped_out && extend(done + 1)) return true;
      for (auto& [n, domain] : saved) domains_[n] = std::move(domain);
    }
    assigned_[pick] = false;
    return false;
  }

  std::vector<std::vector<bb::ObjectId>> domains_;  // ascending
  std::vector<std::vector<std::size_t>> neighbours_;
  std::vector<bb::ObjectId> value_;
  std::vector<bool> assigned_;
};

std::string describe_classes(const bb::Plan& plan, const std::vector<bb::VarId>& classes,
                             const std::vector<std::vector<bb::ObjectId>>& domains) {
  const bb::PlanNamer namer(plan);
  std::string text;
  for (std::size_t i = 0; i < classes.size(); ++i) {
    if (i > 0) text += ", ";
    text += namer.node(classes[i]) + " (";
    for (std::size_t j = 0; j < domains[i].size(); ++j)
      text += (j > 0 ? " " : "") + namer.object(domains[i][j]);
    text += ")";
  }
  return text;
}

}  // namespace

std::unordered_map<bb::VarId, bb::ObjectId> ground_classes(const bb::Plan& plan,
                                                           std::span<const bb::VarId> nodes) {
  const bb::Codesignation& bindings = plan.bindings();
  std::set<bb::VarId> classes;
  for (bb::VarId node : nodes) classes.insert(bindings.find(node));
  std::set<std::pair<bb::VarId, bb::VarId>> separations;
  for (const bb::Plan::Constraint& c : plan.constraints()) {
    if (!c.live) continue;
    const bb::VarId a = bindings.find(c.lhs);
    const bb::VarId b = bindings.find(c.rhs);
    classes.insert(a);
    classes.insert(b);
    if (!c.equal) separations.insert(std::minmax(a, b));
  }

  std::unordered_map<bb::VarId, bb::ObjectId> chosen;
  std::vector<bb::VarId> unbound;  // ascending
  std::unordered_map<bb::VarId, std::size_t> index_of;
  std::vector<std::vector<bb::ObjectId>> domains;
  for (bb::VarId c : classes) {
    if (const std::optional<bb::ObjectId> value = bindings.value(c)) {
      chosen.emplace(c, *value);
      continue;
    }
    index_of.emplace(c, unbound.size());
    unbound.push_back(c);
    domains.push_back(bindings.domain(c));
  }
  std::vector<std::vector<std::size_t>> neighbours(unbound.size());
  for (const auto& [a, b] : separations) {
    const auto ia = index_of.find(a);
    const auto ib = index_of.find(b);
    if (ia != index_of.end() && ib != index_of.end()) {
      neighbours[ia->second].push_back(ib->second);
      neighbours[ib->second].push_back(ia->second);
    } else if (ia != index_of.end() || ib != index_of.end()) {
      // A separation from a bound class rules out that class's object.
      const auto& [free, bound] =
          ia != index_of.end() ? std::pair{ia->second, b} : std::pair{ib->second, a};
      std::erase(domains[free], chosen.at(bound));
    }
  }

  for (std::size_t i = 0; i < unbound.size(); ++i)
    if (domains[i].empty())
      throw ExtractionError("no grounding: the class " + bb::PlanNamer(plan).node(unbound[i]) +
                            " can denote no object");

  // Connected groups are independent problems; solving them apart keeps
  // one hard group from multiplying the work of the others.
  std::vector<bool> visited(unbound.size(), false);
  for (std::size_t start = 0; start < unbound.size(); ++start) {
    if (visited[start]) continue;
    std::vector<std::size_t> group{start};
    visited[start] = true;
    for (std::size_t i = 0; i < group.size(); ++i)
      for (std::size_t n : neighbours[group[i]])
        if (!visited[n]) {
          visited[n] = true;
          group.push_back(n);
        }
    std::sort(group.begin(), group.end());
    std::vector<std::size_t> local(unbound.size(), 0);
    for (std::size_t i = 0; i < group.size(); ++i) local[group[i]] = i;
    std::vector<std::vector<bb::ObjectId>> group_domains;
    std::vector<std::vector<std::size_t>> group_neighbours;
    std::vector<bb::VarId> group_classes;
    for (std::size_t v : group) {
      group_domains.push_back(domains[v]);
      group_classes.push_back(unbound[v]);
      std::vector<std::size_t> adjacent;
      for (std::size_t n : neighbours[v]) adjacent.push_back(local[n]);
      group_neighbours.push_back(std::move(adjacent));
    }
    ColouringSearch search(group_domains, std::move(group_neighbours));
    if (!search.solve())
      throw ExtractionError("no grounding keeps every separation among the classes " +
                            describe_classes(plan, group_classes, group_domains));
    for (std::size_t i = 0; i < group.size(); ++i)
      chosen.emplace(group_classes[i], search.value(i));
  }
  return chosen;
}

}  // namespace ipem::solution

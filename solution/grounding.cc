#include "solution/grounding.h"

#include <algorithm>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "blackboard/plan_names.h"
#include "solution/extract.h"
#include "solution/grounding_search.h"

namespace ipem::solution {

namespace bb = ipem::blackboard;

namespace {

// The grounding problem of one plan, built in steps: the classes, which of
// them are bound, the separations, the closed-world ranges.
class GroundingProblem {
 public:
  GroundingProblem(const bb::Plan& plan, std::span<const bb::VarId> nodes)
      : plan_(plan), bindings_(plan.bindings()) {
    for (bb::VarId node : nodes) classes_.insert(bindings_.find(node));
    for (const bb::Plan::Constraint& c : plan.constraints()) {
      if (!c.live) continue;
      const bb::VarId a = bindings_.find(c.lhs);
      const bb::VarId b = bindings_.find(c.rhs);
      classes_.insert(a);
      classes_.insert(b);
      if (!c.equal) separations_.insert(std::minmax(a, b));
    }
    for (bb::RangeId r = 0; r < plan.range_count(); ++r) {
      if (!plan.range_alive(r) || !plan.closed_world(r)) continue;
      closed_world_.push_back(r);
      for (bb::VarId arg : plan.consumed_literal(r).args) classes_.insert(bindings_.find(arg));
    }
  }

  std::unordered_map<bb::VarId, bb::ObjectId> solve() {
    split_bound_classes();
    std::vector<std::pair<std::size_t, std::size_t>> differences;
    for (const auto& [a, b] : separations_) {
      const auto ia = index_of_.find(a);
      const auto ib = index_of_.find(b);
      if (ia != index_of_.end() && ib != index_of_.end()) {
        differences.emplace_back(ia->second, ib->second);
      } else if (ia != index_of_.end() || ib != index_of_.end()) {
        // A separation from a bound class rules out that class's object.
        const auto& [free, bound] =
            ia != index_of_.end() ? std::pair{ia->second, b} : std::pair{ib->second, a};
        std::erase(domains_[free], chosen_.at(bound));
      }
    }
    for (std::size_t i = 0; i < unbound_.size(); ++i)
      if (domains_[i].empty())
        throw ExtractionError("no grounding: the class " + bb::PlanNamer(plan_).node(unbound_[i]) +
                              " can denote no object");

    std::vector<ForbiddenTuples> tuples;
    std::vector<bb::RangeId> tuple_range;
    for (bb::RangeId r : closed_world_)
      if (std::optional<ForbiddenTuples> forbidden = closed_world_tuples(r)) {
        tuples.push_back(std::move(*forbidden));
        tuple_range.push_back(r);
      }

    GroundingSearch search(domains_, differences, std::move(tuples));
    if (const std::optional<GroundingSearch::Failure> failure = search.solve()) {
      std::vector<bb::RangeId> ranges;
      for (std::size_t t : failure->tuples) ranges.push_back(tuple_range[t]);
      throw ExtractionError(describe_failure(search, *failure, ranges));
    }
    for (std::size_t i = 0; i < unbound_.size(); ++i) chosen_.emplace(unbound_[i], search.value(i));
    return std::move(chosen_);
  }

 private:
  void split_bound_classes() {
    for (bb::VarId c : classes_) {
      if (const std::optional<bb::ObjectId> value = bindings_.value(c)) {
        chosen_.emplace(c, *value);
        continue;
      }
      index_of_.emplace(c, unbound_.size());
      unbound_.push_back(c);
      domains_.push_back(bindings_.domain(c));
    }
  }

  // The live CWD facts of a predicate, computed once per predicate.
  const std::vector<bb::CwdFactId>& facts_of(bb::PredicateId predicate) {
    if (facts_by_predicate_.empty()) {
      facts_by_predicate_.resize(plan_.domain().predicates.size());
      for (bb::CwdFactId f = 0; f < plan_.cwd_slot_count(); ++f)
        if (plan_.cwd_fact_alive(f) && plan_.cwd_fact(f).predicate < facts_by_predicate_.size())
          facts_by_predicate_[plan_.cwd_fact(f).predicate].push_back(f);
    }
    return facts_by_predicate_.at(predicate);
  }

  // The range says its atom is false in the world BEGIN stands for, but it
  // separated the atom only from the facts that left one argument open when
  // it was made (Plan::add_closed_world_range): facts that came later, or
  // that a constraint withdrawn since kept apart, are not excluded by any
  // separation. So each live fact of the predicate is a tuple of values the
  // atom's classes must not take all together. Nullopt when nothing is left
  // to forbid; throws when the atom is ground and in the world.
  std::optional<ForbiddenTuples> closed_world_tuples(bb::RangeId range) {
    const bb::PlanLiteral atom = plan_.consumed_literal(range);
    ForbiddenTuples forbidden;
    // Per argument position: the variable's place in forbidden.variables,
    // or the object of a bound class.
    std::vector<std::size_t> place(atom.args.size());
    std::vector<std::optional<bb::ObjectId>> fixed(atom.args.size());
    for (std::size_t i = 0; i < atom.args.size(); ++i) {
      const bb::VarId c = bindings_.find(atom.args[i]);
      if (const auto bound = chosen_.find(c); bound != chosen_.end()) {
        fixed[i] = bound->second;
        continue;
      }
      const std::size_t variable = index_of_.at(c);
      const auto seen = std::find(forbidden.variables.begin(), forbidden.variables.end(), variable);
      place[i] = static_cast<std::size_t>(seen - forbidden.variables.begin());
      if (seen == forbidden.variables.end()) forbidden.variables.push_back(variable);
    }
    for (bb::CwdFactId f : facts_of(atom.predicate)) {
      const bb::GroundAtom& fact = plan_.cwd_fact(f);
      if (fact.args.size() != atom.args.size()) continue;
      std::vector<std::optional<bb::ObjectId>> row(forbidden.variables.size());
      bool possible = true;
      for (std::size_t i = 0; possible && i < atom.args.size(); ++i) {
        const bb::ObjectId object = fact.args[i];
        if (fixed[i]) {
          possible = *fixed[i] == object;
          continue;
        }
        std::optional<bb::ObjectId>& value = row[place[i]];
        // A class at two positions takes one object at both; and a fact
        // with an object outside a domain can never be matched.
        const std::vector<bb::ObjectId>& domain = domains_[forbidden.variables[place[i]]];
        possible = (!value || *value == object) &&
                   std::binary_search(domain.begin(), domain.end(), object);
        value = object;
      }
      if (!possible) continue;
      if (forbidden.variables.empty())
        throw ExtractionError("no grounding: closed-world range r" + std::to_string(range) +
                              " supports " + describe_range(range) + ", but " +
                              bb::PlanNamer(plan_).atom(fact) + " is in the world");
      std::vector<bb::ObjectId>& projected = forbidden.rows.emplace_back();
      for (const std::optional<bb::ObjectId>& value : row) projected.push_back(*value);
    }
    if (forbidden.rows.empty()) return std::nullopt;
    std::sort(forbidden.rows.begin(), forbidden.rows.end());
    forbidden.rows.erase(std::unique(forbidden.rows.begin(), forbidden.rows.end()),
                         forbidden.rows.end());
    return forbidden;
  }

  // `not blocked(?x2, ?x3) of s4 mark(?x2, ?x3)`.
  std::string describe_range(bb::RangeId range) const {
    const bb::PlanNamer namer(plan_);
    return namer.literal(plan_.consumed_literal(range)) + " of " +
           namer.labelled_step(plan_.range(range).consumer);
  }

  std::string describe_failure(const GroundingSearch& search,
                               const GroundingSearch::Failure& failure,
                               const std::vector<bb::RangeId>& ranges) const {
    const bb::PlanNamer namer(plan_);
    std::string text = ranges.empty()
                           ? "no grounding keeps every separation among the classes "
                           : "no grounding keeps every separation and closed-world range among "
                             "the classes ";
    for (std::size_t i = 0; i < failure.variables.size(); ++i) {
      const std::size_t v = failure.variables[i];
      if (i > 0) text += ", ";
      text += namer.node(unbound_[v]) + " (";
      const std::span<const bb::ObjectId> domain = search.initial_domain(v);
      for (std::size_t j = 0; j < domain.size(); ++j)
        text += (j > 0 ? " " : "") + namer.object(domain[j]);
      text += ")";
    }
    for (std::size_t i = 0; i < ranges.size(); ++i)
      text += (i == 0 ? "; closed-world ranges: r" : ", r") + std::to_string(ranges[i]) + " " +
              describe_range(ranges[i]);
    return text;
  }

  const bb::Plan& plan_;
  const bb::Codesignation& bindings_;
  std::set<bb::VarId> classes_;  // representatives, ascending
  std::set<std::pair<bb::VarId, bb::VarId>> separations_;
  std::vector<bb::RangeId> closed_world_;  // live, ascending

  std::unordered_map<bb::VarId, bb::ObjectId> chosen_;
  std::vector<bb::VarId> unbound_;  // ascending
  std::unordered_map<bb::VarId, std::size_t> index_of_;
  std::vector<std::vector<bb::ObjectId>> domains_;
  std::vector<std::vector<bb::CwdFactId>> facts_by_predicate_;
};

}  // namespace

std::unordered_map<bb::VarId, bb::ObjectId> ground_classes(const bb::Plan& plan,
                                                           std::span<const bb::VarId> nodes) {
  return GroundingProblem(plan, nodes).solve();
}

}  // namespace ipem::solution

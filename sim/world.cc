#include "sim/world.h"

#include <algorithm>

namespace ipem::sim {

namespace bb = ipem::blackboard;

World::World(const bb::Problem& problem) : World(problem.init) {}

World::World(const std::vector<bb::GroundAtom>& atoms) : atoms_(atoms.begin(), atoms.end()) {}

std::vector<GroundLiteral> World::apply(const std::vector<GroundLiteral>& changes) {
  auto added_too = [&](const bb::GroundAtom& atom) {
    return std::any_of(changes.begin(), changes.end(),
                       [&](const GroundLiteral& l) { return l.positive && l.atom == atom; });
  };
  std::vector<GroundLiteral> done;
  for (const GroundLiteral& change : changes) {
    // A delete undone by an add of the same effect is no change at all.
    if (!change.positive && !added_too(change.atom) && atoms_.erase(change.atom) > 0) {
      done.push_back(change);
    }
  }
  for (const GroundLiteral& change : changes) {
    if (change.positive && atoms_.insert(change.atom).second) done.push_back(change);
  }
  return done;
}

bb::GroundAtom ground(const bb::Atom& atom, const std::vector<bb::ObjectId>& args) {
  bb::GroundAtom result{atom.predicate, {}};
  result.args.reserve(atom.args.size());
  for (const bb::Term& term : atom.args) {
    result.args.push_back(term.is_parameter() ? args.at(term.index) : term.index);
  }
  return result;
}

namespace {

bb::ObjectId value(const bb::Term& term, const std::vector<bb::ObjectId>& args) {
  return term.is_parameter() ? args.at(term.index) : term.index;
}

std::string object_name(const bb::PlanningTask& task, bb::ObjectId object) {
  return task.domain.symbols.name(task.problem.objects.at(object).name);
}

}  // namespace

std::optional<std::string> unmet(const bb::PlanningTask& task, const bb::Condition& condition,
                                 const std::vector<bb::ObjectId>& args, const World& world) {
  for (const bb::Literal& literal : condition.literals) {
    GroundLiteral wanted{ground(literal.atom, args), literal.positive};
    if (world.holds(wanted.atom) != literal.positive) return describe(task, wanted);
  }
  for (const bb::Equality& equality : condition.equalities) {
    bb::ObjectId lhs = value(equality.lhs, args);
    bb::ObjectId rhs = value(equality.rhs, args);
    if ((lhs == rhs) != equality.equal) {
      std::string test = "(= " + object_name(task, lhs) + " " + object_name(task, rhs) + ")";
      return equality.equal ? test : "(not " + test + ")";
    }
  }
  return std::nullopt;
}

std::string describe(const bb::PlanningTask& task, const bb::GroundAtom& atom) {
  std::string text = "(" + task.domain.symbols.name(task.domain.predicates.at(atom.predicate).name);
  for (bb::ObjectId arg : atom.args) text += " " + object_name(task, arg);
  return text + ")";
}

std::string describe(const bb::PlanningTask& task, const GroundLiteral& literal) {
  std::string atom = describe(task, literal.atom);
  return literal.positive ? atom : "(not " + atom + ")";
}

}  // namespace ipem::sim

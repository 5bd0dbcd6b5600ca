#pragma once
// Ground atoms and goals by name for the tests of the grounded searches and
// heuristics, and the grounding of a schema's atom under a binding, written
// here independently of plugins/common's own.

#include <string>
#include <vector>

#include "plugins/guides/forward_search.h"
#include "tests/plugins/plugin_test_support.h"

namespace ipem::plugins::testing {

inline bb::GroundAtom atom(const bb::PlanningTask& task, const std::string& predicate_name,
                           const std::vector<std::string>& args) {
  bb::GroundAtom result{predicate(task, predicate_name), {}};
  for (const std::string& arg : args) result.args.push_back(object(task, arg));
  return result;
}

// The problem's :goal (whose terms are constants), none without one.
inline std::vector<guides::GroundGoal> problem_goals(const bb::PlanningTask& task) {
  std::vector<guides::GroundGoal> goals;
  if (!task.problem.has_goal) return goals;
  for (const bb::Literal& literal : task.problem.goal.literals) {
    guides::GroundGoal goal{{literal.atom.predicate, {}}, literal.positive};
    for (const bb::Term& term : literal.atom.args) goal.atom.args.push_back(term.index);
    goals.push_back(goal);
  }
  return goals;
}

inline bb::ObjectId value(const bb::Term& term, const std::vector<bb::ObjectId>& binding) {
  return term.is_constant() ? term.index : binding.at(term.index);
}

inline bb::GroundAtom ground(const bb::Atom& atom, const std::vector<bb::ObjectId>& binding) {
  bb::GroundAtom out{atom.predicate, {}};
  for (const bb::Term& term : atom.args) out.args.push_back(value(term, binding));
  return out;
}

}  // namespace ipem::plugins::testing

// The progression HTN search of plugins/common (htn_search.h): every
// decomposition found is checked here independently of the search: the
// primitive sequence is replayed on sets of ground atoms from the start
// state it was given, and the tree is checked against the methods and the
// orderings of the domain and of the problem's initial network.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "blackboard/method_preconditions.h"
#include "plugins/guides/htn_search.h"
#include "tests/plugins/ground_support.h"
#include "tests/plugins/plugin_test_support.h"

namespace ipem::plugins::testing {
namespace {

using guides::DecompositionNode;
using guides::ForwardSearchLimits;
using guides::GroundGoal;
using guides::HtnSearchResult;
using guides::kNoNode;
using Outcome = guides::ForwardSearchResult::Outcome;
using State = std::set<bb::GroundAtom>;

std::vector<bb::ObjectId> values(const std::vector<bb::Term>& terms,
                                 const std::vector<bb::ObjectId>& binding) {
  std::vector<bb::ObjectId> out;
  for (const bb::Term& term : terms) out.push_back(value(term, binding));
  return out;
}
bool fits_all(const bb::PlanningTask& task, const std::vector<bb::ObjectId>& objects,
              const std::vector<bb::Parameter>& parameters) {
  if (objects.size() != parameters.size()) return false;
  for (std::size_t p = 0; p < objects.size(); ++p)
    if (objects[p] >= task.problem.objects.size() ||
        !task.domain.fits(task.problem.objects[objects[p]].types, parameters[p].type))
      return false;
  return true;
}
bool equalities_hold(const std::vector<bb::Equality>& equalities,
                     const std::vector<bb::ObjectId>& binding) {
  for (const bb::Equality& e : equalities)
    if ((value(e.lhs, binding) == value(e.rhs, binding)) != e.equal) return false;
  return true;
}

// Checks a call (a method's subtask or an initial network's) against a node.
void expect_matches(const bb::TaskCall& call, const std::vector<bb::ObjectId>& binding,
                    const DecompositionNode& node, const std::string& where) {
  EXPECT_EQ(node.primitive, call.is_primitive()) << where;
  EXPECT_EQ(node.index, call.index) << where;
  EXPECT_EQ(node.args, values(call.args, binding)) << where;
}

class Checker {
 public:
  Checker(const bb::PlanningTask& task, const HtnSearchResult& result)
      : task_(task), result_(result) {}

  void check(const std::vector<bb::GroundAtom>& start, const std::vector<GroundGoal>& goals) {
    ASSERT_EQ(result_.outcome, Outcome::kFound);
    check_sequence(start, goals);
    check_tree();
  }

 private:
  void check_sequence(const std::vector<bb::GroundAtom>& start,
                      const std::vector<GroundGoal>& goals) {
    State state(start.begin(), start.end());
    for (std::size_t i = 0; i < result_.sequence.size(); ++i) {
      ASSERT_LT(result_.sequence[i], result_.nodes.size());
      const DecompositionNode& node = result_.nodes[result_.sequence[i]];
      ASSERT_TRUE(node.primitive) << "step " << i;
      EXPECT_EQ(node.position, i) << "step " << i;
      ASSERT_LT(node.index, task_.domain.actions.size());
      const bb::ActionSchema& action = task_.domain.actions[node.index];
      ASSERT_TRUE(fits_all(task_, node.args, action.parameters)) << "step " << i;
      EXPECT_TRUE(equalities_hold(action.precondition.equalities, node.args)) << "step " << i;
      for (const bb::Literal& literal : action.precondition.literals)
        EXPECT_EQ(state.contains(ground(literal.atom, node.args)), literal.positive)
            << "step " << i << " " << task_.domain.symbols.name(action.name);
      for (const bb::Literal& effect : action.effects)
        if (!effect.positive) state.erase(ground(effect.atom, node.args));
      for (const bb::Literal& effect : action.effects)
        if (effect.positive) state.insert(ground(effect.atom, node.args));
    }
    for (const GroundGoal& goal : goals) EXPECT_EQ(state.contains(goal.atom), goal.positive);
  }

  // The positions of the primitive descendants of a node (itself included).
  std::vector<std::uint32_t> positions(std::uint32_t id) {
    const DecompositionNode& node = result_.nodes.at(id);
    if (node.primitive) return {node.position};
    std::vector<std::uint32_t> out;
    if (node.precondition != kNoNode) out.push_back(result_.nodes.at(node.precondition).position);
    for (std::uint32_t child : node.children) {
      const std::vector<std::uint32_t> sub = positions(child);
      out.insert(out.end(), sub.begin(), sub.end());
    }
    return out;
  }
  void expect_ordered(std::uint32_t before, std::uint32_t after, const std::string& where) {
    const std::vector<std::uint32_t> a = positions(before), b = positions(after);
    if (a.empty() || b.empty()) return;
    EXPECT_LT(*std::max_element(a.begin(), a.end()), *std::min_element(b.begin(), b.end()))
        << where;
  }

  void visit(std::uint32_t id) {
    ASSERT_LT(id, result_.nodes.size());
    ASSERT_TRUE(seen_.insert(id).second) << "node " << id << " reached twice";
    const DecompositionNode& node = result_.nodes[id];
    if (node.primitive) {
      ASSERT_LT(node.position, result_.sequence.size());
      EXPECT_EQ(result_.sequence[node.position], id);
      return;
    }
    ASSERT_LT(node.index, task_.domain.tasks.size());
    ASSERT_LT(node.method, task_.domain.methods.size());
    const bb::Method& method = task_.domain.methods[node.method];
    const std::string where = task_.domain.symbols.name(method.name);
    EXPECT_EQ(method.task.index, node.index) << where;
    ASSERT_TRUE(fits_all(task_, node.method_binding, method.parameters)) << where;
    EXPECT_EQ(values(method.task.args, node.method_binding), node.args) << where;
    EXPECT_TRUE(equalities_hold(method.network.constraints, node.method_binding)) << where;
    EXPECT_TRUE(equalities_hold(method.precondition.equalities, node.method_binding)) << where;
    ASSERT_EQ(node.children.size(), method.network.subtasks.size()) << where;
    for (std::size_t s = 0; s < node.children.size(); ++s)
      expect_matches(method.network.subtasks[s].call, node.method_binding,
                     result_.nodes.at(node.children[s]), where);
    for (const auto& [a, b] : method.network.orderings)
      expect_ordered(node.children.at(a), node.children.at(b), where);
    if (blackboard::has_method_precondition(method)) {
      ASSERT_NE(node.precondition, kNoNode) << where;
      const DecompositionNode& pre = result_.nodes.at(node.precondition);
      EXPECT_TRUE(pre.primitive);
      EXPECT_EQ(std::optional<bb::ActionId>(pre.index),
                blackboard::method_precondition_action(task_.domain, node.method));
      EXPECT_EQ(pre.args, node.method_binding);
      for (std::uint32_t child : node.children) expect_ordered(node.precondition, child, where);
      visit(node.precondition);
    } else {
      EXPECT_EQ(node.precondition, kNoNode) << where;
    }
    for (std::uint32_t child : node.children) visit(child);
  }

  void check_tree() {
    const bb::TaskNetwork& htn = task_.problem.htn;
    ASSERT_EQ(result_.roots.size(), htn.subtasks.size());
    // The initial network's parameters, as the roots bind them.
    std::vector<bb::ObjectId> binding(htn.parameters.size(), kNoNode);
    for (std::size_t s = 0; s < htn.subtasks.size(); ++s) {
      const bb::TaskCall& call = htn.subtasks[s].call;
      const DecompositionNode& node = result_.nodes.at(result_.roots[s]);
      ASSERT_EQ(node.args.size(), call.args.size());
      for (std::size_t k = 0; k < call.args.size(); ++k) {
        if (!call.args[k].is_parameter()) continue;
        bb::ObjectId& bound = binding[call.args[k].index];
        if (bound == kNoNode) bound = node.args[k];
        EXPECT_EQ(bound, node.args[k]) << "initial network parameter " << call.args[k].index;
      }
    }
    for (bb::ObjectId& o : binding)
      if (o == kNoNode) o = 0;  // a parameter no subtask uses: anything of its type
    for (std::size_t s = 0; s < htn.subtasks.size(); ++s)
      expect_matches(htn.subtasks[s].call, binding, result_.nodes.at(result_.roots[s]), "htn");
    EXPECT_TRUE(equalities_hold(htn.constraints, binding));
    for (const auto& [a, b] : htn.orderings)
      expect_ordered(result_.roots.at(a), result_.roots.at(b), "htn");
    for (std::uint32_t root : result_.roots) visit(root);
    EXPECT_EQ(seen_.size(), result_.nodes.size()) << "nodes outside the tree";
    std::set<std::uint32_t> in_sequence(result_.sequence.begin(), result_.sequence.end());
    EXPECT_EQ(in_sequence.size(), result_.sequence.size());
    for (std::uint32_t id : seen_) {
      if (result_.nodes[id].primitive) {
        EXPECT_TRUE(in_sequence.contains(id));
      }
    }
  }

  const bb::PlanningTask& task_;
  const HtnSearchResult& result_;
  std::set<std::uint32_t> seen_;
};

HtnSearchResult solve_and_check(const bb::PlanningTask& task,
                                const std::vector<bb::GroundAtom>& start,
                                const ForwardSearchLimits& limits = {}) {
  const std::vector<GroundGoal> goals = problem_goals(task);
  HtnSearchResult result = guides::htn_search(task, start, goals, limits);
  Checker(task, result).check(start, goals);
  return result;
}

std::string action_names(const bb::PlanningTask& task, const HtnSearchResult& result) {
  std::string out;
  for (std::uint32_t id : result.sequence) {
    const DecompositionNode& node = result.nodes[id];
    if (blackboard::is_synthetic_action(task.domain, node.index)) continue;
    out += "(" + std::string(task.domain.symbols.name(task.domain.actions[node.index].name));
    for (bb::ObjectId o : node.args)
      out += " " + std::string(task.domain.symbols.name(task.problem.objects[o].name));
    out += ")";
  }
  return out;
}

// A lamp is turned on by pressing it, unless it is broken (a method
// precondition); pressing needs it off.
constexpr const char* kLampDomain = R"(
(define (domain lamps)
  (:requirements :typing :hierarchy :method-preconditions :negative-preconditions)
  (:types lamp)
  (:predicates (on ?l - lamp) (broken ?l - lamp))
  (:task turn-on :parameters (?l - lamp))
  (:method m-press
    :parameters (?l - lamp)
    :task (turn-on ?l)
    :precondition (not (broken ?l))
    :subtasks (press ?l))
  (:action press
    :parameters (?l - lamp)
    :precondition (not (on ?l))
    :effect (on ?l)))
)";

std::string lamp_problem(const std::string& subtasks, const std::string& init,
                         const std::string& goal = "") {
  return "(define (problem p) (:domain lamps) (:objects a b - lamp)\n"
         "  (:htn :parameters () :ordered-subtasks (and " +
         subtasks + "))\n  (:init " + init + ")" + (goal.empty() ? "" : " (:goal " + goal + ")") +
         ")";
}

TEST(HtnSearch, SolvesTransportExample) {
  const bb::PlanningTask task =
      read_example("transport/domain.hddl", "transport/two-packages.hddl");
  const HtnSearchResult result = solve_and_check(task, task.problem.init);
  EXPECT_GT(result.expansions, 0U);
  EXPECT_EQ(result.roots.size(), 3U);
}

TEST(HtnSearch, UsesTheGivenStartState) {
  const bb::PlanningTask task =
      read_example("transport/domain.hddl", "transport/two-packages.hddl");
  // The truck starts at the harbour instead of the depot.
  std::vector<bb::GroundAtom> start;
  for (const bb::GroundAtom& a : task.problem.init)
    if (a != atom(task, "at", {"truck1", "depot"})) start.push_back(a);
  start.push_back(atom(task, "at", {"truck1", "harbour"}));
  const HtnSearchResult moved = solve_and_check(task, start);
  const HtnSearchResult original = solve_and_check(task, task.problem.init);
  EXPECT_NE(action_names(task, moved), action_names(task, original));
  EXPECT_EQ(action_names(task, moved).rfind("(drive truck1 harbour market)", 0), 0U)
      << action_names(task, moved);
}

TEST(HtnSearch, IsDeterministic) {
  const bb::PlanningTask task =
      read_example("transport/domain.hddl", "transport/two-packages.hddl");
  const HtnSearchResult a = guides::htn_search(task, task.problem.init, {});
  const HtnSearchResult b = guides::htn_search(task, task.problem.init, {});
  ASSERT_EQ(a.outcome, Outcome::kFound);
  EXPECT_EQ(a.expansions, b.expansions);
  EXPECT_EQ(a.sequence, b.sequence);
  EXPECT_EQ(a.roots, b.roots);
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    EXPECT_EQ(a.nodes[i].index, b.nodes[i].index);
    EXPECT_EQ(a.nodes[i].args, b.nodes[i].args);
    EXPECT_EQ(a.nodes[i].method_binding, b.nodes[i].method_binding);
    EXPECT_EQ(a.nodes[i].children, b.nodes[i].children);
  }
}

TEST(HtnSearch, StopsAtTheExpansionLimit) {
  const bb::PlanningTask task =
      read_example("transport/domain.hddl", "transport/two-packages.hddl");
  const HtnSearchResult result =
      guides::htn_search(task, task.problem.init, {}, ForwardSearchLimits::at_most(1, 0));
  EXPECT_EQ(result.outcome, Outcome::kLimit);
  EXPECT_LE(result.expansions, 1U);
  EXPECT_TRUE(result.sequence.empty());
}

TEST(HtnSearch, SolvesWithMethodPreconditions) {
  const bb::PlanningTask task =
      read_text(kLampDomain, lamp_problem("(turn-on a) (turn-on b)", "", "(on b)"));
  const HtnSearchResult result = solve_and_check(task, task.problem.init);
  EXPECT_EQ(action_names(task, result), "(press a)(press b)");
  // Two presses and two precondition steps.
  EXPECT_EQ(result.sequence.size(), 4U);
}

TEST(HtnSearch, ExhaustsUnsolvableNetworks) {
  // b is broken: its only method's precondition fails.
  const bb::PlanningTask broken =
      read_text(kLampDomain, lamp_problem("(turn-on a) (turn-on b)", "(broken b)"));
  EXPECT_EQ(guides::htn_search(broken, broken.problem.init, {}).outcome, Outcome::kExhausted);
  // The second press of a finds it on.
  const bb::PlanningTask twice =
      read_text(kLampDomain, lamp_problem("(turn-on a) (turn-on a)", ""));
  EXPECT_EQ(guides::htn_search(twice, twice.problem.init, {}).outcome, Outcome::kExhausted);
  // The network never turns b on, which the goal wants.
  const bb::PlanningTask goal = read_text(kLampDomain, lamp_problem("(turn-on a)", "", "(on b)"));
  EXPECT_EQ(guides::htn_search(goal, goal.problem.init, problem_goals(goal)).outcome,
            Outcome::kExhausted);
  // Solvable from init, not from a start where a is broken.
  const bb::PlanningTask start = read_text(kLampDomain, lamp_problem("(turn-on a)", ""));
  EXPECT_EQ(guides::htn_search(start, start.problem.init, {}).outcome, Outcome::kFound);
  const std::vector<bb::GroundAtom> a_broken{atom(start, "broken", {"a"})};
  EXPECT_EQ(guides::htn_search(start, a_broken, {}).outcome, Outcome::kExhausted);
}

// ---- the shared IPC benchmarks -------------------------------------------

const std::filesystem::path kBenchmarks = IPEM_SHARED_BENCHMARKS;

TEST(HtnSearchBenchmarks, SolvesTheFirstProblems) {
  const std::filesystem::path root = kBenchmarks / "hddl";
  if (!std::filesystem::is_directory(root))
    GTEST_SKIP() << "shared benchmarks not found at " << kBenchmarks;
  const std::vector<std::pair<std::string, std::vector<std::string>>> collections = {
      {"transport-to", {"pfile01", "pfile02", "pfile03", "pfile04", "pfile05"}},
      {"transport-po", {"pfile01", "pfile02", "pfile03", "pfile04", "pfile05"}},
      {"blocksworld-to", {"p01", "p02", "p03", "p04", "p05"}},
      {"rover-po", {"pfile01", "pfile02", "pfile03", "pfile04", "pfile05"}},
  };
  for (const auto& [collection, problems] : collections) {
    for (const std::string& problem : problems) {
      SCOPED_TRACE(collection + "/" + problem);
      bb::PlanningTask task = pddl::read_files(root / collection / "domain.hddl",
                                               root / collection / (problem + ".hddl"));
      blackboard::prepare_hierarchical_task(task);
      const auto begin = std::chrono::steady_clock::now();
      const std::vector<GroundGoal> goals = problem_goals(task);
      const HtnSearchResult result = guides::htn_search(task, task.problem.init, goals);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
      std::size_t steps = 0;
      for (std::uint32_t id : result.sequence)
        if (!blackboard::is_synthetic_action(task.domain, result.nodes[id].index)) ++steps;
      std::cout << collection << "/" << problem << ": outcome " << static_cast<int>(result.outcome)
                << ", " << steps << " steps, " << result.expansions << " expansions, " << seconds
                << " s\n";
      Checker(task, result).check(task.problem.init, goals);
    }
  }
}

}  // namespace
}  // namespace ipem::plugins::testing

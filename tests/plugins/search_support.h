#pragma once
// A small depth-first search over the knowledge sources, for tests only
// (the scheduler is elsewhere): take the first flaw of the first source
// that has one, try its fixes in order, recurse, undo on failure. A flaw a
// source's `ready` test holds back waits while any other flaw can be
// taken; reduce uses it for a precondition that an unexpanded compound
// step possibly before it may still produce for, since its fixes are not
// all known yet (an HTN plan gets no new steps, only expansions). And a
// check of a finished plan by simulation: bind what is still free, order
// the steps, and run the ground actions from the initial state.

#include <map>
#include <set>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "blackboard/method_preconditions.h"
#include "blackboard/plan.h"
#include "blackboard/plan_graph.h"
#include "blackboard/plan_names.h"
#include "blackboard/well_formed.h"
#include "knowledge_sources/plugin_api.h"

namespace ipem::plugins::testing {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;

struct SearchResult {
  bool solved = false;
  std::size_t nodes = 0;             // fixes applied
  std::vector<std::string> defects;  // check_well_formed() failures met on the way
};

// Whether a flaw's fixes are all known now; null means always.
using ReadyTest = bool (*)(const bb::Plan& plan, const ks::Flaw& flaw);

// A precondition that no live compound step possibly before its consumer
// may yet find a producer in: its producers are all in the plan already.
inline bool precondition_ready(const bb::Plan& plan, const ks::Flaw& flaw) {
  for (bb::StepId s : plan.live_steps())
    if (plan.kind(s) == bb::StepKind::kCompound && plan.possibly_before(s, flaw.key[0]))
      return false;
  return true;
}

struct SearchSource {
  const ks::KnowledgeSource* source;
  ReadyTest ready = nullptr;
};

class DepthFirstSearch {
 public:
  DepthFirstSearch(std::vector<SearchSource> sources, int depth_bound, std::size_t node_limit)
      : sources_(std::move(sources)), depth_bound_(depth_bound), node_limit_(node_limit) {}

  SearchResult run(bb::Plan& plan) {
    result_ = {};
    result_.solved = search(plan, depth_bound_);
    return result_;
  }

 private:
  struct Choice {
    const ks::KnowledgeSource* source = nullptr;
    ks::Flaw flaw;
  };

  // The first ready flaw in source order, else the first flaw at all.
  Choice choose(const bb::Plan& plan) const {
    Choice fallback;
    for (const SearchSource& entry : sources_) {
      std::vector<ks::Flaw> flaws;
      entry.source->detect(plan, {0, static_cast<bb::StepId>(plan.step_count())}, flaws);
      for (const ks::Flaw& flaw : flaws) {
        if (entry.ready == nullptr || entry.ready(plan, flaw)) return {entry.source, flaw};
        if (fallback.source == nullptr) fallback = {entry.source, flaw};
      }
    }
    return fallback;
  }

  bool search(bb::Plan& plan, int depth) {
    const Choice choice = choose(plan);
    if (choice.source == nullptr) return true;
    if (depth == 0 || result_.nodes >= node_limit_) return false;
    for (const ks::Fix& fix : choice.source->fixes(plan, choice.flaw)) {
      const std::size_t mark = plan.mark();
      if (choice.source->apply(plan, choice.flaw, fix)) {
        ++result_.nodes;
        const std::vector<std::string> defects = bb::check_well_formed(plan);
        result_.defects.insert(result_.defects.end(), defects.begin(), defects.end());
        if (search(plan, depth - 1)) return true;
      }
      plan.undo_to(mark);
      if (result_.nodes >= node_limit_) return false;
    }
    return false;
  }

  std::vector<SearchSource> sources_;
  int depth_bound_;
  std::size_t node_limit_;
  SearchResult result_;
};

// Binds every free variable of a live step to the first object it may still
// take, orders the live steps (topological_order), and executes them from
// the problem's init: each precondition (and precondition equality) must
// hold when its step runs, deletes apply before adds, the goals must hold
// at END, and no compound step may be left. Returns the problems found
// (empty: the plan is a solution) and the executed ground plan, synthetic
// `__` steps left out. The plan is restored before returning.
struct Simulation {
  std::vector<std::string> problems;
  std::vector<std::string> ground_plan;
};

inline Simulation simulate(bb::Plan& plan) {
  Simulation out;
  const std::size_t mark = plan.mark();
  const bb::Domain& domain = plan.domain();
  for (bb::StepId s : plan.live_steps()) {
    if (plan.kind(s) == bb::StepKind::kCompound)
      out.problems.push_back("compound step s" + std::to_string(s) + " is not expanded");
    if (plan.kind(s) != bb::StepKind::kPrimitive) continue;
    for (bb::VarId arg : plan.args(s)) {
      if (plan.bindings().value(arg)) continue;
      bool bound = false;
      for (bb::ObjectId o : plan.bindings().domain(arg))
        if ((bound = plan.codesignate(arg, o))) break;
      if (!bound)
        out.problems.push_back("an argument of s" + std::to_string(s) + " fits no object");
    }
  }
  const bb::PlanNamer names(plan);
  std::set<bb::GroundAtom> state(plan.problem().init.begin(), plan.problem().init.end());
  auto ground = [&](const bb::PlanLiteral& literal) {
    bb::GroundAtom atom{literal.predicate, {}};
    for (bb::VarId arg : literal.args) atom.args.push_back(plan.bindings().value(arg).value_or(0));
    return atom;
  };
  for (bb::StepId s : bb::topological_order(plan)) {
    if (plan.kind(s) == bb::StepKind::kBegin) continue;
    for (const bb::PlanLiteral& pre : plan.preconditions(s))
      if (state.contains(ground(pre)) != pre.positive)
        out.problems.push_back(names.labelled_step(s) + ": " + names.literal(pre) +
                               " does not hold");
    if (plan.kind(s) != bb::StepKind::kPrimitive) continue;
    const bb::ActionSchema& schema = domain.actions[plan.schema(s)];
    for (const bb::Equality& equality : schema.precondition.equalities) {
      auto value = [&](const bb::Term& term) {
        return term.is_constant() ? term.index
                                  : plan.bindings().value(plan.args(s)[term.index]).value_or(0);
      };
      if ((value(equality.lhs) == value(equality.rhs)) != equality.equal)
        out.problems.push_back(names.labelled_step(s) + ": an equality does not hold");
    }
    for (const bb::PlanLiteral& effect : plan.effects(s))
      if (!effect.positive) state.erase(ground(effect));
    for (const bb::PlanLiteral& effect : plan.effects(s))
      if (effect.positive) state.insert(ground(effect));
    if (!blackboard::is_synthetic_action(domain, plan.schema(s)))
      out.ground_plan.push_back(names.step(s));
  }
  plan.undo_to(mark);
  return out;
}

}  // namespace ipem::plugins::testing

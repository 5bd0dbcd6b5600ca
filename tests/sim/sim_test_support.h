#pragma once
// What the simulator tests share: the project's example tasks, names to ids,
// and replaying observations onto a world.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "blackboard/schema.h"
#include "pddl/reader.h"
#include "sim/effector.h"
#include "sim/settings.h"
#include "sim/world.h"

namespace ipem::sim::testing {

namespace bb = ipem::blackboard;

inline bb::PlanningTask example(const std::string& domain, const std::string& problem) {
  auto root = std::filesystem::path(IPEM_SOURCE_DIR) / "examples" / "domains";
  return pddl::read_files(root / domain, root / problem);
}

inline bb::ObjectId object(const bb::PlanningTask& task, const std::string& name) {
  auto symbol = task.domain.symbols.find(name);
  for (bb::ObjectId i = 0; symbol && i < task.problem.objects.size(); ++i) {
    if (task.problem.objects[i].name == *symbol) return i;
  }
  throw std::invalid_argument("no object " + name);
}

inline bb::ActionId action(const bb::PlanningTask& task, const std::string& name) {
  auto symbol = task.domain.symbols.find(name);
  for (bb::ActionId i = 0; symbol && i < task.domain.actions.size(); ++i) {
    if (task.domain.actions[i].name == *symbol) return i;
  }
  throw std::invalid_argument("no action " + name);
}

// (predicate arg...) by names.
inline bb::GroundAtom atom(const bb::PlanningTask& task, const std::string& predicate,
                           const std::vector<std::string>& args) {
  auto symbol = task.domain.symbols.find(predicate);
  bb::GroundAtom result;
  bool found = false;
  for (bb::PredicateId i = 0; symbol && i < task.domain.predicates.size(); ++i) {
    if (task.domain.predicates[i].name == *symbol) result.predicate = i, found = true;
  }
  if (!found) throw std::invalid_argument("no predicate " + predicate);
  for (const std::string& arg : args) result.args.push_back(object(task, arg));
  return result;
}

inline GroundLiteral add(const bb::GroundAtom& a) { return {a, true}; }
inline GroundLiteral del(const bb::GroundAtom& a) { return {a, false}; }

// A failure rule on the n-th start of `action` or with a probability; GCC
// warns about designated initializers that leave members out.
inline FailureRule nth(bb::ActionId action, std::uint32_t n, FailureRule::Mode mode) {
  FailureRule rule;
  rule.action = action;
  rule.occurrence = n;
  rule.mode = mode;
  return rule;
}
inline FailureRule chance(bb::ActionId action, double p, FailureRule::Mode mode) {
  FailureRule rule;
  rule.action = action;
  rule.probability = p;
  rule.mode = mode;
  return rule;
}

// An action with every argument bound, by names; "" leaves one unbound.
inline GroundAction ground_action(const bb::PlanningTask& task, const std::string& name,
                                  const std::vector<std::string>& args) {
  GroundAction result{action(task, name), {}};
  for (const std::string& arg : args) {
    result.args.push_back(arg.empty() ? std::nullopt
                                      : std::optional<bb::ObjectId>(object(task, arg)));
  }
  return result;
}

// "t kind [#id] what" per observation, for readable expectations.
inline std::string show(const bb::PlanningTask& task, const Observation& o) {
  char time[32];
  std::snprintf(time, sizeof time, "%.2f ", o.time);
  std::string text = time;
  switch (o.kind) {
    case Observation::Kind::kFactAdded:
      text += "+" + describe(task, o.fact);
      break;
    case Observation::Kind::kFactDeleted:
      text += "-" + describe(task, o.fact);
      break;
    case Observation::Kind::kSensed:
      text += "sensed";
      for (bb::ObjectId b : o.bindings) {
        text += " " + task.domain.symbols.name(task.problem.objects[b].name);
      }
      break;
    case Observation::Kind::kFinished:
      text += "finished";
      break;
    case Observation::Kind::kFailed:
      text += "failed: " + o.reason;
      break;
  }
  if (o.execution) text += " #" + std::to_string(*o.execution);
  return text;
}

inline std::vector<std::string> show(const bb::PlanningTask& task,
                                     const std::vector<Observation>& observations) {
  std::vector<std::string> lines;
  for (const Observation& o : observations) lines.push_back(show(task, o));
  return lines;
}

// The problem's init with every fact observation applied in order; checks
// on the way that each one was a real change, as the simulator promises.
inline World replay(const bb::PlanningTask& task, const std::vector<Observation>& observations) {
  World world(task.problem);
  for (const Observation& o : observations) {
    if (o.kind == Observation::Kind::kFactAdded) {
      EXPECT_FALSE(world.holds(o.fact)) << show(task, o);
      world.apply({add(o.fact)});
    } else if (o.kind == Observation::Kind::kFactDeleted) {
      EXPECT_TRUE(world.holds(o.fact)) << show(task, o);
      world.apply({del(o.fact)});
    }
  }
  return world;
}

// The paper's Figure 1 blocks world, which most simulator tests run on.
class Figure1Test : public ::testing::Test {
 protected:
  bb::PlanningTask task_ = example("blocks/domain.pddl", "blocks/figure1.pddl");
  bb::ActionId move_ = action(task_, "move");
  GroundAction move(const char* b, const char* from, const char* to) {
    return ground_action(task_, "move", {b, from, to});
  }
};

inline void append(std::vector<Observation>& to, std::vector<Observation> more) {
  to.insert(to.end(), more.begin(), more.end());
}

}  // namespace ipem::sim::testing

#pragma once
// Building partial plans by hand through Plan's API for the extraction and
// grounding tests: names instead of ids, and steps bound to objects or to
// other steps' variables.

#include <gtest/gtest.h>

#include <string>
#include <variant>
#include <vector>

#include "blackboard/plan.h"

namespace ipem::solution::testing {

// Looks schemas and objects up by name in one plan's task.
class PlanBuilder {
 public:
  explicit PlanBuilder(blackboard::Plan& plan) : plan_(plan) {}

  // An argument: an object's name, an existing node, or a fresh variable.
  using Arg = std::variant<std::string, blackboard::VarId>;

  blackboard::VarId object(const std::string& name) const {
    const blackboard::Problem& problem = plan_.problem();
    for (blackboard::ObjectId o = 0; o < problem.objects.size(); ++o)
      if (plan_.domain().symbols.name(problem.objects[o].name) == name) return o;
    ADD_FAILURE() << "no object " << name;
    return 0;
  }
  template <typename Schemas>
  std::uint32_t index(const Schemas& schemas, const std::string& name) const {
    for (std::uint32_t i = 0; i < schemas.size(); ++i)
      if (plan_.domain().symbols.name(schemas[i].name) == name) return i;
    ADD_FAILURE() << "no schema " << name;
    return 0;
  }

  blackboard::StepId primitive(const std::string& action, const std::vector<Arg>& args) {
    const std::vector<blackboard::VarId> nodes = bind(args);
    const auto step = plan_.add_primitive_step(index(plan_.domain().actions, action), nodes);
    EXPECT_TRUE(step.has_value()) << action;
    return step.value_or(blackboard::kNoStep);
  }
  blackboard::StepId compound(const std::string& task, const std::vector<Arg>& args) {
    const std::vector<blackboard::VarId> nodes = bind(args);
    const auto step = plan_.add_compound_step(index(plan_.domain().tasks, task), nodes);
    EXPECT_TRUE(step.has_value()) << task;
    return step.value_or(blackboard::kNoStep);
  }
  // Expands `step` into `children` (in subtask order), ordered one after the
  // other when `sequence` is set.
  void expand(blackboard::StepId step, const std::string& method,
              const std::vector<blackboard::StepId>& children, bool sequence = true) {
    if (sequence) {
      for (std::size_t i = 1; i < children.size(); ++i) {
        EXPECT_TRUE(plan_.add_order(children[i - 1], children[i]));
      }
    }
    EXPECT_TRUE(plan_.expand(step, index(plan_.domain().methods, method), children)) << method;
  }
  void order(blackboard::StepId before, blackboard::StepId after) {
    EXPECT_TRUE(plan_.add_order(before, after));
  }

 private:
  std::vector<blackboard::VarId> bind(const std::vector<Arg>& args) const {
    std::vector<blackboard::VarId> nodes;
    for (const Arg& arg : args)
      nodes.push_back(std::holds_alternative<std::string>(arg) ? object(std::get<std::string>(arg))
                                                               : std::get<blackboard::VarId>(arg));
    return nodes;
  }

  blackboard::Plan& plan_;
};

inline constexpr blackboard::VarId kFresh = blackboard::kFreshVariable;

}  // namespace ipem::solution::testing

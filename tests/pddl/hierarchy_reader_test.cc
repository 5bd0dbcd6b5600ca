#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "pddl/reader.h"
#include "test_support.h"

namespace ipem::pddl {
namespace {

namespace bb = ipem::blackboard;
using testing::domain_error;
using testing::example;
using testing::name_of;
using T = bb::Term;
using Orderings = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

bb::TaskCall compound(std::uint32_t task, std::vector<T> args) {
  return {bb::TaskCall::Kind::kCompound, task, std::move(args)};
}
bb::TaskCall primitive(std::uint32_t action, std::vector<T> args) {
  return {bb::TaskCall::Kind::kPrimitive, action, std::move(args)};
}

std::vector<std::string> ids(const bb::Domain& d, const bb::TaskNetwork& n) {
  std::vector<std::string> out;
  for (const auto& s : n.subtasks) out.push_back(name_of(d, s.id));
  return out;
}

TEST(HierarchyReader, ReadsTheTransportExample) {
  const bb::PlanningTask task =
      read_files(example("transport/domain.hddl"), example("transport/two-packages.hddl"));
  const bb::Domain& d = task.domain;
  ASSERT_EQ(d.tasks.size(), 2u);
  EXPECT_EQ(name_of(d, d.tasks[1].name), "get-to");
  EXPECT_EQ(d.tasks[0].methods, std::vector<bb::MethodId>{0});
  EXPECT_EQ(d.tasks[1].methods, (std::vector<bb::MethodId>{1, 2, 3}));
  EXPECT_TRUE(d.is_hierarchical());

  // m-deliver: (?p ?from ?to ?t); actions are drive, pick-up, drop.
  const bb::Method& deliver = d.methods[0];
  EXPECT_EQ(name_of(d, deliver.name), "m-deliver");
  EXPECT_EQ(deliver.task, compound(0, {T::parameter(0), T::parameter(2)}));
  ASSERT_EQ(deliver.precondition.literals.size(), 1u);
  EXPECT_EQ(ids(d, deliver.network),
            (std::vector<std::string>{"reach", "load", "carry", "unload"}));
  EXPECT_EQ(deliver.network.subtasks[0].call, compound(1, {T::parameter(3), T::parameter(1)}));
  EXPECT_EQ(deliver.network.subtasks[1].call,
            primitive(1, {T::parameter(3), T::parameter(1), T::parameter(0)}));
  EXPECT_EQ(deliver.network.subtasks[3].call,
            primitive(2, {T::parameter(3), T::parameter(2), T::parameter(0)}));
  EXPECT_EQ(deliver.network.orderings, (Orderings{{0, 1}, {1, 2}, {2, 3}}));
  EXPECT_EQ(deliver.network.constraints,
            (std::vector<bb::Equality>{{T::parameter(1), T::parameter(2), false}}));
  EXPECT_TRUE(deliver.network.parameters.empty());

  EXPECT_TRUE(d.methods[1].network.subtasks.empty());  // `:subtasks ()`
  // A single unnamed subtask, and an ordered pair without ids.
  EXPECT_EQ(ids(d, d.methods[2].network), std::vector<std::string>{"_1"});
  EXPECT_EQ(ids(d, d.methods[3].network), (std::vector<std::string>{"_1", "_2"}));
  EXPECT_EQ(d.methods[3].network.orderings, (Orderings{{0, 1}}));
  EXPECT_EQ(d.methods[3].network.constraints.size(), 2u);

  const bb::Problem& p = task.problem;
  EXPECT_TRUE(p.has_htn);
  EXPECT_FALSE(p.has_goal);
  ASSERT_EQ(p.htn.parameters.size(), 1u);
  EXPECT_EQ(name_of(d, p.htn.parameters[0].name), "t");
  EXPECT_EQ(ids(d, p.htn), (std::vector<std::string>{"first", "second", "park"}));
  EXPECT_EQ(p.htn.subtasks[2].call, compound(1, {T::parameter(0), T::constant(0)}));
  EXPECT_EQ(p.htn.orderings, (Orderings{{0, 1}, {1, 2}}));
  EXPECT_TRUE(p.htn.constraints.empty());
}

TEST(HierarchyReader, ReadsTheDinnerExampleWithItsIvarAction) {
  const bb::PlanningTask task =
      read_files(example("dinner/domain.hddl"), example("dinner/sandy.hddl"));
  const bb::Domain& d = task.domain;
  ASSERT_EQ(name_of(d, d.actions[0].name), "ask");
  EXPECT_EQ(d.actions[0].ivars, std::vector<std::uint32_t>{1});
  for (std::size_t a = 1; a < d.actions.size(); ++a) EXPECT_TRUE(d.actions[a].ivars.empty());

  const bb::Method& dinner = d.methods[0];
  EXPECT_EQ(dinner.network.subtasks[0].call, primitive(0, {T::parameter(0), T::parameter(1)}));
  EXPECT_EQ(dinner.network.subtasks[1].call, compound(1, {T::parameter(1)}));
  EXPECT_EQ(dinner.network.orderings, (Orderings{{0, 2}, {1, 2}}));
  // (get fondue): the method's task binds ?meal to the constant fondue.
  EXPECT_EQ(d.methods[1].task, compound(1, {T::constant(0)}));
  EXPECT_EQ(d.tasks[1].methods, (std::vector<bb::MethodId>{1, 2, 3}));

  const bb::Problem& p = task.problem;
  EXPECT_TRUE(p.has_htn && p.has_goal);
  EXPECT_TRUE(p.htn.parameters.empty());
  ASSERT_EQ(p.goal.literals.size(), 1u);
}

constexpr const char* kSmall = R"(
  (define (domain h) (:requirements :hierarchy)
    (:predicates (p))
    (:task top :parameters ())
    (:action a :parameters () :effect (p))
    (:action b :parameters () :effect (not (p)))
    %s)
)";

std::string small_domain(const std::string& methods) {
  std::string text = kSmall;
  text.replace(text.find("%s"), 2, methods);
  return text;
}

TEST(HierarchyReader, GeneratedIdsNeverClashWithWrittenOnes) {
  const bb::Domain d =
      read_domain(small_domain("(:method m :parameters () :task (top) :tasks (and (_2 (a)) (b)))"));
  EXPECT_EQ(ids(d, d.methods[0].network), (std::vector<std::string>{"_2", "__2"}));
}

TEST(HierarchyReader, AcceptsSynonymsInfixOrderingAndDuplicateEdges) {
  const bb::Domain d =
      read_domain(small_domain("(:method m :parameters () :task (top)"
                               "  :ordered-tasks (and (x (a)) (y (b)) (z (top)))"
                               "  :order (and (x < y) (< y z) (< x z)))"));
  EXPECT_EQ(d.methods[0].network.orderings, (Orderings{{0, 1}, {1, 2}, {0, 2}}));
  EXPECT_EQ(d.methods[0].network.subtasks[2].call, compound(0, {}));
}

TEST(HierarchyReader, AMethodDecomposesACompoundTaskOnly) {
  EXPECT_EQ(domain_error(small_domain("(:method m :parameters () :task (a) :subtasks ())")),
            "d.pddl:7:38: 'a' is an action, not a compound task");
  EXPECT_EQ(domain_error(small_domain("(:method m :parameters () :subtasks (a))")),
            "d.pddl:7:31: expected ':task', found ':subtasks'");
}

TEST(HierarchyReader, NamesTheCycleOfGeneratedIds) {
  EXPECT_EQ(domain_error(small_domain("(:method m :parameters () :task (top)"
                                      " :ordered-subtasks (and (a) (x (b))) :ordering (< x _1))")),
            "d.pddl:7:94: undefined task id '_1'");
  EXPECT_EQ(
      domain_error(small_domain("(:method m :parameters () :task (top)"
                                " :ordered-subtasks (and (w (a)) (x (b))) :ordering (< x w))")),
      "d.pddl:7:93: cyclic ordering: w < x < w");
}

}  // namespace
}  // namespace ipem::pddl

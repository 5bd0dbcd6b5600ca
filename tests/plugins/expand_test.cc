// expand on the HTN examples: the synthetic method-precondition actions,
// which methods fit a compound step, and what an expansion adds.

#include <gtest/gtest.h>

#include "blackboard/well_formed.h"
#include "knowledge_sources/guard.h"
#include "tests/plugins/plugin_test_support.h"

namespace ipem::plugins::testing {
namespace {

using expand::kMethod;

TEST(PrepareHierarchicalTask, AddsOneCheckingActionPerMethodWithAPrecondition) {
  bb::PlanningTask task =
      pddl::read_files(example("transport/domain.hddl"), example("transport/two-packages.hddl"));
  const std::size_t declared = task.domain.actions.size();
  EXPECT_FALSE(blackboard::method_precondition_action(task.domain, method(task, "m-deliver")));
  EXPECT_EQ(blackboard::prepare_hierarchical_task(task), 4u);
  EXPECT_EQ(blackboard::prepare_hierarchical_task(task), 0u);  // once only
  ASSERT_EQ(task.domain.actions.size(), declared + 4);
  for (const char* name : {"m-deliver", "m-already-there", "m-drive", "m-drive-via"}) {
    const bb::MethodId m = method(task, name);
    const std::optional<bb::ActionId> check =
        blackboard::method_precondition_action(task.domain, m);
    ASSERT_TRUE(check) << name;
    const bb::ActionSchema& schema = task.domain.actions[*check];
    EXPECT_EQ(task.domain.symbols.name(schema.name), std::string("__method_precondition_") + name);
    EXPECT_EQ(schema.parameters.size(), task.domain.methods[m].parameters.size());
    EXPECT_EQ(schema.precondition.literals, task.domain.methods[m].precondition.literals);
    EXPECT_TRUE(schema.effects.empty());
    EXPECT_TRUE(blackboard::is_synthetic_action(task.domain, *check));
  }
  EXPECT_FALSE(blackboard::is_synthetic_action(task.domain, action(task, "drive")));
  EXPECT_TRUE(blackboard::is_synthetic_name("__anything"));
  EXPECT_FALSE(blackboard::is_synthetic_name("drive"));

  // Dinner's m-dinner-with has no precondition, so it gets no action.
  bb::PlanningTask dinner =
      pddl::read_files(example("dinner/domain.hddl"), example("dinner/sandy.hddl"));
  EXPECT_EQ(blackboard::prepare_hierarchical_task(dinner), 3u);
  EXPECT_FALSE(
      blackboard::method_precondition_action(dinner.domain, method(dinner, "m-dinner-with")));
}

// The network: s2 deliver(crate, harbour) < s3 deliver(barrel, depot) <
// s4 get-to(?t, depot).
class ExpandTransport : public ::testing::Test {
 protected:
  bb::PlanningTask task_ = read_example("transport/domain.hddl", "transport/two-packages.hddl");
  bb::Plan plan_{task_};
  std::unique_ptr<ks::KnowledgeSource> expand_ = make_expand();
};

TEST_F(ExpandTransport, InfoDeclaresTheFlawClassAndFixKind) {
  const ks::KnowledgeSourceInfo& info = expand_->info();
  EXPECT_EQ(info.name, "expand");
  EXPECT_EQ(info.flaw_class, "unexpanded-action");
  EXPECT_EQ(info.fix_kinds, std::vector<std::string>{"method"});
  EXPECT_TRUE(info.options.empty());
  EXPECT_TRUE(bb::mask_contains(info.triggers, bb::EventKind::kStepExpanded));
}

TEST_F(ExpandTransport, EveryNetworkTaskIsAFlawWithItsFittingMethods) {
  EXPECT_EQ(detect_all(*expand_, plan_), (std::vector<ks::Flaw>{flaw(2), flaw(3), flaw(4)}));
  for (bb::StepId block : {1u, 2u, 5u})
    EXPECT_EQ(detect_split(*expand_, plan_, block), detect_all(*expand_, plan_));
  EXPECT_EQ(expand_->describe(plan_, flaw(4)), "unexpanded action s4 get-to(?x6, depot)");
  const std::vector<ks::Fix> deliver = expand_->fixes(plan_, flaw(2));
  ASSERT_EQ(summarize(deliver, 1), (FixSummary{{kMethod, method(task_, "m-deliver")}}));
  EXPECT_EQ(deliver[0].cost, 4);
  const std::vector<ks::Fix> get_to = expand_->fixes(plan_, flaw(4));
  ASSERT_EQ(summarize(get_to, 1), (FixSummary{{kMethod, method(task_, "m-already-there")},
                                              {kMethod, method(task_, "m-drive")},
                                              {kMethod, method(task_, "m-drive-via")}}));
  EXPECT_EQ(get_to[0].cost, 0);
  EXPECT_EQ(get_to[2].cost, 2);
}

TEST_F(ExpandTransport, AMethodBecomesItsSubtasksAfterItsPrecondition) {
  const ks::Flaw deliver = flaw(2);
  const std::vector<ks::Fix> fixes = expand_->fixes(plan_, deliver);
  const std::string before = plan_.dump();
  const std::size_t mark = plan_.mark();
  ASSERT_TRUE(expand_->apply(plan_, deliver, fixes[0]));
  // Method variables ?p ?from ?to ?t are ?x13-?x16; s9 checks at(crate, ?from)
  // before the children, which inherit the compound's s2 < s3.
  EXPECT_EQ(
      plan_.dump(),
      "steps\n"
      "  s0 BEGIN begin executing\n"
      "  s1 END end unexecuted\n"
      "  s2 deliver(crate, harbour) compound unexecuted expanded by m-deliver into s5 s6 s7 s8\n"
      "  s3 deliver(barrel, depot) compound unexecuted\n"
      "  s4 get-to(?x6, depot) compound unexecuted\n"
      "  s5 get-to(?x16, ?x14) compound unexecuted child of s2\n"
      "  s6 pick-up(?x16, ?x14, crate) primitive unexecuted child of s2\n"
      "  s7 get-to(?x16, harbour) compound unexecuted child of s2\n"
      "  s8 drop(?x16, harbour, crate) primitive unexecuted child of s2\n"
      "  s9 __method_precondition_m-deliver(crate, ?x14, harbour, ?x16) primitive unexecuted\n"
      "orders\n"
      "  s0 < s1\n"
      "  s0 < s3\n"
      "  s0 < s4\n"
      "  s0 < s5\n"
      "  s0 < s6\n"
      "  s0 < s7\n"
      "  s0 < s8\n"
      "  s0 < s9\n"
      "  s3 < s1\n"
      "  s3 < s4\n"
      "  s4 < s1\n"
      "  s5 < s1\n"
      "  s5 < s3\n"
      "  s5 < s6\n"
      "  s6 < s1\n"
      "  s6 < s3\n"
      "  s6 < s7\n"
      "  s7 < s1\n"
      "  s7 < s3\n"
      "  s7 < s8\n"
      "  s8 < s1\n"
      "  s8 < s3\n"
      "  s9 < s1\n"
      "  s9 < s5\n"
      "  s9 < s6\n"
      "  s9 < s7\n"
      "  s9 < s8\n"
      "classes\n"
      "  depot: depot ?x10 ?x12 | domain depot\n"
      "  harbour: harbour ?x8 ?x15 ?x23 ?x25 ?x29 | domain harbour\n"
      "  crate: crate ?x7 ?x13 ?x21 ?x26 ?x27 | domain crate\n"
      "  barrel: barrel ?x9 | domain barrel\n"
      "  ?x6: ?x6 ?x11 | domain truck1\n"
      "  ?x14: ?x14 ?x18 ?x20 ?x28 | domain depot market\n"
      "  ?x16: ?x16 ?x17 ?x19 ?x22 ?x24 ?x30 | domain truck1\n"
      "constraints\n"
      "  ?x7 = crate by step s2\n"
      "  ?x8 = harbour by step s2\n"
      "  ?x9 = barrel by step s3\n"
      "  ?x10 = depot by step s3\n"
      "  ?x11 = ?x6 by step s4\n"
      "  ?x12 = depot by step s4\n"
      "  ?x13 = ?x7 by step s2\n"
      "  ?x15 = ?x8 by step s2\n"
      "  ?x14 != ?x15 by step s2\n"
      "  ?x17 = ?x16 by step s5\n"
      "  ?x18 = ?x14 by step s5\n"
      "  ?x19 = ?x16 by step s6\n"
      "  ?x20 = ?x14 by step s6\n"
      "  ?x21 = ?x13 by step s6\n"
      "  ?x22 = ?x16 by step s7\n"
      "  ?x23 = ?x15 by step s7\n"
      "  ?x24 = ?x16 by step s8\n"
      "  ?x25 = ?x15 by step s8\n"
      "  ?x26 = ?x13 by step s8\n"
      "  ?x27 = ?x13 by step s9\n"
      "  ?x28 = ?x14 by step s9\n"
      "  ?x29 = ?x15 by step s9\n"
      "  ?x30 = ?x16 by step s9\n"
      "ranges\n"
      "cwd\n"
      "  f0 road(depot, market)\n"
      "  f1 road(market, depot)\n"
      "  f2 road(market, harbour)\n"
      "  f3 road(harbour, market)\n"
      "  f4 at(truck1, depot)\n"
      "  f5 empty(truck1)\n"
      "  f6 at(crate, depot)\n"
      "  f7 at(barrel, market)\n"
      "network\n"
      "  variables ?x6\n"
      "  steps s2 s3 s4\n");
  EXPECT_TRUE(bb::check_well_formed(plan_).empty());
  EXPECT_EQ(detect_all(*expand_, plan_),
            (std::vector<ks::Flaw>{flaw(3), flaw(4), flaw(5), flaw(7)}));
  EXPECT_FALSE(expand_->apply(plan_, deliver, fixes[0]));  // expanded already
  plan_.undo_to(mark);
  EXPECT_EQ(plan_.dump(), before);
}

TEST_F(ExpandTransport, AMethodWithoutSubtasksLeavesItsCheckInTheCompoundsPlace) {
  const ks::Flaw park = flaw(4);  // get-to(?t, depot), after s3
  const std::vector<ks::Fix> fixes = expand_->fixes(plan_, park);
  ASSERT_EQ(fixes[0].data[0], method(task_, "m-already-there"));
  ASSERT_TRUE(expand_->apply(plan_, park, fixes[0]));
  const bb::StepId check = static_cast<bb::StepId>(plan_.step_count() - 1);
  EXPECT_EQ(plan_.step_name(check), "__method_precondition_m-already-there(?x6, depot)");
  EXPECT_TRUE(plan_.children(4).empty());
  EXPECT_TRUE(plan_.expanded(4));
  EXPECT_TRUE(plan_.orders().has_edge(3, check));
  EXPECT_TRUE(plan_.necessarily_before(check, bb::kEndStep));
  EXPECT_TRUE(
      plan_.bindings().necessarily_codesignate(plan_.args(check)[0], plan_.network_variables()[0]));
  EXPECT_TRUE(bb::check_well_formed(plan_).empty());
  EXPECT_EQ(detect_all(*expand_, plan_), (std::vector<ks::Flaw>{flaw(2), flaw(3)}));
}

TEST_F(ExpandTransport, WithoutPreparationAMethodPreconditionIsAHostBug) {
  const bb::PlanningTask bare =
      pddl::read_files(example("transport/domain.hddl"), example("transport/two-packages.hddl"));
  bb::Plan plan(bare);
  const ks::GuardedKnowledgeSource guarded(
      std::shared_ptr<const ks::KnowledgeSource>(make_expand()), "ipem-expand", 0);
  const ks::Flaw deliver = flaw(2);
  const ks::FixesOutcome fixes = guarded.fixes(plan, deliver);
  ASSERT_EQ(fixes.fixes.size(), 1u);
  const std::string before = plan.dump();
  const ks::ApplyOutcome outcome = guarded.apply(plan, deliver, fixes.fixes[0]);
  EXPECT_EQ(outcome.status, ks::ApplyStatus::kFailed);
  ASSERT_TRUE(outcome.failure);
  EXPECT_NE(outcome.failure->what.find("call prepare_hierarchical_task"), std::string::npos)
      << outcome.failure->what;
  EXPECT_EQ(plan.dump(), before);
}

TEST(ExpandDinner, MethodsWaitForTheIvarTheyWouldBind) {
  const bb::PlanningTask task = read_example("dinner/domain.hddl", "dinner/sandy.hddl");
  bb::Plan plan(task);
  const auto expand = make_expand();
  const ks::Flaw dinner = flaw(2);  // dinner-with(sandy)
  const std::vector<ks::Fix> fixes = expand->fixes(plan, dinner);
  ASSERT_EQ(summarize(fixes, 1), (FixSummary{{kMethod, method(task, "m-dinner-with")}}));
  ASSERT_TRUE(expand->apply(plan, dinner, fixes[0]));
  ASSERT_EQ(plan.children(2).size(), 3u);
  const bb::StepId ask = plan.children(2)[0];
  const bb::StepId get = plan.children(2)[1];
  EXPECT_EQ(plan.step_name(ask), "ask(sandy, ?x10)");
  EXPECT_TRUE(plan.bindings().is_ivar(plan.args(get)[0]));
  // (get fondue), (get pizza), (get sushi) would bind what only asking
  // tells, so none fits yet.
  EXPECT_TRUE(expand->fixes(plan, flaw(get)).empty());
  // The flaw stays on the agenda, unfixable until the answer comes back.
  EXPECT_EQ(detect_all(*expand, plan), std::vector<ks::Flaw>{flaw(get)});
  EXPECT_TRUE(bb::check_well_formed(plan).empty());
}

}  // namespace
}  // namespace ipem::plugins::testing

// The template's own tests: twin-steps on a plan made for it, through its
// static library, and the conformance kit's checks on the module ipem loads
// (TWIN_STEPS_MODULE), one GoogleTest test per check.

#include <gtest/gtest.h>

#include <exception>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "blackboard/plan.h"
#include "conformance/gtest.h"
#include "knowledge_sources/plugin_api.h"
#include "pddl/reader.h"
#include "twin_steps.h"

namespace {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;

constexpr std::string_view kDomain = R"(
(define (domain lamps)
  (:requirements :strips)
  (:predicates (lit ?l) (dark ?l))
  (:action switch-on :parameters (?l)
    :precondition (dark ?l) :effect (and (lit ?l) (not (dark ?l))))))";

constexpr std::string_view kProblem = R"(
(define (problem two-lamps) (:domain lamps)
  (:objects a b)
  (:init (dark a) (dark b))
  (:goal (and (lit a) (lit b)))))";

std::unique_ptr<ks::KnowledgeSource> twin_steps_source(const std::vector<std::string>& settings) {
  const ks::KnowledgeSourceInfo info = twin_steps::twin_steps_info();
  return twin_steps::twin_steps_factory()(
      ks::OptionValues::parse("knowledge source 'twin-steps'", info.options, settings));
}

std::vector<ks::Flaw> detect_all(const ks::KnowledgeSource& source, const bb::Plan& plan) {
  std::vector<ks::Flaw> flaws;
  source.detect(plan, {0, static_cast<bb::StepId>(plan.step_count())}, flaws);
  return flaws;
}

TEST(TwinSteps, OrdersTwoUnorderedTwinStepsOneWayOrTheOther) {
  const bb::PlanningTask task = ipem::pddl::read_strings(kDomain, kProblem);
  bb::Plan plan(task);
  // Constants come first among the binding nodes: node 0 is object a. Both
  // steps switch on lamp a, and nothing orders them: twins.
  const std::vector<bb::VarId> lamp_a = {0};
  const std::optional<bb::StepId> first = plan.add_primitive_step(0, lamp_a);
  const std::optional<bb::StepId> second = plan.add_primitive_step(0, lamp_a);
  ASSERT_TRUE(first && second);
  const std::unique_ptr<ks::KnowledgeSource> source = twin_steps_source({});
  EXPECT_EQ(source->info().flaw_class, "unordered-twin-steps");

  const std::vector<ks::Flaw> flaws = detect_all(*source, plan);
  ASSERT_EQ(flaws.size(), 1u);
  const ks::Flaw flaw = flaws[0];
  EXPECT_EQ(flaw.key[0], *first);
  EXPECT_EQ(flaw.key[1], *second);

  const std::vector<ks::Fix> fixes = source->fixes(plan, flaw);
  ASSERT_EQ(fixes.size(), 2u);
  EXPECT_EQ(fixes[0].kind, twin_steps::kFirstBeforeSecond);
  EXPECT_EQ(fixes[1].kind, twin_steps::kSecondBeforeFirst);
  const std::size_t mark = plan.mark();
  for (const ks::Fix& fix : fixes) {
    ASSERT_TRUE(source->apply(plan, flaw, fix));
    const bool first_first = fix.kind == twin_steps::kFirstBeforeSecond;
    EXPECT_TRUE(first_first ? plan.necessarily_before(*first, *second)
                            : plan.necessarily_before(*second, *first));
    EXPECT_TRUE(detect_all(*source, plan).empty()) << "ordered twins are no flaw";
    plan.undo_to(mark);
  }

  // A step on lamp a and one on a lamp not chosen yet (a fresh variable,
  // a or b) are twins only with match=same-action.
  bb::Plan other(task);
  other.add_primitive_step(0, lamp_a);
  other.add_primitive_step(0);
  EXPECT_TRUE(detect_all(*source, other).empty());
  EXPECT_EQ(detect_all(*twin_steps_source({"match=same-action"}), other).size(), 1u);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  try {
    // Conformance_ipem_template_twin_steps.twin_steps_<check>
    ipem::conformance::register_tests(TWIN_STEPS_MODULE);
  } catch (const std::exception& e) {  // not a plugin: the message says why
    std::cerr << e.what() << '\n';
    return 2;
  }
  return RUN_ALL_TESTS();
}

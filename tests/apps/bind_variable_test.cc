// The worked example of docs/writing-a-plugin.md, bind-variable
// (examples/plugins/bind-variable), linked statically: which variables it
// reports, where it anchors them, its fixes and their undo.

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "blackboard/plan.h"
#include "examples/plugins/bind-variable/bind_variable.h"
#include "knowledge_sources/plugin_api.h"
#include "pddl/reader.h"

namespace ipem::examples_test {
namespace {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;

// tag ?i with some label ?l: (ready ?i) mentions ?i, nothing mentions ?l.
constexpr std::string_view kDomain = R"(
(define (domain tag) (:requirements :strips :typing) (:types item label)
  (:predicates (ready ?i - item) (tagged ?i - item) (used ?l - label))
  (:action tag :parameters (?i - item ?l - label)
    :precondition (ready ?i) :effect (and (tagged ?i) (used ?l)))))";
constexpr std::string_view kProblem = R"(
(define (problem two) (:domain tag) (:objects a b - item red blue - label)
  (:init (ready a) (ready b)) (:goal (and (tagged a) (tagged b)))))";

std::unique_ptr<ks::KnowledgeSource> make_bind(std::vector<std::string> settings = {}) {
  const ks::KnowledgeSourceInfo info = bind_variable::bind_variable_info();
  return bind_variable::bind_variable_factory()(
      ks::OptionValues::parse(info.name, info.options, settings));
}

std::vector<ks::Flaw> detect(const ks::KnowledgeSource& source, const bb::Plan& plan,
                             ks::StepRange steps) {
  std::vector<ks::Flaw> flaws;
  source.detect(plan, steps, flaws);
  return flaws;
}

std::vector<ks::Flaw> detect_all(const ks::KnowledgeSource& source, const bb::Plan& plan) {
  return detect(source, plan, {0, static_cast<bb::StepId>(plan.step_count())});
}

ks::Flaw flaw(bb::StepId step, std::uint32_t argument) { return ks::Flaw{0, {step, argument}}; }

class BindVariable : public ::testing::Test {
 protected:
  bb::ObjectId object(std::string_view name) const {
    for (bb::ObjectId o = 0; o < task_.problem.objects.size(); ++o)
      if (task_.domain.symbols.name(task_.problem.objects[o].name) == name) return o;
    throw std::invalid_argument(std::string(name));
  }
  bb::StepId add_tag() { return *plan_.add_primitive_step(0); }
  // BEGIN's (ready `item`) supports the step's precondition, binding ?i.
  void link_ready(bb::StepId step, std::string_view item) {
    const bb::GroundAtom ready{0, {object(item)}};
    ASSERT_TRUE(plan_.add_range(bb::kBeginStep, *plan_.find_cwd_fact(ready), step, 0));
  }

  bb::PlanningTask task_ = pddl::read_strings(kDomain, kProblem, "tag.pddl", "two.pddl");
  bb::Plan plan_{task_};
  std::unique_ptr<ks::KnowledgeSource> bind_ = make_bind();
};

TEST_F(BindVariable, ReportsOnlyWhatNoUnsupportedPreconditionMentions) {
  const bb::StepId tag = add_tag();
  // ?i is in (ready ?i), still unsupported: reduce will bind it. ?l is in
  // no precondition at all.
  EXPECT_EQ(detect_all(*bind_, plan_), std::vector<ks::Flaw>{flaw(tag, 1)});
  link_ready(tag, "a");  // binds ?i to a
  EXPECT_EQ(detect_all(*bind_, plan_), std::vector<ks::Flaw>{flaw(tag, 1)});
  EXPECT_EQ(bind_->describe(plan_, flaw(tag, 1)).rfind("unbound variable: argument 2 of s", 0), 0u)
      << bind_->describe(plan_, flaw(tag, 1));
}

TEST_F(BindVariable, EachObjectIsAFixAndUndoRestoresThePlan) {
  const bb::StepId tag = add_tag();
  link_ready(tag, "a");
  const std::vector<ks::Fix> fixes = bind_->fixes(plan_, flaw(tag, 1));
  ASSERT_EQ(fixes.size(), 2u);  // red and blue, ascending
  EXPECT_EQ(fixes[0].data[0], object("red"));
  EXPECT_EQ(fixes[1].data[0], object("blue"));
  EXPECT_TRUE(fixes[0].backtrackable);
  const std::string before = plan_.dump();
  const std::size_t mark = plan_.mark();
  ASSERT_TRUE(bind_->apply(plan_, flaw(tag, 1), fixes[1]));
  EXPECT_EQ(plan_.bindings().value(plan_.args(tag)[1]), object("blue"));
  EXPECT_TRUE(detect_all(*bind_, plan_).empty());
  EXPECT_FALSE(bind_->apply(plan_, flaw(tag, 1), fixes[0]));  // the flaw is gone
  plan_.undo_to(mark);
  EXPECT_EQ(plan_.dump(), before);
  EXPECT_EQ(make_bind({"values=first"})->fixes(plan_, flaw(tag, 1)).size(), 1u);
}

TEST_F(BindVariable, AClassSharedByTwoStepsIsReportedOnceAtTheFirst) {
  const bb::StepId first = add_tag();
  const bb::StepId second = add_tag();
  ASSERT_TRUE(plan_.codesignate(plan_.args(first)[1], plan_.args(second)[1]));
  const std::vector<ks::Flaw> all = detect_all(*bind_, plan_);
  EXPECT_EQ(all, std::vector<ks::Flaw>{flaw(first, 1)});
  // A block of steps that holds only the second finds nothing: the anchor
  // does not depend on how detection is split.
  EXPECT_TRUE(detect(*bind_, plan_, {second, second + 1}).empty());
  EXPECT_EQ(detect(*bind_, plan_, {first, first + 1}), all);
}

TEST_F(BindVariable, ExecutedStepsAndBoundVariablesAreLeftAlone) {
  const bb::StepId tag = add_tag();
  link_ready(tag, "b");
  ASSERT_TRUE(plan_.codesignate(plan_.args(tag)[1], object("red")));
  EXPECT_TRUE(detect_all(*bind_, plan_).empty());
  const bb::StepId other = add_tag();
  ASSERT_TRUE(plan_.set_step_state(other, bb::StepState::kExecuting));
  EXPECT_TRUE(detect_all(*bind_, plan_).empty());
}

}  // namespace
}  // namespace ipem::examples_test

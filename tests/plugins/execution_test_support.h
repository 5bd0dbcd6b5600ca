#pragma once
// What the tests of the execution and monitoring knowledge sources (paper
// 3.3) share besides plugin_test_support.h: instances of the five, the world
// simulated by CWD edits, and the checks every fix must pass.

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "blackboard/well_formed.h"
#include "plugins/excise_range/excise_range.h"
#include "plugins/excise_redundant/excise_redundant.h"
#include "plugins/excise_timed_out/excise_timed_out.h"
#include "plugins/execute/execute.h"
#include "plugins/extend_range/extend_range.h"
#include "tests/plugins/plugin_test_support.h"

namespace ipem::plugins::testing {

inline std::unique_ptr<ks::KnowledgeSource> make_excise_range() {
  return make_source(excise_range::excise_range_info(), excise_range::excise_range_factory(), {});
}
inline std::unique_ptr<ks::KnowledgeSource> make_execute(
    const std::vector<std::string>& settings = {}) {
  return make_source(execute::execute_info(), execute::execute_factory(), settings);
}
inline std::unique_ptr<ks::KnowledgeSource> make_excise_timed_out() {
  return make_source(excise_timed_out::excise_timed_out_info(),
                     excise_timed_out::excise_timed_out_factory(), {});
}
inline std::unique_ptr<ks::KnowledgeSource> make_extend_range(
    const std::vector<std::string>& settings = {}) {
  return make_source(extend_range::extend_range_info(), extend_range::extend_range_factory(),
                     settings);
}
inline std::unique_ptr<ks::KnowledgeSource> make_excise_redundant() {
  return make_source(excise_redundant::excise_redundant_info(),
                     excise_redundant::excise_redundant_factory(), {});
}

inline bb::GroundAtom atom(const bb::PlanningTask& task, const std::string& predicate_name,
                           const std::vector<std::string>& args) {
  bb::GroundAtom out{predicate(task, predicate_name), {}};
  for (const std::string& arg : args) out.args.push_back(object(task, arg));
  return out;
}

// move(block, from, to) of the blocks domain, its arguments bound.
inline bb::StepId add_move(bb::Plan& plan, const std::string& block, const std::string& from,
                           const std::string& to) {
  const bb::PlanningTask& task = plan.task();
  const std::vector<bb::VarId> args = {object(task, block), object(task, from), object(task, to)};
  const std::optional<bb::StepId> step = plan.add_primitive_step(action(task, "move"), args);
  EXPECT_TRUE(step) << block << " " << from << " " << to;
  return step.value_or(bb::kNoStep);
}

// Links each positive precondition of `step` (its arguments bound) to the
// CWD fact that holds it, in precondition order; returns the ranges.
inline std::vector<bb::RangeId> link_to_world(bb::Plan& plan, bb::StepId step) {
  std::vector<bb::RangeId> ranges;
  const std::span<const bb::PlanLiteral> preconditions = plan.preconditions(step);
  for (std::uint32_t i = 0; i < preconditions.size(); ++i) {
    if (!preconditions[i].positive) continue;
    bb::GroundAtom ground{preconditions[i].predicate, {}};
    for (bb::VarId arg : preconditions[i].args)
      ground.args.push_back(plan.bindings().value(arg).value_or(0));
    const std::optional<bb::CwdFactId> fact = plan.find_cwd_fact(ground);
    EXPECT_TRUE(fact) << "precondition " << i << " of " << plan.step_name(step);
    if (!fact) continue;
    const std::optional<bb::RangeId> range = plan.add_range(bb::kBeginStep, *fact, step, i);
    EXPECT_TRUE(range) << "precondition " << i << " of " << plan.step_name(step);
    if (range) ranges.push_back(*range);
  }
  return ranges;
}

// The world changing under the plan, as the executive reports it.
inline void world_adds(bb::Plan& plan, const std::string& predicate_name,
                       const std::vector<std::string>& args) {
  ASSERT_TRUE(plan.add_cwd_fact(atom(plan.task(), predicate_name, args))) << predicate_name;
}
inline void world_removes(bb::Plan& plan, const std::string& predicate_name,
                          const std::vector<std::string>& args) {
  ASSERT_TRUE(plan.remove_cwd_fact(atom(plan.task(), predicate_name, args))) << predicate_name;
}

inline bool well_formed(const bb::Plan& plan) {
  const std::vector<std::string> defects = bb::check_well_formed(plan);
  for (const std::string& defect : defects) ADD_FAILURE() << defect;
  return defects.empty();
}

// Detection over every block size up to past the last step gives what one
// call gives: each flaw is anchored at exactly one step.
inline void expect_split_detection_agrees(const ks::KnowledgeSource& source, const bb::Plan& plan) {
  const std::vector<ks::Flaw> all = detect_all(source, plan);
  for (bb::StepId block = 1; block <= plan.step_count() + 1; ++block)
    EXPECT_EQ(detect_split(source, plan, block), all) << "block " << block;
}

// Applies `fix` under a mark, checks the plan stays well-formed, runs
// `after` on the changed plan, then undoes and checks the dump is back.
template <typename After>
void apply_and_undo(const ks::KnowledgeSource& source, bb::Plan& plan, const ks::Flaw& flaw,
                    const ks::Fix& fix, After after) {
  const std::string before = plan.dump();
  const std::size_t mark = plan.mark();
  ASSERT_TRUE(source.apply(plan, flaw, fix)) << source.describe(plan, flaw);
  EXPECT_TRUE(well_formed(plan)) << plan.dump();
  after();
  plan.undo_to(mark);
  EXPECT_EQ(plan.dump(), before);
}

}  // namespace ipem::plugins::testing

// reduce on negative preconditions: BEGIN's support under the closed world,
// with the choices a fact with several open argument positions forces, and
// producers whose delete effects match.

#include <gtest/gtest.h>

#include <algorithm>

#include "blackboard/well_formed.h"
#include "plugins/reduce/closed_world.h"
#include "tests/plugins/plugin_test_support.h"

namespace ipem::plugins::testing {
namespace {

using reduce::kNew;
using reduce::kNoChoice;
using reduce::kParallel;
using reduce::kPrior;

constexpr std::string_view kGridDomain = R"(
(define (domain grid)
  (:requirements :strips :typing :negative-preconditions)
  (:types cell)
  (:predicates (wall ?a ?b - cell) (free ?c - cell) (visited ?c - cell))
  (:action step :parameters (?from ?to - cell)
    :precondition (and (free ?to) (not (wall ?from ?to)) (not (visited ?to)))
    :effect (and (visited ?to) (not (free ?to))))
  (:action mark :parameters (?c - cell)
    :precondition (not (free ?c))
    :effect (visited ?c)))
)";

constexpr std::string_view kGridProblem = R"(
(define (problem corridor) (:domain grid)
  (:objects c1 c2 c3 - cell)
  (:init (wall c1 c2) (wall c2 c3) (free c2) (free c3) (visited c1))
  (:goal (visited c3)))
)";

constexpr std::uint32_t kNotWall = 1, kNotVisited = 2;

class ClosedWorldReduce : public ::testing::Test {
 protected:
  bb::PlanningTask task_ = read_text(kGridDomain, kGridProblem);
  bb::Plan plan_{task_};
  std::unique_ptr<ks::KnowledgeSource> reduce_ = make_reduce();
  bb::StepId step_ = *plan_.add_primitive_step(action(task_, "step"));
  bb::VarId from_ = plan_.args(step_)[0];
  bb::VarId to_ = plan_.args(step_)[1];
  bb::CwdFactId wall_c1_c2_ = fact(plan_, "wall", {"c1", "c2"});
  bb::CwdFactId wall_c2_c3_ = fact(plan_, "wall", {"c2", "c3"});
  bb::ObjectId c1_ = object(task_, "c1");
  bb::ObjectId c2_ = object(task_, "c2");
  bb::ObjectId c3_ = object(task_, "c3");

  std::vector<std::string> live_constraints() const {
    std::vector<std::string> out;
    const std::string dump = plan_.dump();
    const std::size_t begin = dump.find("constraints\n") + 12;
    const std::size_t end = dump.find("ranges\n");
    std::string block = dump.substr(begin, end - begin);
    for (std::size_t at = 0; at < block.size();) {
      const std::size_t eol = block.find('\n', at);
      out.push_back(block.substr(at + 2, eol - at - 2));
      at = eol + 1;
    }
    return out;
  }
};

TEST_F(ClosedWorldReduce, AFactWithOneOpenPositionNeedsNoChoice) {
  const ks::Flaw not_visited = flaw(step_, kNotVisited);
  ASSERT_TRUE(contains(detect_all(*reduce_, plan_), not_visited));
  const std::vector<ks::Fix> fixes = reduce_->fixes(plan_, not_visited);
  // BEGIN under the closed world, and step's own visited effect is the wrong
  // sign; no action deletes visited.
  ASSERT_EQ(summarize(fixes, 4),
            (FixSummary{{kPrior, bb::kBeginStep, bb::kClosedWorldEffect, kNoChoice, 0}}));
  const std::string before = plan_.dump();
  const std::size_t mark = plan_.mark();
  ASSERT_TRUE(reduce_->apply(plan_, not_visited, fixes[0]));
  EXPECT_FALSE(contains(detect_all(*reduce_, plan_), not_visited));
  EXPECT_TRUE(bb::check_well_formed(plan_).empty());
  EXPECT_EQ(live_constraints(), std::vector<std::string>{"?x4 != c1 by range r0"});
  EXPECT_TRUE(plan_.closed_world(0));
  plan_.undo_to(mark);
  EXPECT_EQ(plan_.dump(), before);
}

TEST_F(ClosedWorldReduce, ABlockedAtomHasNoClosedWorldSupport) {
  ASSERT_TRUE(plan_.codesignate(to_, c1_));  // visited(c1) holds
  EXPECT_TRUE(reduce_->fixes(plan_, flaw(step_, kNotVisited)).empty());
}

TEST_F(ClosedWorldReduce, TwoOpenPositionsSplitIntoOneFixPerPosition) {
  const ks::Flaw not_wall = flaw(step_, kNotWall);
  const std::string before = plan_.dump();
  const std::size_t mark = plan_.mark();

  // wall(c1, c2) is the first fact open at both positions.
  std::vector<ks::Fix> fixes = reduce_->fixes(plan_, not_wall);
  ASSERT_EQ(summarize(fixes, 4), (FixSummary{{kPrior, 0, bb::kClosedWorldEffect, wall_c1_c2_, 0},
                                             {kPrior, 0, bb::kClosedWorldEffect, wall_c1_c2_, 1}}));
  // ?from != c1. wall(c2, c3) is still open twice: the flaw stays, narrowed,
  // and the choice waits under reduce's pending owner.
  ASSERT_TRUE(reduce_->apply(plan_, not_wall, fixes[0]));
  EXPECT_TRUE(contains(detect_all(*reduce_, plan_), not_wall));
  EXPECT_EQ(live_constraints(), std::vector<std::string>{
                                    "?x3 != c1 by owner " +
                                    std::to_string(reduce::pending_choice_owner(step_, kNotWall))});
  EXPECT_TRUE(bb::check_well_formed(plan_).empty());

  fixes = reduce_->fixes(plan_, not_wall);
  ASSERT_EQ(summarize(fixes, 4), (FixSummary{{kPrior, 0, bb::kClosedWorldEffect, wall_c2_c3_, 0},
                                             {kPrior, 0, bb::kClosedWorldEffect, wall_c2_c3_, 1}}));
  // ?to != c3 settles the last fact, so the range comes and adopts both.
  ASSERT_TRUE(reduce_->apply(plan_, not_wall, fixes[1]));
  EXPECT_FALSE(contains(detect_all(*reduce_, plan_), not_wall));
  EXPECT_EQ(live_constraints(),
            (std::vector<std::string>{"?x3 != c1 by range r0", "?x4 != c3 by range r0"}));
  EXPECT_TRUE(bb::check_well_formed(plan_).empty());

  // Excising the range frees both choices.
  const std::size_t ranged = plan_.mark();
  ASSERT_TRUE(plan_.remove_range(0));
  EXPECT_TRUE(live_constraints().empty());
  plan_.undo_to(ranged);
  plan_.undo_to(mark);
  EXPECT_EQ(plan_.dump(), before);
}

TEST_F(ClosedWorldReduce, AChoiceMadeObsoleteByNewBindingsNoLongerApplies) {
  const ks::Flaw not_wall = flaw(step_, kNotWall);
  const std::vector<ks::Fix> split = reduce_->fixes(plan_, not_wall);
  ASSERT_EQ(split.size(), 2u);
  // Bound ?from to c2: wall(c1, c2) is out of reach, wall(c2, c3) open once.
  ASSERT_TRUE(plan_.codesignate(from_, c2_));
  const std::string before = plan_.dump();
  EXPECT_FALSE(reduce_->apply(plan_, not_wall, split[0]));
  EXPECT_EQ(plan_.dump(), before);
  const std::vector<ks::Fix> fixes = reduce_->fixes(plan_, not_wall);
  ASSERT_EQ(summarize(fixes, 4), (FixSummary{{kPrior, 0, bb::kClosedWorldEffect, kNoChoice, 0}}));
  ASSERT_TRUE(reduce_->apply(plan_, not_wall, fixes[0]));
  EXPECT_EQ(live_constraints(),
            (std::vector<std::string>{"?x3 = c2 by none", "?x4 != c3 by range r0"}));
}

TEST_F(ClosedWorldReduce, DeleteEffectsAreProducersOfNegativePreconditions) {
  const bb::ActionId mark_action = action(task_, "mark");
  const bb::StepId marker = *plan_.add_primitive_step(mark_action);
  const ks::Flaw not_free = flaw(marker, 0);
  const std::vector<ks::Fix> fixes = reduce_->fixes(plan_, not_free);
  // The closed world (free(c2), free(c3) each one position open), step's
  // delete `not free(?to)` possibly before, and new steps of step.
  ASSERT_EQ(summarize(fixes, 2), (FixSummary{{kPrior, 0, bb::kClosedWorldEffect},
                                             {kParallel, step_, 1},
                                             {kNew, action(task_, "step"), 1}}));
  const std::size_t mark = plan_.mark();
  ASSERT_TRUE(reduce_->apply(plan_, not_free, fixes[0]));
  EXPECT_EQ(plan_.bindings().domain(plan_.args(marker)[0]), std::vector<bb::ObjectId>{c1_});
  plan_.undo_to(mark);
  ASSERT_TRUE(reduce_->apply(plan_, not_free, fixes[1]));
  EXPECT_TRUE(plan_.necessarily_before(step_, marker));
  EXPECT_TRUE(plan_.bindings().necessarily_codesignate(to_, plan_.args(marker)[0]));
  EXPECT_TRUE(bb::check_well_formed(plan_).empty());
}

TEST(ClosedWorldDinner, NothingIsReservedUntilTheWorldSaysSo) {
  const bb::PlanningTask task = read_example("dinner/domain.hddl", "dinner/sandy.hddl");
  bb::Plan plan(task);
  const auto reduce = make_reduce();
  const bb::StepId reserve = *plan.add_primitive_step(action(task, "reserve"));
  const bb::StepId dress = *plan.add_primitive_step(action(task, "dress-up"));
  // No reserved(...) and no dressed-up in the initial state; the problem
  // has a task network, so no new steps either.
  for (const bb::StepId consumer : {reserve, dress}) {
    const std::vector<ks::Fix> fixes = reduce->fixes(plan, flaw(consumer, 0));
    ASSERT_EQ(summarize(fixes, 4), (FixSummary{{kPrior, 0, bb::kClosedWorldEffect, kNoChoice, 0}}));
    ASSERT_TRUE(reduce->apply(plan, flaw(consumer, 0), fixes[0]));
  }
  // Only the goal dined-with(sandy) is left, and it is not a flaw yet: the
  // task network's compound step before END may come to produce it.
  EXPECT_EQ(detect_all(*reduce, plan), std::vector<ks::Flaw>{});
  EXPECT_TRUE(bb::check_well_formed(plan).empty());
  EXPECT_TRUE(plan.unsupported_ranges().empty());

  // The chalet gets booked by someone else: the booking may still be for
  // another restaurant. Once it is the chalet, the range is unsupported.
  ASSERT_TRUE(plan.add_cwd_fact({predicate(task, "reserved"), {object(task, "chalet")}}));
  EXPECT_TRUE(plan.unsupported_ranges().empty());
  EXPECT_TRUE(bb::check_well_formed(plan).empty());
  ASSERT_TRUE(plan.codesignate(plan.args(reserve)[0], object(task, "chalet")));
  EXPECT_EQ(plan.unsupported_ranges(), std::vector<bb::RangeId>{0});
  // Someone dressed us up: nothing left to choose, unsupported at once.
  ASSERT_TRUE(plan.add_cwd_fact({predicate(task, "dressed-up"), {}}));
  EXPECT_EQ(plan.unsupported_ranges(), (std::vector<bb::RangeId>{0, 1}));
  EXPECT_TRUE(bb::check_well_formed(plan).empty());
}

}  // namespace
}  // namespace ipem::plugins::testing

#include "blackboard/plan.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "blackboard/well_formed.h"
#include "tests/blackboard/plan_fixture.h"

namespace ipem::blackboard {
namespace {

using namespace blocks;

class PlanTest : public ::testing::Test {
 protected:
  PlanningTask task_ = make_blocks_task();
  Plan plan_{task_};
};

// The threat tests skip a literal no action can undo; the plan reads that
// off the domain once.
TEST_F(PlanTest, KnowsWhichSignsOfAPredicateSomeActionCanMake) {
  EXPECT_TRUE(plan_.has_effect_of(kOn, true));   // put, put-table
  EXPECT_TRUE(plan_.has_effect_of(kOn, false));  // pick
  EXPECT_TRUE(plan_.has_effect_of(kHandEmpty, false));
  PlanningTask task = make_blocks_task();
  // heavy: in no effect (a static fact); fixed: only ever added.
  const auto heavy = static_cast<PredicateId>(task.domain.predicates.size());
  task.domain.predicates.push_back({task.domain.symbols.intern("heavy"), {}});
  task.domain.predicates.push_back({task.domain.symbols.intern("fixed"), {}});
  task.domain.actions[kPutTable].effects.push_back(Literal{Atom{heavy + 1, {}}, true});
  const Plan plan(task);
  EXPECT_FALSE(plan.has_effect_of(heavy, true));
  EXPECT_FALSE(plan.has_effect_of(heavy, false));
  EXPECT_TRUE(plan.has_effect_of(heavy + 1, true));
  EXPECT_FALSE(plan.has_effect_of(heavy + 1, false));
  EXPECT_FALSE(plan.has_effect_of(heavy + 2, true));  // no such predicate
}

TEST_F(PlanTest, StartsWithBeginEndCwdAndGoals) {
  EXPECT_EQ(plan_.live_steps(), (std::vector<StepId>{kBeginStep, kEndStep}));
  EXPECT_EQ(plan_.kind(kBeginStep), StepKind::kBegin);
  EXPECT_EQ(plan_.kind(kEndStep), StepKind::kEnd);
  EXPECT_EQ(plan_.state(kBeginStep), StepState::kExecuting);
  EXPECT_TRUE(plan_.necessarily_before(kBeginStep, kEndStep));
  EXPECT_TRUE(plan_.events().empty());
  EXPECT_EQ(plan_.mark(), 0u);

  // The repeated init fact is stored once.
  EXPECT_EQ(plan_.cwd_slot_count(), 6u);
  ASSERT_EQ(plan_.effects(kBeginStep).size(), 6u);
  EXPECT_TRUE(plan_.in_cwd({kOn, {kC, kA}}));
  EXPECT_FALSE(plan_.in_cwd({kOn, {kA, kC}}));
  const std::optional<CwdFactId> on_c_a = plan_.find_cwd_fact({kOn, {kC, kA}});
  ASSERT_TRUE(on_c_a.has_value());
  const PlanLiteral fact = plan_.effects(kBeginStep)[*on_c_a];
  EXPECT_EQ(fact.predicate, kOn);
  EXPECT_TRUE(fact.positive);
  EXPECT_EQ(std::vector<VarId>(fact.args.begin(), fact.args.end()), (std::vector<VarId>{kC, kA}));

  ASSERT_EQ(plan_.preconditions(kEndStep).size(), 2u);
  EXPECT_EQ(plan_.preconditions(kEndStep)[1].args[0], kB);
  EXPECT_EQ(plan_.preconditions(kEndStep)[1].args[1], kC);
  EXPECT_TRUE(plan_.effects(kEndStep).empty());
  EXPECT_TRUE(plan_.preconditions(kBeginStep).empty());
  EXPECT_TRUE(check_well_formed(plan_).empty());
}

TEST_F(PlanTest, AddedStepHasFreshTypedVariablesAndInstantiatedLiterals) {
  const std::optional<StepId> pick = plan_.add_primitive_step(kPick);
  ASSERT_TRUE(pick.has_value());
  EXPECT_EQ(*pick, 2u);
  EXPECT_EQ(plan_.kind(*pick), StepKind::kPrimitive);
  EXPECT_EQ(plan_.schema(*pick), kPick);
  EXPECT_EQ(plan_.state(*pick), StepState::kUnexecuted);
  ASSERT_EQ(plan_.args(*pick).size(), 2u);
  const VarId x = plan_.args(*pick)[0];
  const VarId y = plan_.args(*pick)[1];
  EXPECT_FALSE(plan_.bindings().is_constant(x));
  EXPECT_EQ(plan_.bindings().domain(x), (std::vector<ObjectId>{kA, kB, kC}));
  EXPECT_EQ(plan_.bindings().domain(y), (std::vector<ObjectId>{kT, kA, kB, kC}));
  EXPECT_EQ(plan_.variable_origin(y), (std::pair<StepId, std::uint32_t>{*pick, 1}));
  EXPECT_EQ(plan_.variable_type(y)->alternatives, std::vector<TypeId>{kLocation});

  ASSERT_EQ(plan_.preconditions(*pick).size(), 3u);
  ASSERT_EQ(plan_.effects(*pick).size(), 5u);
  EXPECT_EQ(plan_.preconditions(*pick)[0].args[0], x);
  EXPECT_EQ(plan_.preconditions(*pick)[0].args[1], y);
  EXPECT_FALSE(plan_.effects(*pick)[2].positive);
  EXPECT_EQ(plan_.effects(*pick)[2].predicate, kOn);
  // The schema's (not (= ?x ?y)) is a separation owned by the step.
  EXPECT_FALSE(plan_.bindings().possibly_codesignate(x, y));
  ASSERT_EQ(plan_.constraints().size(), 1u);
  EXPECT_EQ(plan_.constraints()[0].owner, step_owner(*pick));

  EXPECT_TRUE(plan_.necessarily_before(kBeginStep, *pick));
  EXPECT_TRUE(plan_.necessarily_before(*pick, kEndStep));
  EXPECT_EQ(kinds_since(plan_, 0), std::vector<EventKind>{EventKind::kStepAdded});
  EXPECT_EQ(plan_.events()[0].step, *pick);
  EXPECT_EQ(plan_.step_name(*pick), "pick(?x4, ?x5)");
  EXPECT_TRUE(check_well_formed(plan_).empty());
}

TEST_F(PlanTest, SchemaConstantsMapToTheObjectNode) {
  const StepId step = *plan_.add_primitive_step(kPutTable);
  EXPECT_EQ(plan_.effects(step)[0].args[1], kT);
  EXPECT_EQ(plan_.effects(step)[0].args[0], plan_.args(step)[0]);
}

TEST_F(PlanTest, IvarsAreFlaggedAndCannotBeBoundToConstants) {
  const StepId sense = *plan_.add_primitive_step(kSense);
  EXPECT_TRUE(plan_.bindings().is_ivar(plan_.args(sense)[0]));
  EXPECT_FALSE(plan_.codesignate(plan_.args(sense)[0], kA));
  EXPECT_EQ(plan_.mark(), 1u);
  const std::string before = plan_.dump();
  const std::vector<VarId> to_a = {kA};
  EXPECT_FALSE(plan_.add_primitive_step(kSense, to_a).has_value());
  EXPECT_EQ(plan_.dump(), before);
  EXPECT_EQ(plan_.mark(), 1u);
}

TEST_F(PlanTest, BindToCodesignatesArgumentsOrFailsRecordingNothing) {
  const std::vector<VarId> a_on_t = {kA, kT};
  const StepId pick = *plan_.add_primitive_step(kPick, a_on_t);
  EXPECT_EQ(plan_.bindings().value(plan_.args(pick)[0]), kA);
  EXPECT_EQ(plan_.bindings().value(plan_.args(pick)[1]), kT);
  EXPECT_EQ(plan_.step_name(pick), "pick(a, t)");

  const std::vector<VarId> keep_fresh = {plan_.args(pick)[0], kFreshVariable};
  const StepId put = *plan_.add_primitive_step(kPut, keep_fresh);
  EXPECT_EQ(plan_.bindings().value(plan_.args(put)[0]), kA);
  EXPECT_FALSE(plan_.bindings().value(plan_.args(put)[1]).has_value());

  const std::string before = plan_.dump();
  const std::size_t mark = plan_.mark();
  const std::vector<VarId> table_as_block = {kT, kA};
  EXPECT_FALSE(plan_.add_primitive_step(kPick, table_as_block));  // t is no block
  const std::vector<VarId> same = {kA, kA};
  EXPECT_FALSE(plan_.add_primitive_step(kPick, same));  // violates (not (= ?x ?y))
  const std::vector<VarId> too_short = {kA};
  EXPECT_FALSE(plan_.add_primitive_step(kPick, too_short));
  const std::vector<VarId> no_node = {kA, 999};
  EXPECT_FALSE(plan_.add_primitive_step(kPick, no_node));
  EXPECT_FALSE(plan_.add_primitive_step(kGrab));  // no object is a gripper
  EXPECT_FALSE(plan_.add_primitive_step(99));
  EXPECT_FALSE(plan_.add_compound_step(99));
  EXPECT_EQ(plan_.dump(), before);
  EXPECT_EQ(plan_.mark(), mark);
  // The failed attempts handed no ids out.
  EXPECT_EQ(*plan_.add_primitive_step(kSense), put + 1);
}

TEST_F(PlanTest, OrdersAreExplicitEdgesAndCyclesAreRefused) {
  const StepId s = *plan_.add_primitive_step(kPick);
  const StepId t = *plan_.add_primitive_step(kPut);
  EXPECT_TRUE(plan_.possibly_before(s, t));
  EXPECT_TRUE(plan_.possibly_before(t, s));
  std::size_t mark = plan_.mark();
  EXPECT_TRUE(plan_.add_order(s, t));
  EXPECT_EQ(kinds_since(plan_, mark), std::vector<EventKind>{EventKind::kOrderAdded});
  EXPECT_EQ(plan_.events().back().step, s);
  EXPECT_EQ(plan_.events().back().other_step, t);
  EXPECT_TRUE(plan_.necessarily_before(s, t));
  EXPECT_FALSE(plan_.possibly_before(t, s));

  mark = plan_.mark();
  EXPECT_TRUE(plan_.add_order(s, t));  // already explicit: no event
  EXPECT_FALSE(plan_.add_order(t, s));
  EXPECT_FALSE(plan_.add_order(s, s));
  EXPECT_FALSE(plan_.add_order(s, kBeginStep));
  EXPECT_FALSE(plan_.add_order(kEndStep, s));
  EXPECT_FALSE(plan_.remove_order(kBeginStep, s));  // would leave s unordered
  EXPECT_FALSE(plan_.remove_order(t, s));
  EXPECT_EQ(plan_.mark(), mark);

  EXPECT_TRUE(plan_.remove_order(s, t));
  EXPECT_EQ(kinds_since(plan_, mark), std::vector<EventKind>{EventKind::kOrderRemoved});
  EXPECT_TRUE(plan_.possibly_before(t, s));
  EXPECT_TRUE(check_well_formed(plan_).empty());
}

TEST_F(PlanTest, CodesignationIsDelegatedAndOwned) {
  const StepId s = *plan_.add_primitive_step(kPut);
  const StepId t = *plan_.add_primitive_step(kPut);
  const VarId sx = plan_.args(s)[0];
  const VarId tx = plan_.args(t)[0];
  std::size_t mark = plan_.mark();
  EXPECT_TRUE(plan_.codesignate(sx, tx, 7));
  EXPECT_TRUE(plan_.bindings().necessarily_codesignate(sx, tx));
  EXPECT_TRUE(plan_.separate(plan_.args(s)[1], plan_.args(t)[1], 7));
  EXPECT_TRUE(plan_.codesignate(sx, kB, 8));
  EXPECT_EQ(kinds_since(plan_, mark),
            (std::vector<EventKind>{EventKind::kBindingAdded, EventKind::kSeparationAdded,
                                    EventKind::kBindingAdded}));
  EXPECT_EQ(plan_.events()[mark].owner, 7u);
  EXPECT_EQ(plan_.bindings().value(tx), kB);

  mark = plan_.mark();
  EXPECT_FALSE(plan_.codesignate(tx, kC));
  EXPECT_FALSE(plan_.separate(sx, tx));
  EXPECT_FALSE(plan_.codesignate(sx, 12345));
  EXPECT_FALSE(plan_.withdraw(99));  // owns nothing
  EXPECT_FALSE(plan_.withdraw(kNoOwner));
  EXPECT_EQ(plan_.mark(), mark);

  EXPECT_TRUE(plan_.withdraw(7));
  EXPECT_EQ(kinds_since(plan_, mark), std::vector<EventKind>{EventKind::kBindingsWithdrawn});
  EXPECT_FALSE(plan_.bindings().necessarily_codesignate(sx, tx));
  EXPECT_TRUE(plan_.bindings().possibly_codesignate(plan_.args(s)[1], plan_.args(t)[1]));
  EXPECT_EQ(plan_.bindings().value(sx), kB);  // owner 8's binding stays
  EXPECT_FALSE(plan_.bindings().value(tx).has_value());
  EXPECT_FALSE(plan_.withdraw(7));
  EXPECT_TRUE(check_well_formed(plan_).empty());
}

TEST_F(PlanTest, RangeFromBeginBindsTheConsumer) {
  const StepId pick = *plan_.add_primitive_step(kPick);
  const CwdFactId on_c_a = *plan_.find_cwd_fact({kOn, {kC, kA}});
  const std::size_t mark = plan_.mark();
  const std::optional<RangeId> range = plan_.add_range(kBeginStep, on_c_a, pick, 0);
  ASSERT_TRUE(range.has_value());
  // BEGIN is already necessarily before: no order event.
  EXPECT_EQ(kinds_since(plan_, mark),
            (std::vector<EventKind>{EventKind::kBindingAdded, EventKind::kBindingAdded,
                                    EventKind::kRangeAdded}));
  EXPECT_EQ(plan_.events()[mark].owner, range_owner(*range));
  EXPECT_EQ(plan_.bindings().value(plan_.args(pick)[0]), kC);
  EXPECT_EQ(plan_.bindings().value(plan_.args(pick)[1]), kA);
  EXPECT_EQ(plan_.range(*range).producer, kBeginStep);
  EXPECT_EQ(plan_.range(*range).effect, on_c_a);
  EXPECT_EQ(plan_.range(*range).consumer, pick);
  EXPECT_EQ(plan_.range(*range).precondition, 0u);
  EXPECT_EQ(std::vector<RangeId>(plan_.ranges_produced_by(kBeginStep).begin(),
                                 plan_.ranges_produced_by(kBeginStep).end()),
            std::vector<RangeId>{*range});
  EXPECT_EQ(plan_.ranges_consumed_by(pick).size(), 1u);
  EXPECT_EQ(plan_.ranges_from_cwd_fact(on_c_a).size(), 1u);
  EXPECT_EQ(plan_.consumed_literal(*range).predicate, kOn);
  EXPECT_TRUE(plan_.unsupported_ranges().empty());
  EXPECT_TRUE(check_well_formed(plan_).empty());

  // Removing it withdraws exactly the range's bindings.
  const std::size_t before_removal = plan_.mark();
  EXPECT_TRUE(plan_.remove_range(*range));
  EXPECT_EQ(kinds_since(plan_, before_removal),
            (std::vector<EventKind>{EventKind::kRangeRemoved, EventKind::kBindingsWithdrawn}));
  EXPECT_FALSE(plan_.range_alive(*range));
  EXPECT_FALSE(plan_.bindings().value(plan_.args(pick)[0]).has_value());
  EXPECT_FALSE(plan_.bindings().possibly_codesignate(plan_.args(pick)[0], plan_.args(pick)[1]));
  EXPECT_TRUE(plan_.ranges_consumed_by(pick).empty());
  EXPECT_TRUE(plan_.ranges_from_cwd_fact(on_c_a).empty());
  EXPECT_FALSE(plan_.remove_range(*range));
}

TEST_F(PlanTest, RangeBetweenStepsPostsTheOrderAndSurvivesOtherWithdrawals) {
  const StepId put = *plan_.add_primitive_step(kPut);
  const StepId pick = *plan_.add_primitive_step(kPick);
  ASSERT_TRUE(plan_.codesignate(plan_.args(put)[0], plan_.args(pick)[0], 5));
  const std::size_t mark = plan_.mark();
  // put's on(?x, ?y) supports pick's on(?x, ?y).
  const std::optional<RangeId> range = plan_.add_range(put, 0, pick, 0);
  ASSERT_TRUE(range.has_value());
  EXPECT_EQ(kinds_since(plan_, mark),
            (std::vector<EventKind>{EventKind::kOrderAdded, EventKind::kBindingAdded,
                                    EventKind::kBindingAdded, EventKind::kRangeAdded}));
  EXPECT_TRUE(plan_.necessarily_before(put, pick));
  EXPECT_TRUE(plan_.withdraw(5));
  EXPECT_TRUE(plan_.bindings().necessarily_codesignate(plan_.args(put)[0], plan_.args(pick)[0]));
  EXPECT_TRUE(check_well_formed(plan_).empty());
  EXPECT_TRUE(plan_.remove_range(*range));
  EXPECT_FALSE(plan_.bindings().necessarily_codesignate(plan_.args(put)[0], plan_.args(pick)[0]));
  EXPECT_TRUE(plan_.necessarily_before(put, pick));  // the order stays
}

TEST_F(PlanTest, RangesOwnAnExplicitOrderThatOutlivesStepsInBetween) {
  const StepId put = *plan_.add_primitive_step(kPut);
  const StepId middle = *plan_.add_primitive_step(kSense);
  const StepId pick = *plan_.add_primitive_step(kPick);
  ASSERT_TRUE(plan_.add_order(put, middle));
  ASSERT_TRUE(plan_.add_order(middle, pick));
  ASSERT_TRUE(plan_.necessarily_before(put, pick));
  const std::size_t mark = plan_.mark();
  const RangeId range = *plan_.add_range(put, 0, pick, 0);
  EXPECT_EQ(plan_.events()[mark].kind, EventKind::kOrderAdded);  // implied is not enough
  EXPECT_TRUE(plan_.orders().has_edge(put, pick));
  ASSERT_TRUE(plan_.remove_step(middle));
  EXPECT_TRUE(plan_.necessarily_before(put, pick));
  EXPECT_FALSE(plan_.remove_order(put, pick));  // the range relies on it
  EXPECT_TRUE(check_well_formed(plan_).empty());
  ASSERT_TRUE(plan_.remove_range(range));
  EXPECT_TRUE(plan_.remove_order(put, pick));
}

TEST_F(PlanTest, BindingsThatLeaveAClassEmptyAreRefused) {
  const StepId first = *plan_.add_primitive_step(kPut);
  const StepId second = *plan_.add_primitive_step(kPut);
  const StepId third = *plan_.add_primitive_step(kPut);
  const VarId x = plan_.args(first)[0];   // a block: a, b or c
  const VarId y = plan_.args(second)[0];  // likewise
  const VarId w = plan_.args(third)[0];
  ASSERT_TRUE(plan_.separate(x, kA));
  ASSERT_TRUE(plan_.separate(x, kB));
  EXPECT_EQ(plan_.bindings().domain(x), std::vector<ObjectId>{kC});
  std::size_t mark = plan_.mark();
  EXPECT_FALSE(plan_.separate(x, kC));
  ASSERT_TRUE(plan_.codesignate(y, kC));
  EXPECT_FALSE(plan_.separate(x, y));  // y is c now
  EXPECT_EQ(plan_.mark(), mark + 1);

  // Binding w to c would take c from x, which is separated from w.
  ASSERT_TRUE(plan_.separate(x, w));
  mark = plan_.mark();
  const std::string before = plan_.dump();
  EXPECT_FALSE(plan_.codesignate(w, kC));
  EXPECT_FALSE(plan_.codesignate(kC, w));
  EXPECT_EQ(plan_.mark(), mark);
  EXPECT_EQ(plan_.dump(), before);
  EXPECT_TRUE(plan_.codesignate(w, kA));
  EXPECT_TRUE(check_well_formed(plan_).empty());
}

TEST_F(PlanTest, BadRangesAreRefusedRecordingNothing) {
  const StepId pick = *plan_.add_primitive_step(kPick);
  const StepId put = *plan_.add_primitive_step(kPut);
  ASSERT_TRUE(plan_.add_order(pick, put));
  const std::vector<VarId> on_a_b = {kA, kB};
  const StepId pick_a = *plan_.add_primitive_step(kPick, on_a_b);
  const std::string before = plan_.dump();
  const std::size_t mark = plan_.mark();
  const CwdFactId on_c_a = *plan_.find_cwd_fact({kOn, {kC, kA}});
  EXPECT_FALSE(plan_.add_range(kBeginStep, on_c_a, pick, 1));    // on vs clear
  EXPECT_FALSE(plan_.add_range(pick, 2, put, 0));                // not on vs holding
  EXPECT_FALSE(plan_.add_range(put, 0, pick, 0));                // would close a cycle
  EXPECT_FALSE(plan_.add_range(kBeginStep, on_c_a, pick_a, 0));  // on(c, a) vs on(a, b)
  EXPECT_FALSE(plan_.add_range(kBeginStep, 99, pick, 0));
  EXPECT_FALSE(plan_.add_range(pick, 99, put, 0));
  EXPECT_FALSE(plan_.add_range(pick, 0, put, 99));
  EXPECT_FALSE(plan_.add_range(pick, 0, pick, 0));
  EXPECT_FALSE(plan_.add_range(kEndStep, 0, pick, 0));
  EXPECT_FALSE(plan_.add_range(pick, 0, kBeginStep, 0));
  EXPECT_EQ(plan_.dump(), before);
  EXPECT_EQ(plan_.mark(), mark);
  EXPECT_EQ(plan_.range_count(), 0u);
}

TEST_F(PlanTest, CwdSlotsAreStableAndRemovedFactsLeaveUnsupportedRanges) {
  const std::size_t slots = plan_.cwd_slot_count();
  const GroundAtom holding_a{kHolding, {kA}};
  std::size_t mark = plan_.mark();
  const std::optional<CwdFactId> added = plan_.add_cwd_fact(holding_a);
  ASSERT_TRUE(added.has_value());
  EXPECT_EQ(*added, slots);
  EXPECT_EQ(kinds_since(plan_, mark), std::vector<EventKind>{EventKind::kCwdFactAdded});
  EXPECT_EQ(plan_.events().back().fact, *added);
  EXPECT_TRUE(plan_.in_cwd(holding_a));
  EXPECT_EQ(plan_.effects(kBeginStep).size(), slots + 1);

  mark = plan_.mark();
  EXPECT_FALSE(plan_.add_cwd_fact(holding_a));             // present already
  EXPECT_FALSE(plan_.add_cwd_fact({kHolding, {kA, kB}}));  // wrong arity
  EXPECT_FALSE(plan_.add_cwd_fact({77, {}}));
  EXPECT_FALSE(plan_.add_cwd_fact({kHolding, {42}}));
  EXPECT_FALSE(plan_.remove_cwd_fact({kHolding, {kB}}));
  EXPECT_EQ(plan_.mark(), mark);

  const StepId put = *plan_.add_primitive_step(kPut);
  const RangeId range = *plan_.add_range(kBeginStep, *added, put, 0);
  EXPECT_TRUE(plan_.remove_cwd_fact(holding_a));
  EXPECT_EQ(plan_.events().back().kind, EventKind::kCwdFactRemoved);
  EXPECT_FALSE(plan_.in_cwd(holding_a));
  EXPECT_FALSE(plan_.cwd_fact_alive(*added));
  EXPECT_TRUE(plan_.range_unsupported(range));
  EXPECT_EQ(plan_.unsupported_ranges(), std::vector<RangeId>{range});
  // Unsupported is a flaw, not ill-formedness.
  EXPECT_TRUE(check_well_formed(plan_).empty());

  // The fact comes back in a new slot; the old one stays dead.
  const std::optional<CwdFactId> again = plan_.add_cwd_fact(holding_a);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(*again, slots + 1);
  EXPECT_FALSE(plan_.cwd_fact_alive(*added));
  EXPECT_EQ(plan_.find_cwd_fact(holding_a), again);
  EXPECT_TRUE(plan_.range_unsupported(range));
  EXPECT_FALSE(plan_.add_range(kBeginStep, *added, put, 0));  // dead slot
}

TEST_F(PlanTest, RemoveStepExcisesItsRangesBindingsAndOrders) {
  const std::vector<VarId> c_on_a = {kC, kA};
  const StepId pick = *plan_.add_primitive_step(kPick, c_on_a);
  const StepId put = *plan_.add_primitive_step(kPut);
  const StepId other = *plan_.add_primitive_step(kPut);
  const RangeId from_begin =
      *plan_.add_range(kBeginStep, *plan_.find_cwd_fact({kOn, {kC, kA}}), pick, 0);
  const RangeId to_put = *plan_.add_range(pick, 0, put, 0);  // holding(c) for put
  ASSERT_TRUE(plan_.add_order(pick, other));
  const std::size_t mark = plan_.mark();
  EXPECT_FALSE(plan_.remove_step(kBeginStep));
  EXPECT_FALSE(plan_.remove_step(kEndStep));
  EXPECT_EQ(plan_.mark(), mark);

  EXPECT_TRUE(plan_.remove_step(pick));
  EXPECT_EQ(kinds_since(plan_, mark),
            (std::vector<EventKind>{EventKind::kRangeRemoved, EventKind::kBindingsWithdrawn,
                                    EventKind::kRangeRemoved, EventKind::kBindingsWithdrawn,
                                    EventKind::kBindingsWithdrawn, EventKind::kStepRemoved}));
  EXPECT_FALSE(plan_.alive(pick));
  EXPECT_FALSE(plan_.range_alive(from_begin));
  EXPECT_FALSE(plan_.range_alive(to_put));
  EXPECT_FALSE(plan_.bindings().value(plan_.args(put)[0]).has_value());
  EXPECT_FALSE(plan_.orders().has_edge(pick, other));
  EXPECT_EQ(plan_.live_steps(), (std::vector<StepId>{kBeginStep, kEndStep, put, other}));
  EXPECT_FALSE(plan_.remove_step(pick));
  EXPECT_TRUE(check_well_formed(plan_).empty());
}

TEST_F(PlanTest, StepStatesOnlyMoveForward) {
  const StepId pick = *plan_.add_primitive_step(kPick);
  const std::size_t mark = plan_.mark();
  EXPECT_FALSE(plan_.set_step_state(pick, StepState::kUnexecuted));
  EXPECT_FALSE(plan_.set_step_state(kBeginStep, StepState::kTimedOut));
  EXPECT_FALSE(plan_.set_step_state(kEndStep, StepState::kExecuting));
  EXPECT_EQ(plan_.mark(), mark);
  EXPECT_TRUE(plan_.set_step_state(pick, StepState::kExecuting));
  EXPECT_EQ(plan_.events().back().old_state, StepState::kUnexecuted);
  EXPECT_EQ(plan_.events().back().new_state, StepState::kExecuting);
  EXPECT_FALSE(plan_.set_step_state(pick, StepState::kUnexecuted));
  EXPECT_TRUE(plan_.set_step_state(pick, StepState::kTimedOut));
  EXPECT_EQ(plan_.state(pick), StepState::kTimedOut);
  EXPECT_EQ(kinds_since(plan_, mark),
            (std::vector<EventKind>{EventKind::kStepStateChanged, EventKind::kStepStateChanged}));
}

}  // namespace
}  // namespace ipem::blackboard

// Closed-world ranges (BEGIN supporting a negative precondition because the
// CWD does not list its atom) and variables of no step.
#include <gtest/gtest.h>

#include <algorithm>

#include "blackboard/plan.h"
#include "blackboard/well_formed.h"
#include "tests/blackboard/plan_fixture.h"

namespace ipem::blackboard {
namespace {

using namespace blocks;
using Messages = std::vector<std::string>;

// The fixture's blocks task plus probe(?x - block ?y - location), whose
// preconditions are all negative: not on(?x, ?y), not clear(?x), not
// holding(?x), not handempty(). CWD: f0 on(a, t), f1 on(b, t), f2 on(c, a),
// f3 clear(b), f4 clear(c), f5 handempty.
PlanningTask make_probe_task() {
  PlanningTask task = make_blocks_task();
  Domain& d = task.domain;
  ActionSchema probe;
  probe.name = d.symbols.intern("probe");
  probe.parameters = {{d.symbols.intern("x"), type(kBlock)},
                      {d.symbols.intern("y"), type(kLocation)}};
  probe.precondition.literals = {
      literal(kOn, {param(0), param(1)}, false), literal(kClear, {param(0)}, false),
      literal(kHolding, {param(0)}, false), literal(kHandEmpty, {}, false)};
  probe.effects = {literal(kHolding, {param(0)})};
  d.actions.push_back(probe);
  return task;
}

constexpr std::uint32_t kNotOn = 0, kNotClear = 1, kNotHolding = 2, kNotHandEmpty = 3;

class ClosedWorldRangeTest : public ::testing::Test {
 protected:
  PlanningTask task_ = make_probe_task();
  Plan plan_{task_};
  StepId probe_ = *plan_.add_primitive_step(static_cast<ActionId>(task_.domain.actions.size() - 1));
  VarId x_ = plan_.args(probe_)[0];
  VarId y_ = plan_.args(probe_)[1];
};

TEST_F(ClosedWorldRangeTest, NeedsALiveConsumerAndANegativePrecondition) {
  const StepId pick = *plan_.add_primitive_step(kPick);
  const std::string before = plan_.dump();
  const std::size_t mark = plan_.mark();
  EXPECT_FALSE(plan_.add_closed_world_range(pick, 0));  // on(?x, ?y) is positive
  EXPECT_FALSE(plan_.add_closed_world_range(probe_, 4));
  EXPECT_FALSE(plan_.add_closed_world_range(kBeginStep, 0));
  EXPECT_FALSE(plan_.add_closed_world_range(99, 0));
  EXPECT_EQ(plan_.mark(), mark);
  EXPECT_EQ(plan_.dump(), before);
}

TEST_F(ClosedWorldRangeTest, AnAtomWithoutFactsIsSupportedAsItStands) {
  const std::size_t mark = plan_.mark();
  const std::optional<RangeId> range = plan_.add_closed_world_range(probe_, kNotHolding);
  ASSERT_TRUE(range.has_value());
  EXPECT_EQ(kinds_since(plan_, mark), std::vector<EventKind>{EventKind::kRangeAdded});
  EXPECT_TRUE(plan_.closed_world(*range));
  EXPECT_EQ(plan_.range(*range).producer, kBeginStep);
  EXPECT_EQ(plan_.range(*range).effect, kClosedWorldEffect);
  EXPECT_EQ(plan_.closed_world_horizon(*range), 6u);
  const PlanLiteral supplied = plan_.produced_literal(*range);
  EXPECT_FALSE(supplied.positive);
  EXPECT_EQ(supplied.args[0], x_);
  EXPECT_EQ(plan_.ranges_produced_by(kBeginStep).size(), 1u);
  for (CwdFactId f = 0; f < plan_.cwd_slot_count(); ++f)
    EXPECT_TRUE(plan_.ranges_from_cwd_fact(f).empty());
  EXPECT_FALSE(plan_.range_unsupported(*range));
  EXPECT_TRUE(check_well_formed(plan_).empty());
  const std::string dump = plan_.dump();
  EXPECT_NE(dump.find("  r0 s0 closed-world -> s2 pre 2 not holding(?x4)\n"), std::string::npos)
      << dump;
}

TEST_F(ClosedWorldRangeTest, AFactEqualToTheAtomRefusesTheRange) {
  const std::string before = plan_.dump();
  const std::size_t mark = plan_.mark();
  EXPECT_FALSE(plan_.add_closed_world_range(probe_, kNotHandEmpty));  // handempty holds
  ASSERT_TRUE(plan_.codesignate(x_, kB));
  const std::string bound = plan_.dump();
  const std::size_t bound_mark = plan_.mark();
  EXPECT_FALSE(plan_.add_closed_world_range(probe_, kNotClear));  // clear(b) holds
  EXPECT_EQ(plan_.dump(), bound);
  EXPECT_EQ(plan_.mark(), bound_mark);
  plan_.undo_to(mark);
  EXPECT_EQ(plan_.dump(), before);
}

TEST_F(ClosedWorldRangeTest, PostsOneSeparationPerFactWithOneOpenPosition) {
  const std::string before = plan_.dump();
  const std::size_t mark = plan_.mark();
  const std::optional<RangeId> range = plan_.add_closed_world_range(probe_, kNotClear);
  ASSERT_TRUE(range.has_value());
  EXPECT_EQ(kinds_since(plan_, mark),
            (std::vector<EventKind>{EventKind::kSeparationAdded, EventKind::kSeparationAdded,
                                    EventKind::kRangeAdded}));
  EXPECT_EQ(plan_.bindings().domain(x_), std::vector<ObjectId>{kA});
  const std::string dump = plan_.dump();
  EXPECT_NE(dump.find("constraints\n  ?x4 != b by range r0\n  ?x4 != c by range r0\n"),
            std::string::npos)
      << dump;
  EXPECT_TRUE(check_well_formed(plan_).empty());

  // Removing the range frees the argument again; undo restores everything.
  const std::size_t with_range = plan_.mark();
  const std::string with_range_dump = plan_.dump();
  ASSERT_TRUE(plan_.remove_range(*range));
  EXPECT_EQ(plan_.bindings().domain_size(x_), 3u);
  EXPECT_TRUE(plan_.ranges_produced_by(kBeginStep).empty());
  EXPECT_TRUE(check_well_formed(plan_).empty());
  plan_.undo_to(with_range);
  EXPECT_EQ(plan_.dump(), with_range_dump);
  plan_.undo_to(mark);
  EXPECT_EQ(plan_.dump(), before);
}

TEST_F(ClosedWorldRangeTest, FactsWithTwoOpenPositionsAreTheCallersChoice) {
  // on(a, t), on(b, t), on(c, a) each agree with on(?x, ?y) at both places.
  EXPECT_FALSE(plan_.add_closed_world_range(probe_, kNotOn));
  // Once ?y is t, on(a, t) and on(b, t) each leave one position open and
  // on(c, a) can no longer match.
  const std::size_t mark = plan_.mark();
  ASSERT_TRUE(plan_.codesignate(y_, kT));
  const std::optional<RangeId> bound = plan_.add_closed_world_range(probe_, kNotOn);
  ASSERT_TRUE(bound.has_value());
  EXPECT_EQ(plan_.bindings().domain(x_), std::vector<ObjectId>{kC});
  EXPECT_TRUE(check_well_formed(plan_).empty());
  plan_.undo_to(mark);

  // Choices posted as separations owned by the range to be are adopted: the
  // range's removal withdraws them with its own.
  const ConstraintOwner next = range_owner(static_cast<RangeId>(plan_.range_count()));
  ASSERT_TRUE(plan_.separate(y_, kT, next));                   // keeps apart on(a, t) and on(b, t)
  EXPECT_FALSE(plan_.add_closed_world_range(probe_, kNotOn));  // on(c, a) still open twice
  ASSERT_TRUE(plan_.separate(x_, kC, next));
  const std::optional<RangeId> chosen = plan_.add_closed_world_range(probe_, kNotOn);
  ASSERT_TRUE(chosen.has_value());
  EXPECT_EQ(range_owner(*chosen), next);
  EXPECT_TRUE(check_well_formed(plan_).empty());
  ASSERT_TRUE(plan_.remove_range(*chosen));
  EXPECT_TRUE(std::none_of(plan_.constraints().begin(), plan_.constraints().end(),
                           [](const Plan::Constraint& c) { return c.live; }));
}

TEST_F(ClosedWorldRangeTest, OpenPositionsSayHowAnAtomMeetsAFact) {
  const std::vector<VarId> xy = {x_, y_};
  const CwdFactId on_c_a = *plan_.find_cwd_fact({kOn, {kC, kA}});
  EXPECT_EQ(plan_.open_positions(xy, on_c_a), (std::vector<std::uint32_t>{0, 1}));
  ASSERT_TRUE(plan_.codesignate(x_, kC));
  EXPECT_EQ(plan_.open_positions(xy, on_c_a), (std::vector<std::uint32_t>{1}));
  ASSERT_TRUE(plan_.codesignate(y_, kA));
  EXPECT_EQ(plan_.open_positions(xy, on_c_a), std::vector<std::uint32_t>{});
  const CwdFactId on_a_t = *plan_.find_cwd_fact({kOn, {kA, kT}});
  EXPECT_EQ(plan_.open_positions(xy, on_a_t), std::nullopt);
}

TEST_F(ClosedWorldRangeTest, TheWorldAddingTheAtomMakesTheRangeUnsupported) {
  const RangeId range = *plan_.add_closed_world_range(probe_, kNotHolding);
  // A new fact the atom may or may not match: fine as the bindings stand.
  ASSERT_TRUE(plan_.add_cwd_fact({kHolding, {kB}}));
  EXPECT_FALSE(plan_.range_unsupported(range));
  EXPECT_TRUE(check_well_formed(plan_).empty());
  // Bound to that very fact's object: the world has clobbered the range.
  ASSERT_TRUE(plan_.codesignate(x_, kB));
  EXPECT_TRUE(plan_.range_unsupported(range));
  EXPECT_EQ(plan_.unsupported_ranges(), std::vector<RangeId>{range});
  EXPECT_TRUE(check_well_formed(plan_).empty());  // a flaw, not an ill-formed plan
  EXPECT_NE(plan_.dump().find("not holding(b) unsupported\n"), std::string::npos);
  ASSERT_TRUE(plan_.remove_cwd_fact({kHolding, {kB}}));
  EXPECT_FALSE(plan_.range_unsupported(range));
}

TEST_F(ClosedWorldRangeTest, WellFormednessWantsTheAtomApartFromTheFactsItWasMadeAgainst) {
  // clear(b) is kept apart by someone else's separation, so the range posts
  // only ?x != c; once that separation is withdrawn, clear(b) may match.
  ASSERT_TRUE(plan_.separate(x_, kB, 7));
  const RangeId range = *plan_.add_closed_world_range(probe_, kNotClear);
  EXPECT_TRUE(check_well_formed(plan_).empty());
  ASSERT_TRUE(plan_.withdraw(7));
  EXPECT_EQ(check_well_formed(plan_),
            Messages{"range r0: precondition not clear(?x4) of s2 does not necessarily differ "
                     "from CWD fact f3 clear(b)"});
  EXPECT_FALSE(plan_.range_unsupported(range));
}

TEST_F(ClosedWorldRangeTest, WellFormednessKnowsWhatOnlyBeginCanSupport) {
  const StepId pick = *plan_.add_primitive_step(kPick);
  PlanTestAccess::push_range(plan_, {0, pick, kClosedWorldEffect, probe_, kNotHolding});
  PlanTestAccess::push_range(plan_, {0, kBeginStep, kClosedWorldEffect, pick, 0});
  EXPECT_EQ(check_well_formed(plan_),
            (Messages{"range r0: producer s3 pick(?x6, ?x7) is not necessarily before consumer "
                      "s2 probe(?x4, ?x5)",
                      "range r0: only BEGIN can support by the closed world, not s3 pick(?x6, ?x7)",
                      "range r1: the closed world cannot support the positive precondition "
                      "on(?x6, ?x7) of s3"}));
}

TEST(PlanVariables, AVariableOfNoStepIsAnUndoableEvent) {
  const PlanningTask task = make_blocks_task();
  Plan plan(task);
  const std::string before = plan.dump();
  const TypeSpec& block = task.domain.predicates[kHolding].parameters[0].type;
  const VarId v = plan.add_variable(block);
  ASSERT_EQ(plan.events().size(), 1u);
  EXPECT_EQ(plan.events()[0].kind, EventKind::kVariableAdded);
  EXPECT_EQ(plan.events()[0].lhs, v);
  EXPECT_EQ(describe_event(plan.events()[0]), "VariableAdded node " + std::to_string(v));
  EXPECT_EQ(plan.variable_origin(v),
            (std::pair<StepId, std::uint32_t>{kNoStep, Plan::kNoParameter}));
  EXPECT_EQ(plan.variable_type(v), &block);
  EXPECT_EQ(plan.bindings().domain(v), (std::vector<ObjectId>{kA, kB, kC}));
  EXPECT_NE(plan.dump().find("  ?x4: ?x4 | domain a b c\n"), std::string::npos) << plan.dump();
  EXPECT_TRUE(check_well_formed(plan).empty());
  ASSERT_TRUE(plan.codesignate(v, kT) == false);  // t is a table, not a block
  plan.undo_to(0);
  EXPECT_EQ(plan.dump(), before);
  EXPECT_EQ(plan.bindings().node_count(), 4u);
}

}  // namespace
}  // namespace ipem::blackboard

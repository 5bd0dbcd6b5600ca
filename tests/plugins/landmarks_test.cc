// The guide search's landmark machinery on tasks small enough to check by
// hand: the mutex invariants of the two blocks domains (invariants.h), the
// landmarks and orderings of the Sussman anomaly (landmarks.h) and the
// landmark count along its plans (landmark_count.h).

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "plugins/guides/ground_search.h"
#include "plugins/guides/ground_task.h"
#include "plugins/guides/invariants.h"
#include "plugins/guides/landmark_count.h"
#include "plugins/guides/landmarks.h"
#include "tests/plugins/ground_support.h"
#include "tests/plugins/plugin_test_support.h"

namespace ipem::plugins::testing {
namespace {

namespace ground = guides::ground;
using guides::Invariant;
using guides::InvariantPart;
using guides::kNoPosition;

// An invariant written as "predicate/positions of the parameters/counted"
// per part, e.g. {"on/1/0", "clear/0/-"}.
std::set<std::string> describe(const bb::PlanningTask& task, const Invariant& invariant) {
  std::set<std::string> parts;
  for (const InvariantPart& part : invariant.parts) {
    std::string text(task.domain.symbols.name(task.domain.predicates[part.predicate].name));
    text += "/";
    for (const std::uint32_t p : part.order) text += std::to_string(p);
    text += "/";
    text += part.counted == kNoPosition ? "-" : std::to_string(part.counted);
    parts.insert(text);
  }
  return parts;
}

std::set<std::set<std::string>> invariants_of(const bb::PlanningTask& task) {
  std::set<std::set<std::string>> found;
  for (const Invariant& invariant : guides::find_invariants(task.domain))
    found.insert(describe(task, invariant));
  return found;
}

TEST(Invariants, PlacesBlocks) {
  const bb::PlanningTask task = read_example("blocks/domain.pddl", "blocks/sussman.pddl");
  const std::set<std::set<std::string>> found = invariants_of(task);
  // A block stands on one place; a place carries one block or is clear.
  EXPECT_TRUE(found.contains({"on/0/1"}));
  EXPECT_TRUE(found.contains({"on/1/0", "clear/0/-"}));
  // Moves keep the number of clear places: at most one clear place is an
  // invariant too (which no state with two clear places satisfies).
  EXPECT_TRUE(found.contains({"clear//0"}));
  EXPECT_EQ(found.size(), 3U);
}

TEST(Invariants, OneArmBlocks) {
  const bb::PlanningTask task = read_example("blocks-arm/domain.pddl", "blocks-arm/sussman.pddl");
  const std::set<std::set<std::string>> found = invariants_of(task);
  EXPECT_TRUE(found.contains({"arm-empty//-", "holding//0"}));
  EXPECT_TRUE(found.contains({"on/1/0", "clear/0/-", "holding/0/-"}));
  EXPECT_TRUE(found.contains({"on/0/1", "on-table/0/-", "holding/0/-"}));
}

// The Sussman anomaly: c on a on t1, b on t2, t3 free; goal a on b on c.
struct Sussman {
  bb::PlanningTask task = read_example("blocks/domain.pddl", "blocks/sussman.pddl");
  ground::GroundTask ground;
  ground::State start;
  ground::Goals goals;

  Sussman() {
    std::vector<std::uint32_t> atoms;
    EXPECT_TRUE(
        ground::ground_task(task, task.problem.init, problem_goals(task), nullptr, ground, atoms));
    start = ground::make_state(ground, atoms);
    goals = ground::task_goals(ground);
  }
  std::uint32_t id(const std::string& predicate, const std::vector<std::string>& args) const {
    return *ground.atoms->find(atom(task, predicate, args));
  }
  std::uint32_t move(const std::string& b, const std::string& from, const std::string& to) const {
    for (std::uint32_t a = 0; a < ground.action_count(); ++a) {
      const std::span<const std::uint32_t> binding = ground.bindings[a];
      if (binding[0] == object(task, b) && binding[1] == object(task, from) &&
          binding[2] == object(task, to))
        return a;
    }
    ADD_FAILURE() << "no move " << b << " " << from << " " << to;
    return 0;
  }
};

bool share_group(const ground::GroundTask& task, std::uint32_t a, std::uint32_t b) {
  const std::span<const std::uint32_t> x = task.groups_of_atom[a];
  const std::span<const std::uint32_t> y = task.groups_of_atom[b];
  return std::find_first_of(x.begin(), x.end(), y.begin(), y.end()) != x.end();
}

TEST(Invariants, GroundGroupsMakeMutexes) {
  const Sussman s;
  EXPECT_TRUE(share_group(s.ground, s.id("on", {"a", "b"}), s.id("clear", {"b"})));
  EXPECT_TRUE(share_group(s.ground, s.id("on", {"a", "b"}), s.id("on", {"c", "b"})));
  EXPECT_TRUE(share_group(s.ground, s.id("on", {"a", "b"}), s.id("on", {"a", "t1"})));
  EXPECT_FALSE(share_group(s.ground, s.id("on", {"a", "b"}), s.id("on", {"b", "c"})));
  EXPECT_FALSE(share_group(s.ground, s.id("on", {"a", "b"}), s.id("clear", {"a"})));
}

std::vector<std::string> facts_of(const Sussman& s, const ground::LandmarkGraph& graph) {
  std::vector<std::string> names;
  for (const std::uint32_t fact : graph.facts) {
    const bb::GroundAtom& a = s.ground.atoms->atom(fact);
    std::string name(s.task.domain.symbols.name(s.task.domain.predicates[a.predicate].name));
    for (const bb::ObjectId o : a.args)
      name += " " + std::string(s.task.domain.symbols.name(s.task.problem.objects[o].name));
    names.push_back(name);
  }
  return names;
}

TEST(Landmarks, SussmanAnomaly) {
  const Sussman s;
  const ground::LandmarkGraph graph = ground::find_landmarks(s.ground, s.start.data(), s.goals);
  // The goals, what their moves need (b and c clear, a clear, hence c moved
  // off a, which needs c clear and c on a).
  const std::vector<std::string> names = facts_of(s, graph);
  const std::set<std::string> found(names.begin(), names.end());
  EXPECT_EQ(found,
            (std::set<std::string>{"on a b", "on b c", "clear a", "clear b", "clear c", "on c a"}));
  ASSERT_EQ(graph.size(), 6U);
  auto lm = [&](const std::string& name) {
    return static_cast<std::uint32_t>(std::find(names.begin(), names.end(), name) - names.begin());
  };
  EXPECT_EQ(graph.goal[lm("on a b")], 1);
  EXPECT_EQ(graph.goal[lm("on b c")], 1);
  EXPECT_EQ(graph.goal[lm("clear a")], 0);
  using Ordering = ground::LandmarkGraph::Ordering;
  std::set<Ordering> gn(graph.greedy_necessary.begin(), graph.greedy_necessary.end());
  EXPECT_EQ(gn, (std::set<Ordering>{{lm("clear c"), lm("on b c")},
                                    {lm("clear b"), lm("on b c")},
                                    {lm("clear b"), lm("on a b")},
                                    {lm("clear a"), lm("on a b")},
                                    {lm("clear c"), lm("clear a")},
                                    {lm("on c a"), lm("clear a")}}));
  // b goes onto c before a onto b (a clear b is mutex with a on b), and a
  // is cleared before b goes onto c (clearing a needs c clear).
  std::set<Ordering> reasonable(graph.reasonable.begin(), graph.reasonable.end());
  EXPECT_EQ(reasonable,
            (std::set<Ordering>{{lm("on b c"), lm("on a b")}, {lm("clear a"), lm("on b c")}}));
}

// The landmark count of each state along `moves` from the start.
std::vector<std::uint64_t> counts(const Sussman& s, const ground::LandmarkGraph& graph,
                                  const std::vector<std::uint32_t>& moves) {
  ground::LandmarkCount count(s.ground, graph);
  ground::State state = s.start;
  count.progress(0, ground::kNone, state.data());
  std::vector<std::uint64_t> values{count.value(0)};
  for (std::uint32_t i = 0; i < moves.size(); ++i) {
    ground::apply(s.ground, moves[i], state.data());
    count.progress(i + 1, i, state.data());
    values.push_back(count.value(i + 1));
  }
  return values;
}

TEST(LandmarkCount, FallsByOneAlongTheOptimalPlan) {
  const Sussman s;
  const ground::LandmarkGraph graph = ground::find_landmarks(s.ground, s.start.data(), s.goals);
  EXPECT_EQ(
      counts(s, graph, {s.move("c", "a", "t3"), s.move("b", "t2", "c"), s.move("a", "t1", "b")}),
      (std::vector<std::uint64_t>{3, 2, 1, 0}));
}

TEST(LandmarkCount, AGoalReachedTooEarlyStillCounts) {
  const Sussman s;
  const ground::LandmarkGraph graph = ground::find_landmarks(s.ground, s.start.data(), s.goals);
  // b onto c first: a must be cleared before b is on c, so b on c still
  // counts; and the move took c's clear, which clearing a needs again.
  EXPECT_EQ(counts(s, graph, {s.move("b", "t2", "c")}), (std::vector<std::uint64_t>{3, 4}));
  // Putting c back on a after clearing a takes a's clear, which a onto b
  // needs again.
  EXPECT_EQ(counts(s, graph, {s.move("c", "a", "t3"), s.move("c", "t3", "a")}),
            (std::vector<std::uint64_t>{3, 2, 3}));
}

TEST(LandmarkCount, PrefersActionsReachingTheNextLandmarks) {
  const Sussman s;
  const ground::LandmarkGraph graph = ground::find_landmarks(s.ground, s.start.data(), s.goals);
  ground::LandmarkCount count(s.ground, graph);
  count.progress(0, ground::kNone, s.start.data());
  std::vector<std::uint32_t> applicable;
  for (std::uint32_t a = 0; a < s.ground.action_count(); ++a)
    if (ground::applicable(s.ground, a, s.start.data())) applicable.push_back(a);
  std::vector<std::uint32_t> preferred;
  count.preferred(0, applicable, preferred);
  // Only clearing a is next: the goals wait for it.
  std::vector<std::uint32_t> expected{s.move("c", "a", "t3"), s.move("c", "a", "b")};
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(preferred, expected);
}

TEST(Landmarks, TheGoalAgendaStacksFromTheBottom) {
  const Sussman s;
  const ground::LandmarkGraph graph = ground::find_landmarks(s.ground, s.start.data(), s.goals);
  EXPECT_EQ(ground::goal_agenda(graph), (std::vector<std::vector<std::uint32_t>>{
                                            {s.id("on", {"b", "c"})}, {s.id("on", {"a", "b"})}}));
}

TEST(Landmarks, NoneButTheGoalsWhenTheyHold) {
  const Sussman s;
  const ground::Goals holding =
      ground::make_goals(s.ground, {s.id("on", {"c", "a"}), s.id("clear", {"b"})}, {});
  const ground::LandmarkGraph graph = ground::find_landmarks(s.ground, s.start.data(), holding);
  EXPECT_EQ(graph.size(), 2U);
  EXPECT_TRUE(graph.greedy_necessary.empty());
  EXPECT_TRUE(graph.reasonable.empty());
  ground::LandmarkCount count(s.ground, graph);
  count.progress(0, ground::kNone, s.start.data());
  EXPECT_EQ(count.value(0), 0U);
}

}  // namespace
}  // namespace ipem::plugins::testing

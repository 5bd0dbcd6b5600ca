// The constraint search behind grounding, on bare domains: differences,
// forbidden tuples, backtracking and what a failure reports.
#include "solution/grounding_search.h"

#include <gtest/gtest.h>

namespace ipem::solution {
namespace {

using Domains = std::vector<std::vector<blackboard::ObjectId>>;
using Differences = std::vector<std::pair<std::size_t, std::size_t>>;

std::vector<blackboard::ObjectId> values(const GroundingSearch& search, std::size_t count) {
  std::vector<blackboard::ObjectId> out;
  for (std::size_t v = 0; v < count; ++v) out.push_back(search.value(v));
  return out;
}

TEST(GroundingSearch, SmallestValuesWhenNothingConstrains) {
  GroundingSearch search(Domains{{3, 5}, {1, 4}}, {}, {});
  EXPECT_FALSE(search.solve().has_value());
  EXPECT_EQ(values(search, 2), (std::vector<blackboard::ObjectId>{3, 1}));
}

TEST(GroundingSearch, ATupleOverOneVariableRulesValuesOut) {
  GroundingSearch search(Domains{{0, 1, 2}}, {}, {ForbiddenTuples{{0}, {{0}, {1}}}});
  EXPECT_FALSE(search.solve().has_value());
  EXPECT_EQ(search.value(0), 2u);
}

// x = 0 leaves y nothing (both (0 0) and (0 1) are forbidden), found by
// forward checking; the search backs up to x = 1.
TEST(GroundingSearch, BacktracksOutOfAForbiddenRow) {
  GroundingSearch search(Domains{{0, 1}, {0, 1}}, {}, {ForbiddenTuples{{0, 1}, {{0, 0}, {0, 1}}}});
  EXPECT_FALSE(search.solve().has_value());
  EXPECT_EQ(values(search, 2), (std::vector<blackboard::ObjectId>{1, 0}));
}

// Three variables: (x y z) must avoid (0 0 0) and (0 0 1), and z != 0 by a
// difference with w = 0; the tuple only bites once two are assigned.
TEST(GroundingSearch, TuplesAndDifferencesTogether) {
  GroundingSearch search(Domains{{0, 1}, {0, 1}, {0, 1}, {0}}, Differences{{2, 3}},
                         {ForbiddenTuples{{0, 1, 2}, {{0, 0, 0}, {0, 0, 1}}}});
  EXPECT_FALSE(search.solve().has_value());
  EXPECT_EQ(values(search, 4), (std::vector<blackboard::ObjectId>{0, 1, 1, 0}));
}

// a, b, c in {0, 1, 2}, pairwise different, and (a b) != (0 1), (a b) !=
// (0 2): with a = 0 the difference takes 0 from b and the tuple the rest,
// so a = 1, b = 0, c = 2.
TEST(GroundingSearch, DifferencesAndTuplesNarrowTheSameVariable) {
  GroundingSearch search(Domains{{0, 1, 2}, {0, 1, 2}, {0, 1, 2}},
                         Differences{{0, 1}, {1, 2}, {0, 2}},
                         {ForbiddenTuples{{0, 1}, {{0, 1}, {0, 2}}}});
  EXPECT_FALSE(search.solve().has_value());
  EXPECT_EQ(values(search, 3), (std::vector<blackboard::ObjectId>{1, 0, 2}));
}

// The failure names the group that has no solution and its tuples; a group
// solved before it keeps its values.
TEST(GroundingSearch, ReportsTheGroupWithoutASolution) {
  GroundingSearch search(Domains{{4}, {0, 1}, {0, 1}}, {},
                         {ForbiddenTuples{{1, 2}, {{0, 0}, {0, 1}, {1, 0}, {1, 1}}}});
  const std::optional<GroundingSearch::Failure> failure = search.solve();
  ASSERT_TRUE(failure.has_value());
  EXPECT_EQ(failure->variables, (std::vector<std::size_t>{1, 2}));
  EXPECT_EQ(failure->tuples, (std::vector<std::size_t>{0}));
  EXPECT_EQ(search.value(0), 4u);
  EXPECT_EQ(std::vector<blackboard::ObjectId>(search.initial_domain(1).begin(),
                                              search.initial_domain(1).end()),
            (std::vector<blackboard::ObjectId>{0, 1}));
}

TEST(GroundingSearch, ReportsAnEmptiedDomain) {
  GroundingSearch search(Domains{{0, 1}}, {}, {ForbiddenTuples{{0}, {{0}, {1}}}});
  const std::optional<GroundingSearch::Failure> failure = search.solve();
  ASSERT_TRUE(failure.has_value());
  EXPECT_EQ(failure->variables, (std::vector<std::size_t>{0}));
  EXPECT_EQ(failure->tuples, (std::vector<std::size_t>{0}));
}

}  // namespace
}  // namespace ipem::solution

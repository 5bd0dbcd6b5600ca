// What the IPC 2020 HTN verifier asks of a plan beyond validity, and how
// ipem meets it: names spelled as declared (it compares them as written),
// and root and method lines in an order their network's orderings allow (it
// matches the ids to the subtasks in the order written). ipem writes plans
// that way (network_order.h) and `validate` warns of plans that are valid
// but not written that way. Examples: examples/domains/courier.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pddl/reader.h"
#include "solution/network_order.h"
#include "solution/plan_reader.h"
#include "solution/plan_writer.h"
#include "solution/validator.h"
#include "solution_test_support.h"

namespace ipem::solution {
namespace {

namespace bb = ipem::blackboard;
using Orderings = std::vector<std::pair<std::uint32_t, std::uint32_t>>;
using Firsts = std::vector<std::optional<std::size_t>>;

TEST(ListingOrder, FollowsTheOrderingsThenTheFirstSteps) {
  // task2 < task1 < task0, written 0, 1, 2 (IPC 2020 total-order Transport).
  EXPECT_EQ(listing_order(3, Orderings{{2, 1}, {1, 0}}, Firsts{8, 4, 0}),
            (std::vector<std::size_t>{2, 1, 0}));
  // Unordered subtasks go by their first step.
  EXPECT_EQ(listing_order(3, Orderings{}, Firsts{5, 0, 3}), (std::vector<std::size_t>{1, 2, 0}));
  // A subtask without steps waits for those with steps, unless the
  // orderings put it first; ties go by index.
  EXPECT_EQ(listing_order(3, Orderings{}, Firsts{std::nullopt, 2, 1}),
            (std::vector<std::size_t>{2, 1, 0}));
  EXPECT_EQ(listing_order(3, Orderings{{0, 2}}, Firsts{std::nullopt, 2, 1}),
            (std::vector<std::size_t>{1, 0, 2}));
  EXPECT_EQ(listing_order(2, Orderings{}, Firsts{std::nullopt, std::nullopt}),
            (std::vector<std::size_t>{0, 1}));
  EXPECT_TRUE(listing_order(0, Orderings{}, Firsts{}).empty());
}

const bb::PlanningTask& courier() {
  static const bb::PlanningTask task = testing::load("courier/domain.hddl", "courier/ordered.hddl");
  return task;
}

// ParcelC from the Market to the Depot, then ParcelB from GroundStation2 to
// the Market, then ParcelA from the Depot to GroundStation2, as the network
// orders them (task2 < task1 < task0); every M-Deliver line lists its
// children as Leg1 < Grab < Leg2 < Drop, though the method writes them the
// other way round.
const std::string kSteps =
    "==>\n"
    "0 Drive Van1 Depot Market\n"
    "1 PickUp Van1 ParcelC Market\n"
    "2 Drive Van1 Market Depot\n"
    "3 DropOff Van1 ParcelC Depot\n"
    "4 Drive Van1 Depot GroundStation2\n"
    "5 PickUp Van1 ParcelB GroundStation2\n"
    "6 Drive Van1 GroundStation2 Market\n"
    "7 DropOff Van1 ParcelB Market\n"
    "8 Drive Van1 Market Depot\n"
    "9 PickUp Van1 ParcelA Depot\n"
    "10 Drive Van1 Depot GroundStation2\n"
    "11 DropOff Van1 ParcelA GroundStation2\n";
const std::string kRoot = "root 12 13 14\n";
const std::string kFirstDelivery = "12 Deliver ParcelC Depot -> M-Deliver 15 1 16 3\n";
const std::string kRest =
    "15 GoTo Van1 Market -> M-Drive 0\n"
    "16 GoTo Van1 Depot -> M-Drive 2\n"
    "13 Deliver ParcelB Market -> M-Deliver 17 5 18 7\n"
    "17 GoTo Van1 GroundStation2 -> M-Drive 4\n"
    "18 GoTo Van1 Market -> M-Drive 6\n"
    "14 Deliver ParcelA GroundStation2 -> M-Deliver 19 9 20 11\n"
    "19 GoTo Van1 Depot -> M-Drive 8\n"
    "20 GoTo Van1 GroundStation2 -> M-Drive 10\n"
    "<==\n";

std::string plan_with(const std::string& root, const std::string& first) {
  return kSteps + root + first + kRest;
}

Verdict verdict_of(const std::string& text) {
  return validate(courier(), read_plan(courier(), text, "courier.plan"));
}

TEST(VerifierRules, APlanInNetworkOrderIsValidWithoutWarnings) {
  const Verdict verdict = verdict_of(plan_with(kRoot, kFirstDelivery));
  EXPECT_EQ(verdict.str(), "valid");
  EXPECT_TRUE(verdict.warnings.empty());
}

TEST(VerifierRules, ARootLineInWritingOrderIsValidButDrawsAWarning) {
  const Verdict verdict = verdict_of(plan_with("root 14 13 12\n", kFirstDelivery));
  EXPECT_EQ(verdict.str(), "valid");
  ASSERT_EQ(verdict.warnings.size(), 1u);
  EXPECT_EQ(verdict.warnings[0],
            "the root line lists the initial tasks in an order that the initial task network "
            "does not allow, which the IPC 2020 verifier rejects (task 13 (Deliver ParcelB "
            "Market) is written before task 12 (Deliver ParcelC Depot), but the initial task "
            "network orders (< task2 task1))");
}

TEST(VerifierRules, AMethodLineInWritingOrderIsValidButDrawsAWarning) {
  const Verdict verdict =
      verdict_of(plan_with(kRoot, "12 Deliver ParcelC Depot -> M-Deliver 3 16 1 15\n"));
  EXPECT_EQ(verdict.str(), "valid");
  ASSERT_EQ(verdict.warnings.size(), 1u);
  EXPECT_EQ(verdict.warnings[0],
            "task 12 (Deliver ParcelC Depot): its method line lists the children in an order "
            "that method M-Deliver does not allow, which the IPC 2020 verifier rejects (step 2 "
            "(PickUp Van1 ParcelC Market) [id 1] is written before task 15 (GoTo Van1 Market), "
            "but method M-Deliver orders (< Leg1 Grab))");
  // Out of order and invalid is invalid, as before.
  std::string broken = plan_with(kRoot, "12 Deliver ParcelC Depot -> M-Deliver 3 16 1 15\n");
  broken.replace(broken.find("15 GoTo Van1 Market -> M-Drive 0"), 32,
                 "15 GoTo Van1 Market -> M-Drive 2");
  broken.replace(broken.find("16 GoTo Van1 Depot -> M-Drive 2"), 31,
                 "16 GoTo Van1 Depot -> M-Drive 0");
  EXPECT_FALSE(verdict_of(broken).valid);
}

TEST(VerifierRules, NamesSpelledOtherwiseAreReadWithOneWarningEach) {
  std::string text = plan_with(kRoot, kFirstDelivery);
  // Every "Van1" and the first "Drive" in lower case.
  for (std::size_t at = text.find("Van1"); at != std::string::npos; at = text.find("Van1", at))
    text.replace(at, 4, "van1");
  text.replace(text.find("0 Drive"), 7, "0 drive");
  text.replace(text.find("-> M-Deliver 15"), 12, "-> m-deliver");
  std::vector<pddl::Diagnostic> warnings;
  PlanReadOptions options;
  options.warnings = &warnings;
  const SolutionPlan plan = read_plan(courier(), text, "courier.plan", options);
  EXPECT_EQ(validate(courier(), plan).str(), "valid");
  ASSERT_EQ(warnings.size(), 3u);
  EXPECT_EQ(warnings[0].str(),
            "courier.plan:2:3: action 'drive' is declared as 'Drive': the IPC 2020 HTN verifier, "
            "which compares names as written, rejects it");
  EXPECT_EQ(warnings[1].str(),
            "courier.plan:2:9: object 'van1' is declared as 'Van1': the IPC 2020 HTN verifier, "
            "which compares names as written, rejects it");
  EXPECT_EQ(warnings[2].str(),
            "courier.plan:15:29: method 'm-deliver' is declared as 'M-Deliver': the IPC 2020 "
            "HTN verifier, which compares names as written, rejects it");

  // Compared as written, the first such name is refused where it stands.
  options.case_sensitive_names = true;
  warnings.clear();
  EXPECT_EQ(testing::read_error_of([&] { read_plan(courier(), text, "courier.plan", options); }),
            "courier.plan:2:3: action 'drive' is declared as 'Drive' (names are compared as "
            "written)");
  EXPECT_NO_THROW(read_plan(courier(), plan_with(kRoot, kFirstDelivery), "p", options));
}

TEST(VerifierRules, TheWriterSpellsNamesAsDeclared) {
  const SolutionPlan plan = read_plan(courier(), plan_with(kRoot, kFirstDelivery));
  EXPECT_EQ(plan_text(courier(), plan), plan_with(kRoot, kFirstDelivery));
}

}  // namespace
}  // namespace ipem::solution

// Hand-written plans for problems of the shared IPC benchmarks, checked by
// the validator; skipped, saying so, when the benchmarks folder is absent.
#include <gtest/gtest.h>

#include <filesystem>

#include "pddl/reader.h"
#include "solution/plan_reader.h"
#include "solution/validator.h"

namespace ipem::solution {
namespace {

namespace fs = std::filesystem;
namespace bb = ipem::blackboard;

const fs::path kRoot = IPEM_SHARED_BENCHMARKS;

bool benchmarks_present() { return fs::is_directory(kRoot); }

// IPC 2020's Transport problems name (:domain domain_htn): read anyway.
bb::PlanningTask load(const std::string& domain, const std::string& problem) {
  return pddl::read_files(kRoot / domain, kRoot / problem);
}

std::string verdict(const bb::PlanningTask& task, const std::string& text) {
  return validate(task, read_plan(task, text)).str();
}

// Two balls per trip from rooma to roomb, twice.
constexpr const char* kGripperPlan =
    "(pick ball1 rooma left)\n(pick ball2 rooma right)\n(move rooma roomb)\n"
    "(drop ball1 roomb left)\n(drop ball2 roomb right)\n(move roomb rooma)\n"
    "(pick ball3 rooma left)\n(pick ball4 rooma right)\n(move rooma roomb)\n"
    "(drop ball3 roomb left)\n(drop ball4 roomb right)\n";

TEST(SharedBenchmarks, GripperProb01) {
  if (!benchmarks_present()) GTEST_SKIP() << "shared benchmarks not found at " << kRoot;
  const bb::PlanningTask task = load("pddl/gripper/domain.pddl", "pddl/gripper/prob01.pddl");
  EXPECT_EQ(verdict(task, kGripperPlan), "valid");
  std::string short_plan = kGripperPlan;
  short_plan.erase(short_plan.find("(drop ball4 roomb right)"));
  EXPECT_EQ(verdict(task, short_plan),
            "plan is not valid: goal (at ball4 roomb) does not hold at the end of the plan");
  EXPECT_EQ(verdict(task, "(pick ball1 rooma left)\n(pick ball2 rooma left)\n"),
            "plan is not valid: step 2 (pick ball2 rooma left): precondition (free left) does not "
            "hold");
}

// package_0 from city_loc_1 to city_loc_0, then package_1 from city_loc_1
// to city_loc_2, with truck_0 starting at city_loc_2.
constexpr const char* kTransportPlan =
    "==>\n"
    "0 drive truck_0 city_loc_2 city_loc_1\n"
    "1 pick_up truck_0 city_loc_1 package_0 capacity_0 capacity_1\n"
    "2 drive truck_0 city_loc_1 city_loc_0\n"
    "3 drop truck_0 city_loc_0 package_0 capacity_0 capacity_1\n"
    "4 drive truck_0 city_loc_0 city_loc_1\n"
    "5 pick_up truck_0 city_loc_1 package_1 capacity_0 capacity_1\n"
    "6 drive truck_0 city_loc_1 city_loc_2\n"
    "7 drop truck_0 city_loc_2 package_1 capacity_0 capacity_1\n"
    "root 8 9\n"
    "8 deliver package_0 city_loc_0 -> m_deliver_ordering_0 10 11 12 13\n"
    "10 get_to truck_0 city_loc_1 -> m_drive_to_ordering_0 0\n"
    "11 load truck_0 city_loc_1 package_0 -> m_load_ordering_0 1\n"
    "12 get_to truck_0 city_loc_0 -> m_drive_to_ordering_0 2\n"
    "13 unload truck_0 city_loc_0 package_0 -> m_unload_ordering_0 3\n"
    "9 deliver package_1 city_loc_2 -> m_deliver_ordering_0 14 15 16 17\n"
    "14 get_to truck_0 city_loc_1 -> m_drive_to_ordering_0 4\n"
    "15 load truck_0 city_loc_1 package_1 -> m_load_ordering_0 5\n"
    "16 get_to truck_0 city_loc_2 -> m_drive_to_ordering_0 6\n"
    "17 unload truck_0 city_loc_2 package_1 -> m_unload_ordering_0 7\n"
    "<==\n";

TEST(SharedBenchmarks, TotalOrderTransportPfile01) {
  if (!benchmarks_present()) GTEST_SKIP() << "shared benchmarks not found at " << kRoot;
  const bb::PlanningTask task =
      load("hddl/transport-to/domain.hddl", "hddl/transport-to/pfile01.hddl");
  EXPECT_EQ(verdict(task, kTransportPlan), "valid");
  std::string swapped = kTransportPlan;
  swapped.replace(swapped.find("root 8 9"), 8, "root 9 8");
  EXPECT_EQ(verdict(task, swapped), "valid");  // roots in any order
  std::string wrong_method = kTransportPlan;
  wrong_method.replace(wrong_method.find("m_drive_to_ordering_0 0"), 23,
                       "m_i_am_there_ordering_0 0");
  EXPECT_EQ(verdict(task, wrong_method),
            "plan is not valid: task 10 (get_to truck_0 city_loc_1): no subtask of method "
            "m_i_am_there_ordering_0 matches step 1 (drive truck_0 city_loc_2 city_loc_1) [id 0] "
            "(with ?l = city_loc_1, ?v = truck_0)");
}

// The same deliveries in the partial-order version, roots listed in the
// other order (its :htn has no ordering) and decompositions in any order.
constexpr const char* kPartialOrderTransportPlan =
    "==>\n"
    "0 drive truck-0 city-loc-2 city-loc-1\n"
    "1 pick-up truck-0 city-loc-1 package-0 capacity-0 capacity-1\n"
    "2 drive truck-0 city-loc-1 city-loc-0\n"
    "3 drop truck-0 city-loc-0 package-0 capacity-0 capacity-1\n"
    "4 drive truck-0 city-loc-0 city-loc-1\n"
    "5 pick-up truck-0 city-loc-1 package-1 capacity-0 capacity-1\n"
    "6 drive truck-0 city-loc-1 city-loc-2\n"
    "7 drop truck-0 city-loc-2 package-1 capacity-0 capacity-1\n"
    "root 15 14\n"
    "8 load truck-0 city-loc-1 package-0 -> m-load 1\n"
    "9 unload truck-0 city-loc-0 package-0 -> m-unload 3\n"
    "10 get-to truck-0 city-loc-1 -> m-drive-to 0\n"
    "11 unload truck-0 city-loc-2 package-1 -> m-unload 7\n"
    "12 get-to truck-0 city-loc-0 -> m-drive-to 2\n"
    "13 load truck-0 city-loc-1 package-1 -> m-load 5\n"
    "14 deliver package-0 city-loc-0 -> m-deliver 10 8 12 9\n"
    "15 deliver package-1 city-loc-2 -> m-deliver 16 13 17 11\n"
    "16 get-to truck-0 city-loc-1 -> m-drive-to 4\n"
    "17 get-to truck-0 city-loc-2 -> m-drive-to 6\n"
    "<==\n";

TEST(SharedBenchmarks, PartialOrderTransportPfile01) {
  if (!benchmarks_present()) GTEST_SKIP() << "shared benchmarks not found at " << kRoot;
  const bb::PlanningTask task =
      load("hddl/transport-po/domain.hddl", "hddl/transport-po/pfile01.hddl");
  EXPECT_EQ(verdict(task, kPartialOrderTransportPlan), "valid");
  std::string wrong_method = kPartialOrderTransportPlan;
  wrong_method.replace(wrong_method.find("m-drive-to 2"), 12, "m-drive-to-via 2");
  EXPECT_EQ(verdict(task, wrong_method),
            "plan is not valid: task 12 (get-to truck-0 city-loc-0): method m-drive-to-via has 2 "
            "subtasks, but the task has 1 child");
}

}  // namespace
}  // namespace ipem::solution

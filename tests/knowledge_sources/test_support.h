#pragma once
// What the knowledge source tests share: a tiny lamps task read through the
// PDDL reader and a plan over it with three primitive steps, the folders of
// the test plugins, and the static builds of two of them.

#include <filesystem>
#include <string>

#include "blackboard/plan.h"
#include "knowledge_sources/loader.h"
#include "knowledge_sources/plugin_api.h"
#include "pddl/reader.h"

IPEM_DECLARE_STATIC_PLUGIN(test_good);
IPEM_DECLARE_STATIC_PLUGIN(test_throwing);

namespace ipem::knowledge_sources::testing {

inline constexpr std::string_view kLampsDomain = R"(
(define (domain lamps)
  (:requirements :strips :typing)
  (:types lamp)
  (:predicates (lit ?l - lamp) (dark ?l - lamp))
  (:action switch-on :parameters (?l - lamp)
    :precondition (dark ?l) :effect (and (lit ?l) (not (dark ?l))))
  (:action switch-off :parameters (?l - lamp)
    :precondition (lit ?l) :effect (and (dark ?l) (not (lit ?l)))))
)";

inline constexpr std::string_view kLampsProblem = R"(
(define (problem two-lamps) (:domain lamps)
  (:objects a b - lamp)
  (:init (dark a) (dark b))
  (:goal (and (lit a) (lit b))))
)";

// BEGIN s0, END s1, then s2 = switch-on, s3 = switch-on, s4 = switch-off,
// all unexecuted. Not movable: the plan points at the task.
class LampPlan {
 public:
  LampPlan()
      : task_(pddl::read_strings(kLampsDomain, kLampsProblem, "lamps.pddl", "two-lamps.pddl")),
        plan_(task_) {
    plan_.add_primitive_step(0);
    plan_.add_primitive_step(0);
    plan_.add_primitive_step(1);
  }
  LampPlan(const LampPlan&) = delete;
  LampPlan& operator=(const LampPlan&) = delete;

  blackboard::Plan& plan() { return plan_; }

 private:
  blackboard::PlanningTask task_;
  blackboard::Plan plan_;
};

inline std::filesystem::path plugin_folder(const std::string& name) {
  return std::filesystem::path(IPEM_TEST_PLUGIN_ROOT) / name;
}

inline std::filesystem::path plugin_file(const std::string& folder, const std::string& stem) {
  return plugin_folder(folder) / (stem + std::string(plugin_suffix()));
}

}  // namespace ipem::knowledge_sources::testing

#pragma once
// Helpers shared by the solution tests: the project's example domains and
// plans, and one-line ways to read a plan, get its read error or verdict.

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>

#include "blackboard/schema.h"
#include "pddl/reader.h"
#include "solution/plan_reader.h"
#include "solution/validator.h"

namespace ipem::solution::testing {

inline std::filesystem::path examples_dir() {
  return std::filesystem::path(IPEM_SOURCE_DIR) / "examples";
}
inline std::string domain_file(const std::string& relative) {
  return (examples_dir() / "domains" / relative).string();
}
inline std::string plan_file(const std::string& relative) {
  return (examples_dir() / "plans" / relative).string();
}

inline blackboard::PlanningTask load(const std::string& domain, const std::string& problem) {
  return pddl::read_files(domain_file(domain), domain_file(problem));
}
inline blackboard::PlanningTask sussman() {
  return load("blocks/domain.pddl", "blocks/sussman.pddl");
}
inline blackboard::PlanningTask two_packages() {
  return load("transport/domain.hddl", "transport/two-packages.hddl");
}
inline blackboard::PlanningTask sandy() { return load("dinner/domain.hddl", "dinner/sandy.hddl"); }

// The ReadError's str(), or a text that can never equal an expected message.
inline std::string read_error_of(const std::function<void()>& read) {
  try {
    read();
  } catch (const pddl::ReadError& e) {
    return e.diagnostic().str();
  }
  return "<no ReadError>";
}
inline std::string plan_error(const blackboard::PlanningTask& task, const std::string& text) {
  return read_error_of([&] { read_plan(task, text, "p.plan"); });
}

// "valid" or "plan is not valid: ..." for plan text.
inline std::string verdict(const blackboard::PlanningTask& task, const std::string& text) {
  return validate(task, read_plan(task, text, "p.plan")).str();
}
inline std::string verdict_of_file(const blackboard::PlanningTask& task, const std::string& plan) {
  return validate(task, read_plan_file(task, plan_file(plan))).str();
}

}  // namespace ipem::solution::testing

#pragma once
// What the process effector's tests share: the worlds' commands and a script
// that drives any Effector and records everything it answers, so a run
// against an external world can be compared with the in-process Simulator.

#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "blackboard/schema.h"
#include "sim/effector.h"
#include "sim/process_effector.h"
#include "sim_test_support.h"

namespace ipem::sim::testing {

inline std::string example_path(const std::string& file) {
  return (std::filesystem::path(IPEM_SOURCE_DIR) / "examples" / "domains" / file).string();
}

inline std::vector<std::string> blocks_world(const std::vector<std::string>& options = {}) {
  std::vector<std::string> command = {IPEM_SIM_WORLD, example_path("blocks/domain.pddl"),
                                      example_path("blocks/figure1.pddl")};
  command.insert(command.end(), options.begin(), options.end());
  return command;
}

inline std::vector<std::string> misbehaving_blocks_world(const std::string& mode) {
  return {IPEM_MISBEHAVING_WORLD, mode, example_path("blocks/domain.pddl"),
          example_path("blocks/figure1.pddl")};
}

// Generous enough for a sanitizer build; the hang tests set their own.
inline ProcessEffectorOptions test_options() {
  ProcessEffectorOptions options;
  options.hello_timeout = 5;
  options.response_timeout = 5;
  options.exit_grace = 2;
  return options;
}

// One start's answer, comparable.
inline std::string show(const StartResult& result) {
  if (!result.started()) return "refused " + std::to_string(static_cast<int>(result.status));
  return "started #" + std::to_string(result.execution) + " on " + std::to_string(result.effector);
}

inline std::string show_clock(const Effector& effector) {
  auto next = effector.next_event_time();
  return "now " + std::to_string(effector.now()) + " next " +
         (next ? std::to_string(*next) : std::string("none")) + " free " +
         std::to_string(effector.free_effectors());
}

}  // namespace ipem::sim::testing

#pragma once
// What the scenario tests share: where the example scenarios are, scenario
// text around a body of sections, and checking a refusal's place and reason.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <string_view>

#include "pddl/diagnostic.h"
#include "sim/scenario.h"

namespace ipem::sim::testing {

inline std::filesystem::path scenarios_dir() {
  return std::filesystem::path(IPEM_SOURCE_DIR) / "examples" / "scenarios";
}

// Inline text is read as if it were this file, so that relative paths such
// as "../domains/blocks/domain.pddl" resolve as in the examples.
inline std::filesystem::path inline_file() { return scenarios_dir() / "inline.scenario"; }

// A blocks-world (Figure 1) scenario: `body` starts on line 4.
inline std::string blocks_scenario(std::string_view body) {
  return "(define (scenario test)\n"
         "  (:domain \"../domains/blocks/domain.pddl\")\n"
         "  (:problem \"../domains/blocks/figure1.pddl\")\n" +
         std::string(body) + ")\n";
}

// A dinner-with-Sandy scenario: `body` starts on line 4.
inline std::string dinner_scenario(std::string_view body) {
  return "(define (scenario test)\n"
         "  (:domain \"../domains/dinner/domain.hddl\")\n"
         "  (:problem \"../domains/dinner/sandy.hddl\")\n" +
         std::string(body) + ")\n";
}

// The ReadError that reading `text` throws, checked to be at `where`
// ("line:col" in `file`, or "" for the file as a whole) and to contain
// `reason`.
inline void expect_refused(const std::string& text, const std::string& where,
                           const std::string& reason,
                           const std::filesystem::path& file = inline_file()) {
  try {
    read_scenario_text(text, file);
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const pddl::ReadError& error) {
    const std::string expected_where = file.string() + (where.empty() ? "" : ":" + where);
    EXPECT_EQ(error.diagnostic().where(), expected_where) << error.what();
    EXPECT_NE(error.diagnostic().message.find(reason), std::string::npos)
        << "message: " << error.what() << "\nexpected to contain: " << reason;
  }
}

}  // namespace ipem::sim::testing

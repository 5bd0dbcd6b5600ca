#pragma once
// The conformance kit in a plugin's own GoogleTest suite: one test per check
// of each component, named Conformance_<plugin>.<component>_<check>, whose
// failure message is the check's reasons. Link ipem_conformance_gtest.
//
//   int main(int argc, char** argv) {
//     testing::InitGoogleTest(&argc, argv);
//     ipem::conformance::register_tests(MY_PLUGIN_FILE);
//     return RUN_ALL_TESTS();
//   }

#include <filesystem>
#include <string>

#include "conformance/conformance.h"

namespace ipem::conformance {

// Loads `plugin_file` to learn its components and registers their tests;
// the checks themselves run once, when the first of these tests runs.
// Returns the number of tests registered. Throws InputError when the file
// is not a plugin.
int register_tests(const std::filesystem::path& plugin_file, const Options& options = {});

// In a test body: one failure per failed check of `report`.
void expect_conformant(const Report& report);

}  // namespace ipem::conformance

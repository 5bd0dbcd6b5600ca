// Every domain/problem pair of the shared IPC benchmarks parses and checks:
// one test per benchmark directory, skipped when the folder is absent.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "pddl/reader.h"

namespace ipem::pddl {
namespace {

namespace fs = std::filesystem;

const fs::path kRoot = IPEM_SHARED_BENCHMARKS;
constexpr const char* kAbsent = "absent";

// "pddl/blocks", "hddl/rover-po", ...; one stand-in entry when the folder is
// missing, so that the skip is reported rather than the tests vanishing.
std::vector<std::string> benchmark_directories() {
  std::vector<std::string> dirs;
  std::error_code ec;
  for (const char* language : {"pddl", "hddl"}) {
    if (!fs::is_directory(kRoot / language, ec)) continue;
    for (const auto& entry : fs::directory_iterator(kRoot / language, ec))
      if (entry.is_directory())
        dirs.push_back(std::string(language) + "/" + entry.path().filename().string());
  }
  std::sort(dirs.begin(), dirs.end());
  if (dirs.empty()) dirs.push_back(kAbsent);
  return dirs;
}

class SharedBenchmark : public ::testing::TestWithParam<std::string> {};

TEST_P(SharedBenchmark, EveryProblemParsesAndChecks) {
  if (GetParam() == kAbsent) GTEST_SKIP() << "shared benchmarks not found at " << kRoot;
  const fs::path dir = kRoot / GetParam();
  std::vector<fs::path> domains;
  std::vector<fs::path> problems;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    (name.rfind("domain.", 0) == 0 ? domains : problems).push_back(entry.path());
  }
  ASSERT_EQ(domains.size(), 1u) << "expected one domain.* in " << dir;
  ASSERT_FALSE(problems.empty());
  std::sort(problems.begin(), problems.end());

  // IPC 2020's Transport problems say (:domain domain_htn); the mismatch
  // is read by default and must show up as a warning.
  std::vector<Diagnostic> warnings;
  ReadOptions options;
  options.warnings = &warnings;
  blackboard::Domain domain;
  ASSERT_NO_THROW(domain = read_domain_file(domains[0], options)) << domains[0];
  // Logistics declares `(in ?obj ?obj)`: harmless, and only a warning.
  for (const auto& w : warnings)
    EXPECT_NE(w.message.find("duplicate parameter"), std::string::npos) << w.str();
  warnings.clear();
  const bool hierarchical = GetParam().rfind("hddl/", 0) == 0;
  EXPECT_EQ(domain.is_hierarchical(), hierarchical);
  EXPECT_FALSE(domain.actions.empty());

  for (const fs::path& problem_file : problems) {
    SCOPED_TRACE(problem_file.string());
    try {
      const blackboard::Problem problem = read_problem_file(domain, problem_file, options);
      EXPECT_FALSE(problem.objects.empty());
      EXPECT_FALSE(problem.init.empty());
      EXPECT_EQ(problem.has_htn, hierarchical);
      if (!hierarchical) {
        EXPECT_TRUE(problem.has_goal);
        EXPECT_FALSE(problem.goal.literals.empty());
      } else {
        EXPECT_FALSE(problem.htn.subtasks.empty());
      }
      for (const auto& w : warnings)
        EXPECT_NE(w.message.find("problem is for domain"), std::string::npos) << w.str();
      warnings.clear();
    } catch (const ReadError& e) {
      ADD_FAILURE() << e.what();
    }
  }
}

std::string directory_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = info.param;
  std::replace_if(
      name.begin(), name.end(), [](char c) { return !std::isalnum(c); }, '_');
  return name;
}

INSTANTIATE_TEST_SUITE_P(Ipc, SharedBenchmark, ::testing::ValuesIn(benchmark_directories()),
                         directory_name);

}  // namespace
}  // namespace ipem::pddl

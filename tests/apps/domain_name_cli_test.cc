// A problem naming another domain, as IPC 2020's Transport problems name
// `domain_htn` for `transport`, end to end: `check`, `plan`, `validate` and
// `run` warn once on stderr and go on; `--strict` refuses it (exit 2, the
// problem's file, line and column); `--allow-domain-mismatch` is still
// accepted. Example: examples/domains/courier/mismatch.hddl.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/apps/run_cli_support.h"

namespace ipem::run_cli_test {
namespace {

std::string courier(const std::string& file) {
  return (fs::path(IPEM_SOURCE_DIR) / "examples" / "domains" / "courier" / file).string();
}

const std::string& mismatch() {
  static const std::string path = courier("mismatch.hddl");
  return path;
}

std::string warning() {
  return mismatch() +
         ":5:12: warning: problem is for domain 'courier_htn', but the domain is 'Courier' (read "
         "anyway; --strict refuses it)\n";
}

std::string error() {
  return mismatch() +
         ":5:12: error: problem is for domain 'courier_htn', but the domain is 'Courier' "
         "(refused under --strict)\n";
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// A scenario over the mismatched pair; the simulator's defaults do the rest.
std::string mismatch_scenario() {
  const std::string file = temp_path("mismatch.scenario");
  std::ofstream(file) << "(define (scenario mismatch)\n  (:domain \"" << courier("domain.hddl")
                      << "\")\n  (:problem \"" << mismatch() << "\")\n  (:horizon 100))\n";
  return file;
}

TEST(DomainNameCli, CheckWarnsOnceAndStrictRefuses) {
  const Result read = ipem({"check", courier("domain.hddl"), mismatch()});
  EXPECT_EQ(read.exit_code, 0) << read.err;
  EXPECT_EQ(read.err, warning());
  EXPECT_TRUE(read.out.ends_with("ok\n")) << read.out;

  const Result strict = ipem({"check", "--strict", courier("domain.hddl"), mismatch()});
  EXPECT_EQ(strict.exit_code, 2);
  EXPECT_EQ(strict.out, "");
  EXPECT_EQ(strict.err, error());
}

TEST(DomainNameCli, PlanAndValidateWarnOnceAndStrictRefuses) {
  const std::string plan = temp_path("mismatch.plan");
  const Result planned = ipem({"plan", courier("domain.hddl"), mismatch(), "-o", plan});
  ASSERT_EQ(planned.exit_code, 0) << planned.err;
  EXPECT_TRUE(planned.err.starts_with(warning())) << planned.err;
  EXPECT_EQ(count(planned.err, "warning:"), 1u) << planned.err;

  for (const char* option : {"--case-sensitive", "--allow-domain-mismatch"}) {
    const Result valid = ipem({"validate", option, courier("domain.hddl"), mismatch(), plan});
    EXPECT_EQ(valid.exit_code, 0) << valid.err;
    EXPECT_EQ(valid.out, "valid\n");
    EXPECT_EQ(valid.err, warning());
  }

  const Result strict_plan = ipem({"plan", "--strict", courier("domain.hddl"), mismatch()});
  EXPECT_EQ(strict_plan.exit_code, 2);
  EXPECT_EQ(strict_plan.out, "");
  EXPECT_EQ(strict_plan.err, error());
  const Result strict_validate =
      ipem({"validate", "--strict", courier("domain.hddl"), mismatch(), plan});
  EXPECT_EQ(strict_validate.exit_code, 2);
  EXPECT_EQ(strict_validate.err, error());
  fs::remove(plan);
}

TEST(DomainNameCli, RunWarnsOnceAndStrictRefuses) {
  const std::string file = mismatch_scenario();
  const Result ran = ipem({"run", "--quiet", file});
  EXPECT_EQ(ran.exit_code, 0) << ran.out << ran.err;
  EXPECT_TRUE(ran.err.starts_with(warning())) << ran.err;
  EXPECT_EQ(count(ran.err, "warning:"), 1u) << ran.err;
  EXPECT_EQ(outcome_line(ran.err).rfind("goals achieved", 0), 0u) << ran.err;

  const Result strict = ipem({"run", "--strict", file});
  EXPECT_EQ(strict.exit_code, 2);
  EXPECT_EQ(strict.err, error());
  fs::remove(file);
}

TEST(DomainNameCli, StrictAndAllowContradictEachOther) {
  for (const char* name : {"check", "plan", "validate", "run"}) {
    const std::string command = name;
    std::vector<std::string> args{command, "--strict", "--allow-domain-mismatch",
                                  courier("domain.hddl"), mismatch()};
    if (command == "validate") args.push_back("plan.txt");
    if (command == "run") args = {command, "--strict", "--allow-domain-mismatch", "x.scenario"};
    const Result r = ipem(args);
    EXPECT_EQ(r.exit_code, 2) << command;
    EXPECT_TRUE(r.err.starts_with("ipem: " + command +
                                  ": --strict and --allow-domain-mismatch contradict each other\n"))
        << r.err;
  }
}

}  // namespace
}  // namespace ipem::run_cli_test

// Every built-in plugin of this build passes every conformance check, and
// the sample plans hold every built-in flaw class.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/conformance/conformance_test_support.h"

namespace ipem::conformance {
namespace {

using testing::builtin_plugin_files;
using testing::default_kit;
using testing::text_of;

TEST(Samples, CoverEveryBuiltInFlawClass) {
  EXPECT_TRUE(default_kit().samples().missing_classes().empty());
  EXPECT_GE(default_kit().samples().samples().size(), 10u);
  for (std::size_t i = 0; i < default_kit().samples().samples().size(); ++i)
    EXPECT_NO_THROW(default_kit().samples().build(i)) << i;
}

TEST(Samples, LargePlanHasTheStepsAsked) {
  const blackboard::Plan plan = default_kit().samples().large_plan(0, 1000);
  EXPECT_GE(plan.live_steps().size(), 1000u);
}

class BuiltinPlugin : public ::testing::TestWithParam<std::filesystem::path> {};

TEST_P(BuiltinPlugin, PassesEveryCheck) {
  const Report report = default_kit().check(GetParam());
  EXPECT_TRUE(report.passed()) << text_of(report);
  EXPECT_FALSE(report.components.empty());
  for (const ComponentReport& component : report.components)
    EXPECT_GE(component.checks.size(), 5u) << component.name;
}

INSTANTIATE_TEST_SUITE_P(Conformance, BuiltinPlugin, ::testing::ValuesIn(builtin_plugin_files()),
                         [](const ::testing::TestParamInfo<std::filesystem::path>& info) {
                           return info.param.stem().string();
                         });

TEST(Kit, RefusesWhatIsNotAPlugin) {
  try {
    default_kit().check(IPEM_NOT_A_PLUGIN);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not-a-plugin.so: cannot be loaded"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(default_kit().check("/no/such/plugin.so"), InputError);
}

TEST(Kit, RefusesAMissingTask) {
  Options options;
  options.tasks.push_back({"/no/such/domain.pddl", "/no/such/problem.pddl"});
  try {
    const Kit kit(options);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/domain.pddl: no such file"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ipem::conformance

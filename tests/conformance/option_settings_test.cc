// The settings the option-variation checks try: every other legal value an
// option can take, within sensible bounds, never the default.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "conformance/checks.h"

namespace ipem::conformance {
namespace {

namespace ks = ipem::knowledge_sources;
using Settings = std::vector<std::string>;

TEST(OptionSettings, EnumTakesEveryOtherChoice) {
  EXPECT_EQ(option_settings(ks::enum_option("mode", {"a", "b", "c"}, "b", "help")),
            (Settings{"mode=a", "mode=c"}));
}

TEST(OptionSettings, BoolTakesTheOtherValue) {
  EXPECT_EQ(option_settings(ks::bool_option("on", true, "help")), (Settings{"on=false"}));
  EXPECT_EQ(option_settings(ks::bool_option("on", false, "help")), (Settings{"on=true"}));
}

TEST(OptionSettings, IntTakesTheEndsOfItsRange) {
  EXPECT_EQ(option_settings(ks::int_option("cost", 1, "help", 0, 10)),
            (Settings{"cost=0", "cost=10"}));
  EXPECT_EQ(option_settings(ks::int_option("cost", 0, "help", 0, 10)), (Settings{"cost=10"}));
  // Unbounded: the default -/+ 1000; a huge range: clamped to a million.
  EXPECT_EQ(option_settings(ks::int_option("n", 5, "help")), (Settings{"n=-995", "n=1005"}));
  EXPECT_EQ(option_settings(ks::int_option("n", 5, "help", 0, 100'000'000)),
            (Settings{"n=0", "n=1000000"}));
  EXPECT_EQ(option_settings(ks::int_option("n", 5, "help", 1)), (Settings{"n=1", "n=1005"}));
}

TEST(OptionSettings, DoubleTakesTheEndsOfItsRange) {
  EXPECT_EQ(option_settings(ks::double_option("w", 1.0, "help", 0.0, 100.0)),
            (Settings{"w=0", "w=100"}));
  EXPECT_EQ(option_settings(ks::double_option("w", 0.5, "help", 0.25)),
            (Settings{"w=0.25", "w=1000.5"}));
}

TEST(OptionSettings, StringKeepsItsDefault) {
  EXPECT_TRUE(option_settings(ks::string_option("name", "x", "help")).empty());
}

}  // namespace
}  // namespace ipem::conformance

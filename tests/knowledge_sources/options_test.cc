#include "knowledge_sources/options.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace ipem::knowledge_sources {
namespace {

constexpr std::string_view kOwner = "knowledge source 'demo' (plugin 'demo-plugin')";

std::vector<OptionSpec> demo_specs() {
  return {bool_option("verbose", false, "Say more."), int_option("depth", 3, "How deep.", 0, 10),
          double_option("weight", 1.5, "How heavy.", 0.0), string_option("label", "x", "A name."),
          enum_option("order", {"fewest", "most"}, "fewest", "Which first.")};
}

OptionValues parse(std::vector<std::string> settings) {
  const auto specs = demo_specs();
  return OptionValues::parse(kOwner, specs, settings);
}

// The message of the OptionError that parsing `settings` throws.
std::string parse_error(std::vector<std::string> settings) {
  try {
    parse(std::move(settings));
  } catch (const OptionError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string prefixed(const std::string& rest) { return std::string(kOwner) + ": " + rest; }

TEST(OptionValues, DefaultsWhenNothingIsSet) {
  const OptionValues values = parse({});
  EXPECT_FALSE(values.get_bool("verbose"));
  EXPECT_EQ(values.get_int("depth"), 3);
  EXPECT_DOUBLE_EQ(values.get_double("weight"), 1.5);
  EXPECT_EQ(values.get_string("label"), "x");
  EXPECT_EQ(values.get_string("order"), "fewest");
  EXPECT_FALSE(values.given("depth"));
  EXPECT_TRUE(values.has("depth"));
  EXPECT_FALSE(values.has("size"));
  EXPECT_EQ(values.to_string(), "verbose=false depth=3 weight=1.5 label=x order=fewest");
}

TEST(OptionValues, ParsesEveryType) {
  const OptionValues values =
      parse({"verbose=Yes", "depth=10", "weight=0", "label=a=b", "order=most"});
  EXPECT_TRUE(values.get_bool("verbose"));
  EXPECT_EQ(values.get_int("depth"), 10);
  EXPECT_DOUBLE_EQ(values.get_double("weight"), 0.0);
  EXPECT_EQ(values.get_string("label"), "a=b");  // only the first '=' splits
  EXPECT_EQ(values.get_string("order"), "most");
  EXPECT_TRUE(values.given("depth"));
  EXPECT_FALSE(parse({"verbose=off"}).get_bool("verbose"));
  EXPECT_EQ(parse({"depth=-0"}).get_int("depth"), 0);
  EXPECT_DOUBLE_EQ(parse({"weight=2.5e1"}).get_double("weight"), 25.0);
  EXPECT_EQ(parse({"label="}).get_string("label"), "");
}

TEST(OptionValues, RefusesMalformedSettings) {
  EXPECT_EQ(parse_error({"depth"}), prefixed("setting 'depth' is not of the form name=value"));
  EXPECT_EQ(parse_error({"size=3"}),
            prefixed("unknown option 'size' (options: verbose, depth, weight, label, order)"));
  EXPECT_EQ(parse_error({"depth=1", "depth=2"}), prefixed("option 'depth' is given twice"));
  try {
    OptionValues::parse("strategy 'plain' (plugin 'p')", {}, std::vector<std::string>{"x=1"});
    FAIL() << "no error";
  } catch (const OptionError& e) {
    EXPECT_STREQ(e.what(), "strategy 'plain' (plugin 'p'): unknown option 'x' (it has no options)");
  }
}

TEST(OptionValues, RefusesBadValues) {
  EXPECT_EQ(parse_error({"verbose=maybe"}),
            prefixed("option 'verbose': expected true or false, got 'maybe'"));
  EXPECT_EQ(parse_error({"depth=3.5"}), prefixed("option 'depth': expected an integer, got '3.5'"));
  EXPECT_EQ(parse_error({"depth="}), prefixed("option 'depth': expected an integer, got ''"));
  EXPECT_EQ(parse_error({"weight=abc"}), prefixed("option 'weight': expected a number, got 'abc'"));
  EXPECT_EQ(parse_error({"weight=inf"}),
            prefixed("option 'weight': expected a finite number, got 'inf'"));
  EXPECT_EQ(parse_error({"order=least"}),
            prefixed("option 'order': 'least' is not one of: fewest, most"));
}

TEST(OptionValues, RefusesValuesOutOfRange) {
  EXPECT_EQ(parse_error({"depth=11"}),
            prefixed("option 'depth': '11' is out of range: must be in [0, 10]"));
  EXPECT_EQ(parse_error({"depth=-1"}),
            prefixed("option 'depth': '-1' is out of range: must be in [0, 10]"));
  EXPECT_EQ(parse_error({"depth=99999999999999999999"}),
            prefixed("option 'depth': '99999999999999999999' is out of range of a 64-bit integer"));
  EXPECT_EQ(parse_error({"weight=-0.5"}),
            prefixed("option 'weight': '-0.5' is out of range: must be >= 0"));
  EXPECT_EQ(parse_error({"weight=1e400"}),
            prefixed("option 'weight': '1e400' is out of range of a double"));
}

TEST(OptionValues, GettersCatchComponentBugs) {
  const OptionValues values = parse({});
  EXPECT_THROW(values.get_bool("size"), std::logic_error);
  EXPECT_THROW(values.get_int("verbose"), std::logic_error);
  EXPECT_THROW(values.get_string("depth"), std::logic_error);
  EXPECT_THROW(values.get_double("depth"), std::logic_error);
  try {
    values.get_int("weight");
    FAIL() << "no error";
  } catch (const std::logic_error& e) {
    EXPECT_STREQ(e.what(), "option 'weight' is of type double, not int");
  }
}

TEST(OptionSpecs, CheckFindsMalformedSpecs) {
  for (const OptionSpec& spec : demo_specs()) EXPECT_EQ(check_option_spec(spec), std::nullopt);
  OptionSpec spec = int_option("depth", 3, "help");
  spec.default_value = "three";
  EXPECT_EQ(check_option_spec(spec),
            "option 'depth': bad default: expected an integer, got 'three'");
  EXPECT_EQ(check_option_spec(int_option("depth", 30, "help", 0, 10)),
            "option 'depth': bad default: '30' is out of range: must be in [0, 10]");
  EXPECT_EQ(check_option_spec(enum_option("order", {}, "x", "help")),
            "option 'order': enum has no choices");
  EXPECT_EQ(check_option_spec(double_option("w", 1, "help", 2.0, 1.0)),
            "option 'w': minimum is above maximum");
  spec = string_option("label", "x", "help");
  spec.minimum = 0;
  EXPECT_EQ(check_option_spec(spec), "option 'label': only int and double options have bounds");
  spec = string_option("label", "x", "help");
  spec.choices = {"x"};
  EXPECT_EQ(check_option_spec(spec), "option 'label': only enum options have choices");
  EXPECT_EQ(check_option_spec(bool_option("two words", true, "help")),
            "option name 'two words' must be non-empty letters, digits, '-' and '_'");
  EXPECT_EQ(check_option_spec(bool_option("", true, "help")),
            "option name '' must be non-empty letters, digits, '-' and '_'");
}

TEST(OptionSpecs, DescribeTypeForListings) {
  const auto specs = demo_specs();
  EXPECT_EQ(describe_option_type(specs[0]), "bool");
  EXPECT_EQ(describe_option_type(specs[1]), "int in [0, 10]");
  EXPECT_EQ(describe_option_type(specs[2]), "double >= 0");
  EXPECT_EQ(describe_option_type(specs[3]), "string");
  EXPECT_EQ(describe_option_type(specs[4]), "enum {fewest, most}");
  EXPECT_EQ(describe_option_type(int_option("n", 0, "help", std::nullopt, 5)), "int <= 5");
  EXPECT_EQ(specs[2].default_value, "1.5");
  EXPECT_EQ(specs[0].default_value, "false");
}

}  // namespace
}  // namespace ipem::knowledge_sources

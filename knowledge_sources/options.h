#pragma once
// Options of knowledge sources and strategies. A component declares its
// options once, as OptionSpecs in its info; the host parses the user's
// `key=value` settings against them and `ipem plugins` lists them, so help
// text, defaults and error messages all come from that one declaration.

#include <boost/config.hpp>

#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace ipem::knowledge_sources {

enum class OptionType : std::uint8_t { kBool, kInt, kDouble, kString, kEnum };

// "bool", "int", "double", "string", "enum".
std::string_view to_string(OptionType type);

// One option of a component. The default is text, parsed exactly like a
// user's setting, so a listing shows what the user would type. Enums list
// their choices; int and double options may bound their values (inclusive;
// an int's bounds are compared as doubles).
struct OptionSpec {
  std::string name;
  OptionType type = OptionType::kString;
  std::string default_value;
  std::string help;
  std::vector<std::string> choices;  // kEnum only
  std::optional<double> minimum;     // kInt, kDouble only
  std::optional<double> maximum;
  // Non-empty for a setting several knowledge sources must read alike
  // (e.g. "conflict-reading": execute refuses to start a step in a conflict
  // as linearize defines it). In a run, every option of the loaded sources
  // with the same agreement takes one value: a host given one of them sets
  // the others alike and refuses values that disagree
  // (Registry::agreeing_settings). Options that agree must have the same
  // type and choices; the registry refuses a plugin whose do not.
  std::string agreement;

  friend bool operator==(const OptionSpec&, const OptionSpec&) = default;
};

// `spec` with `agreement` set, for declarations:
// agreeing(enum_option("codesignation", ...), "conflict-reading").
OptionSpec agreeing(OptionSpec spec, std::string agreement);

// Shorthands for plugin authors.
OptionSpec bool_option(std::string name, bool default_value, std::string help);
OptionSpec int_option(std::string name, std::int64_t default_value, std::string help,
                      std::optional<std::int64_t> minimum = std::nullopt,
                      std::optional<std::int64_t> maximum = std::nullopt);
OptionSpec double_option(std::string name, double default_value, std::string help,
                         std::optional<double> minimum = std::nullopt,
                         std::optional<double> maximum = std::nullopt);
OptionSpec string_option(std::string name, std::string default_value, std::string help);
OptionSpec enum_option(std::string name, std::vector<std::string> choices,
                       std::string default_value, std::string help);

// The type as a listing shows it: "int in [0, 10]", "double >= 0",
// "enum {fewest, most}", "bool", "string".
std::string describe_option_type(const OptionSpec& spec);

// Why a spec is malformed (empty or badly spelt name, enum without choices,
// bounds on a non-numeric option, a default that does not parse), or nullopt
// when it is fine. The registry refuses components with malformed specs.
std::optional<std::string> check_option_spec(const OptionSpec& spec);

// A user's setting that does not fit the component's options. The message
// names the component, the option and the reason.
class BOOST_SYMBOL_VISIBLE OptionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

using OptionValue = std::variant<bool, std::int64_t, double, std::string>;

// The parsed options of one component instance: every declared option has a
// value, the user's or its default. The getters are what a factory calls;
// asking for an undeclared option or with the wrong type is a bug in the
// component and throws std::logic_error.
class BOOST_SYMBOL_VISIBLE OptionValues {
 public:
  OptionValues() = default;  // a component without options

  // Parses `settings`, each "name=value", against `specs`. `owner` opens
  // every error message, e.g. "knowledge source 'x' (plugin 'y')". Throws
  // OptionError on a setting without '=', an unknown name, a name given
  // twice, or a value that is malformed or out of range. The specs are
  // assumed valid (check_option_spec).
  static OptionValues parse(std::string_view owner, std::span<const OptionSpec> specs,
                            std::span<const std::string> settings);

  bool get_bool(std::string_view name) const;
  std::int64_t get_int(std::string_view name) const;
  double get_double(std::string_view name) const;
  // String and enum options.
  const std::string& get_string(std::string_view name) const;
  // True when the user set the option rather than leaving its default.
  bool given(std::string_view name) const;
  bool has(std::string_view name) const;

  // "name=value" pairs in declaration order, space separated, for traces.
  std::string to_string() const;

 private:
  struct Entry {
    std::string name;
    OptionType type = OptionType::kString;
    OptionValue value;
    bool given = false;
  };
  const Entry& entry(std::string_view name, OptionType type) const;
  const Entry& entry(std::string_view name, OptionType type, OptionType alternative) const;

  std::vector<Entry> entries_;
};

}  // namespace ipem::knowledge_sources

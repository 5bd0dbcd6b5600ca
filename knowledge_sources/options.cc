#include "knowledge_sources/options.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <system_error>

namespace ipem::knowledge_sources {
namespace {

std::string in_quotes(std::string_view text) { return "'" + std::string(text) + "'"; }

std::string format_number(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& item : items) {
    if (!out.empty()) out += ", ";
    out += item;
  }
  return out;
}

bool valid_name(std::string_view name) {
  if (name.empty()) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
           c == '_';
  });
}

std::string lowered(std::string_view text) {
  std::string out(text);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

// The bounds of a numeric spec as a phrase: "must be >= 0", "must be in [0, 1]".
std::string bounds_phrase(const OptionSpec& spec) {
  if (spec.minimum && spec.maximum)
    return "must be in [" + format_number(*spec.minimum) + ", " + format_number(*spec.maximum) +
           "]";
  if (spec.minimum) return "must be >= " + format_number(*spec.minimum);
  return "must be <= " + format_number(*spec.maximum);
}

bool within_bounds(const OptionSpec& spec, double value) {
  return (!spec.minimum || value >= *spec.minimum) && (!spec.maximum || value <= *spec.maximum);
}

struct Parsed {
  std::optional<OptionValue> value;
  std::string reason;  // when value is empty
};

Parsed failure(std::string reason) { return Parsed{std::nullopt, std::move(reason)}; }

// Parses one value text as `spec` says; the reason names the text, not the
// option, so callers can prefix either a setting or a default.
Parsed parse_value(const OptionSpec& spec, std::string_view text) {
  switch (spec.type) {
    case OptionType::kBool: {
      const std::string word = lowered(text);
      if (word == "true" || word == "1" || word == "yes" || word == "on") return {true, {}};
      if (word == "false" || word == "0" || word == "no" || word == "off") return {false, {}};
      return failure("expected true or false, got " + in_quotes(text));
    }
    case OptionType::kInt: {
      std::int64_t value = 0;
      const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
      if (error == std::errc::result_out_of_range)
        return failure(in_quotes(text) + " is out of range of a 64-bit integer");
      if (error != std::errc() || end != text.data() + text.size() || text.empty())
        return failure("expected an integer, got " + in_quotes(text));
      if (!within_bounds(spec, static_cast<double>(value)))
        return failure(in_quotes(text) + " is out of range: " + bounds_phrase(spec));
      return {value, {}};
    }
    case OptionType::kDouble: {
      double value = 0;
      const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
      if (error == std::errc::result_out_of_range)
        return failure(in_quotes(text) + " is out of range of a double");
      if (error != std::errc() || end != text.data() + text.size() || text.empty())
        return failure("expected a number, got " + in_quotes(text));
      if (!std::isfinite(value)) return failure("expected a finite number, got " + in_quotes(text));
      if (!within_bounds(spec, value))
        return failure(in_quotes(text) + " is out of range: " + bounds_phrase(spec));
      return {value, {}};
    }
    case OptionType::kString:
      return {std::string(text), {}};
    case OptionType::kEnum:
      if (std::find(spec.choices.begin(), spec.choices.end(), text) == spec.choices.end())
        return failure(in_quotes(text) + " is not one of: " + join(spec.choices));
      return {std::string(text), {}};
  }
  return failure("unknown option type");
}

}  // namespace

std::string_view to_string(OptionType type) {
  switch (type) {
    case OptionType::kBool:
      return "bool";
    case OptionType::kInt:
      return "int";
    case OptionType::kDouble:
      return "double";
    case OptionType::kString:
      return "string";
    case OptionType::kEnum:
      return "enum";
  }
  return "?";
}

OptionSpec bool_option(std::string name, bool default_value, std::string help) {
  return OptionSpec{std::move(name),
                    OptionType::kBool,
                    default_value ? "true" : "false",
                    std::move(help),
                    {},
                    std::nullopt,
                    std::nullopt,
                    {}};
}

OptionSpec int_option(std::string name, std::int64_t default_value, std::string help,
                      std::optional<std::int64_t> minimum, std::optional<std::int64_t> maximum) {
  OptionSpec spec{std::move(name),
                  OptionType::kInt,
                  std::to_string(default_value),
                  std::move(help),
                  {},
                  std::nullopt,
                  std::nullopt,
                  {}};
  if (minimum) spec.minimum = static_cast<double>(*minimum);
  if (maximum) spec.maximum = static_cast<double>(*maximum);
  return spec;
}

OptionSpec double_option(std::string name, double default_value, std::string help,
                         std::optional<double> minimum, std::optional<double> maximum) {
  return OptionSpec{std::move(name),
                    OptionType::kDouble,
                    format_number(default_value),
                    std::move(help),
                    {},
                    minimum,
                    maximum,
                    {}};
}

OptionSpec string_option(std::string name, std::string default_value, std::string help) {
  return OptionSpec{std::move(name),
                    OptionType::kString,
                    std::move(default_value),
                    std::move(help),
                    {},
                    std::nullopt,
                    std::nullopt,
                    {}};
}

OptionSpec enum_option(std::string name, std::vector<std::string> choices,
                       std::string default_value, std::string help) {
  return OptionSpec{std::move(name),
                    OptionType::kEnum,
                    std::move(default_value),
                    std::move(help),
                    std::move(choices),
                    std::nullopt,
                    std::nullopt,
                    {}};
}

std::string describe_option_type(const OptionSpec& spec) {
  std::string text(to_string(spec.type));
  if (spec.type == OptionType::kEnum) return text + " {" + join(spec.choices) + "}";
  if (spec.type != OptionType::kInt && spec.type != OptionType::kDouble) return text;
  if (spec.minimum && spec.maximum)
    return text + " in [" + format_number(*spec.minimum) + ", " + format_number(*spec.maximum) +
           "]";
  if (spec.minimum) return text + " >= " + format_number(*spec.minimum);
  if (spec.maximum) return text + " <= " + format_number(*spec.maximum);
  return text;
}

std::optional<std::string> check_option_spec(const OptionSpec& spec) {
  if (!valid_name(spec.name))
    return "option name " + in_quotes(spec.name) +
           " must be non-empty letters, digits, '-' and '_'";
  const std::string option = "option " + in_quotes(spec.name) + ": ";
  if (spec.type == OptionType::kEnum && spec.choices.empty()) return option + "enum has no choices";
  if (spec.type != OptionType::kEnum && !spec.choices.empty())
    return option + "only enum options have choices";
  const bool numeric = spec.type == OptionType::kInt || spec.type == OptionType::kDouble;
  if (!numeric && (spec.minimum || spec.maximum))
    return option + "only int and double options have bounds";
  if (spec.minimum && spec.maximum && *spec.minimum > *spec.maximum)
    return option + "minimum is above maximum";
  const Parsed parsed = parse_value(spec, spec.default_value);
  if (!parsed.value) return option + "bad default: " + parsed.reason;
  if (!spec.agreement.empty() && !valid_name(spec.agreement))
    return option + "agreement " + in_quotes(spec.agreement) +
           " must be letters, digits, '-' and '_'";
  return std::nullopt;
}

OptionSpec agreeing(OptionSpec spec, std::string agreement) {
  spec.agreement = std::move(agreement);
  return spec;
}

OptionValues OptionValues::parse(std::string_view owner, std::span<const OptionSpec> specs,
                                 std::span<const std::string> settings) {
  OptionValues values;
  for (const OptionSpec& spec : specs) {
    Parsed parsed = parse_value(spec, spec.default_value);
    if (!parsed.value)
      throw OptionError(std::string(owner) + ": option " + in_quotes(spec.name) +
                        ": bad default: " + parsed.reason);
    values.entries_.push_back(Entry{spec.name, spec.type, std::move(*parsed.value), false});
  }
  for (const std::string& setting : settings) {
    const std::size_t equals = setting.find('=');
    if (equals == std::string::npos)
      throw OptionError(std::string(owner) + ": setting " + in_quotes(setting) +
                        " is not of the form name=value");
    const std::string_view name = std::string_view(setting).substr(0, equals);
    const std::string_view text = std::string_view(setting).substr(equals + 1);
    const auto spec = std::find_if(specs.begin(), specs.end(),
                                   [&](const OptionSpec& s) { return s.name == name; });
    if (spec == specs.end()) {
      std::vector<std::string> names;
      for (const OptionSpec& s : specs) names.push_back(s.name);
      throw OptionError(
          std::string(owner) + ": unknown option " + in_quotes(name) +
          (names.empty() ? " (it has no options)" : " (options: " + join(names) + ")"));
    }
    Entry& entry = values.entries_[static_cast<std::size_t>(spec - specs.begin())];
    if (entry.given)
      throw OptionError(std::string(owner) + ": option " + in_quotes(name) + " is given twice");
    Parsed parsed = parse_value(*spec, text);
    if (!parsed.value)
      throw OptionError(std::string(owner) + ": option " + in_quotes(name) + ": " + parsed.reason);
    entry.value = std::move(*parsed.value);
    entry.given = true;
  }
  return values;
}

const OptionValues::Entry& OptionValues::entry(std::string_view name, OptionType type) const {
  return entry(name, type, type);
}

const OptionValues::Entry& OptionValues::entry(std::string_view name, OptionType type,
                                               OptionType alternative) const {
  const auto found = std::find_if(entries_.begin(), entries_.end(),
                                  [&](const Entry& e) { return e.name == name; });
  if (found == entries_.end())
    throw std::logic_error("option " + in_quotes(name) + " is not declared");
  if (found->type != type && found->type != alternative)
    throw std::logic_error("option " + in_quotes(name) + " is of type " +
                           std::string(knowledge_sources::to_string(found->type)) + ", not " +
                           std::string(knowledge_sources::to_string(type)));
  return *found;
}

bool OptionValues::get_bool(std::string_view name) const {
  return std::get<bool>(entry(name, OptionType::kBool).value);
}

std::int64_t OptionValues::get_int(std::string_view name) const {
  return std::get<std::int64_t>(entry(name, OptionType::kInt).value);
}

double OptionValues::get_double(std::string_view name) const {
  return std::get<double>(entry(name, OptionType::kDouble).value);
}

const std::string& OptionValues::get_string(std::string_view name) const {
  return std::get<std::string>(entry(name, OptionType::kString, OptionType::kEnum).value);
}

bool OptionValues::given(std::string_view name) const {
  const auto found = std::find_if(entries_.begin(), entries_.end(),
                                  [&](const Entry& e) { return e.name == name; });
  return found != entries_.end() && found->given;
}

bool OptionValues::has(std::string_view name) const {
  return std::any_of(entries_.begin(), entries_.end(),
                     [&](const Entry& e) { return e.name == name; });
}

std::string OptionValues::to_string() const {
  std::ostringstream out;
  for (const Entry& e : entries_) {
    if (&e != &entries_.front()) out << " ";
    out << e.name << "=";
    std::visit(
        [&](const auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, bool>) {
            out << (v ? "true" : "false");
          } else if constexpr (std::is_same_v<T, double>) {
            out << format_number(v);
          } else {
            out << v;
          }
        },
        e.value);
  }
  return out.str();
}

}  // namespace ipem::knowledge_sources

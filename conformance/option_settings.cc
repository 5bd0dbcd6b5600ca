// option_settings (checks.h): the other legal settings of an option that
// the knowledge-source checks try, one option at a time.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <exception>
#include <span>
#include <string>
#include <vector>

#include "conformance/checks.h"

namespace ipem::conformance {

namespace ks = ipem::knowledge_sources;

std::vector<std::string> option_settings(const ks::OptionSpec& spec) {
  constexpr double kLimit = 1'000'000;
  constexpr double kUnbounded = 1'000;
  std::vector<std::string> values;
  ks::OptionValues defaults;
  try {
    defaults = ks::OptionValues::parse("option", std::span(&spec, 1), {});
  } catch (const std::exception&) {
    return {};  // a bad default fails metadata
  }
  // An end of the declared range, kept within kLimit and within the range.
  const auto end = [&](std::optional<double> bound, double fallback) {
    double v = std::clamp(bound.value_or(fallback), -kLimit, kLimit);
    if (spec.minimum) v = std::max(v, *spec.minimum);
    if (spec.maximum) v = std::min(v, *spec.maximum);
    return v;
  };
  switch (spec.type) {
    case ks::OptionType::kEnum:
      for (const std::string& choice : spec.choices)
        if (choice != defaults.get_string(spec.name)) values.push_back(choice);
      break;
    case ks::OptionType::kBool:
      values.emplace_back(defaults.get_bool(spec.name) ? "false" : "true");
      break;
    case ks::OptionType::kInt: {
      const double d = static_cast<double>(defaults.get_int(spec.name));
      for (double v : {std::ceil(end(spec.minimum, d - kUnbounded)),
                       std::floor(end(spec.maximum, d + kUnbounded))})
        if (v != d) values.push_back(std::to_string(static_cast<long long>(v)));
      break;
    }
    case ks::OptionType::kDouble: {
      const double d = defaults.get_double(spec.name);
      for (double v : {end(spec.minimum, d - kUnbounded), end(spec.maximum, d + kUnbounded)}) {
        if (v == d) continue;
        char text[32];
        const auto written = std::to_chars(text, text + sizeof text, v);
        values.emplace_back(text, written.ptr);
      }
      break;
    }
    case ks::OptionType::kString:
      break;
  }
  std::vector<std::string> settings;
  for (const std::string& value : values) {
    const std::string setting = spec.name + "=" + value;
    if (std::find(settings.begin(), settings.end(), setting) != settings.end()) continue;
    try {  // only legal values
      ks::OptionValues::parse("option", std::span(&spec, 1), std::span(&setting, 1));
      settings.push_back(setting);
    } catch (const std::exception&) {
    }
  }
  return settings;
}

}  // namespace ipem::conformance

#include "apps/arguments.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <utility>

#include "apps/command.h"

namespace ipem::apps {

BadValue::BadValue(const std::string& needs)
    : po::error_with_option_name("%canonical_option% " + needs), needs_(needs) {}

Setting::Setting(std::function<void(const std::string&)> apply)
    : po::typed_value<std::string>(nullptr), apply_(std::move(apply)) {}

void Setting::xparse(boost::any& value_store, const std::vector<std::string>& tokens) const {
  const std::string value = tokens.empty() ? std::string() : tokens.front();
  apply_(value);
  value_store = value;  // replaces an earlier occurrence's, which Boost would refuse
}

Setting* Setting::when_missing(std::string what) {
  missing_ = std::move(what);
  return this;
}

Setting* text(const std::string& value_name, std::function<void(const std::string&)> apply) {
  auto* setting = new Setting(std::move(apply));  // the options_description owns it
  setting->value_name(value_name);
  return setting;
}

Setting* text(const std::string& value_name, std::string& target) {
  return text(value_name, [&target](const std::string& value) { target = value; });
}

Setting* text(const std::string& value_name, std::optional<std::string>& target) {
  return text(value_name, [&target](const std::string& value) { target = value; });
}

Setting* path(const std::string& value_name, std::function<void(const std::string&)> apply) {
  return text(value_name, std::move(apply))->when_missing("a " + value_name);
}

Setting* path(const std::string& value_name, std::optional<std::string>& target) {
  return path(value_name, [&target](const std::string& value) { target = value; });
}

Setting* list(const std::string& value_name, std::vector<std::string>& target) {
  return text(value_name, [&target](const std::string& value) { target.push_back(value); });
}

Setting* flag(bool& target) {
  Setting* setting = text("", [&target](const std::string&) { target = true; });
  setting->zero_tokens();
  return setting;
}

double parse_number(const std::string& text, double minimum, double maximum) {
  double value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, error] = std::from_chars(text.data(), end, value);
  if (error != std::errc() || ptr != end || !std::isfinite(value) || value < minimum ||
      value > maximum) {
    std::ostringstream bounds;
    bounds << std::setprecision(15);
    if (maximum < std::numeric_limits<double>::max())
      bounds << "from " << minimum << " to " << maximum;
    else
      bounds << "of at least " << minimum;
    throw BadValue("needs a number " + bounds.str() + ", not '" + text + "'");
  }
  return value;
}

std::uint64_t parse_count(const std::string& text, std::uint64_t minimum, std::uint64_t maximum) {
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, error] = std::from_chars(text.data(), end, value);
  if (error != std::errc() || ptr != end || value < minimum || value > maximum)
    throw BadValue("needs a whole number from " + std::to_string(minimum) + " to " +
                   std::to_string(maximum) + ", not '" + text + "'");
  return value;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

void print_options(std::ostream& out, const po::options_description& options) {
  std::ostringstream text;
  text << options;
  std::istringstream lines(text.str());
  for (std::string line; std::getline(lines, line);)
    out << line.substr(0, line.find_last_not_of(' ') + 1) << "\n";
}

std::string number_text(double value) {
  std::ostringstream out;
  out << std::setprecision(15) << value;
  return out.str();
}

namespace {

// "--opt VALUE", "--opt=VALUE", "-o VALUE", "-oVALUE", grouped short
// flags ("-qv"), "--" before words that are no option; but no
// abbreviations: "--strat" is not "--strategy", as it never was.
constexpr int kStyle = po::command_line_style::unix_style & ~po::command_line_style::allow_guessing;

// The hidden option every word that is not an option goes to.
constexpr const char* kOperand = "operand";

// An unknown option as the user wrote it.
std::string written(const po::option& option) {
  return option.original_tokens.empty() ? option.string_key : option.original_tokens.front();
}

// What the error says an option is missing: "a value", or "a DIR".
std::string missing_value(const po::options_description& options, const std::string& name) {
  const std::string key = name.starts_with("--") ? name.substr(2) : name;
  const po::option_description* option = options.find_nothrow(key, false);
  const auto* setting = option ? dynamic_cast<const Setting*>(option->semantic().get()) : nullptr;
  return setting ? setting->missing() : "a value";
}

// The error of a parse of `options` being handled, as a UsageError.
[[noreturn]] void throw_usage_error(const po::options_description& options) {
  try {
    throw;
  } catch (const BadValue& e) {
    throw UsageError(e.get_option_name() + " " + e.needs());
  } catch (const po::invalid_command_line_syntax& e) {
    switch (e.kind()) {
      case po::invalid_command_line_syntax::missing_parameter:
      case po::invalid_command_line_syntax::empty_adjacent_parameter:
        throw UsageError(e.get_option_name() + " needs " +
                         missing_value(options, e.get_option_name()));
      case po::invalid_command_line_syntax::extra_parameter:
        throw UsageError(e.get_option_name() + " takes no value");
      default:
        throw UsageError(e.what());
    }
  } catch (const po::error& e) {
    throw UsageError(e.what());
  }
}

}  // namespace

std::vector<po::option> parse_command_line(const std::vector<std::string>& args,
                                           const po::options_description& options,
                                           const std::function<void(const std::string&)>& operand) {
  po::options_description all;
  all.add(options);
  all.add_options()(kOperand, text("", operand));
  po::positional_options_description operands;
  operands.add(kOperand, -1);
  try {
    // Unknown options are let through the parser and refused below, so that
    // the message quotes them as written ("--realtime=yes", "-x").
    const po::parsed_options parsed = po::command_line_parser(args)
                                          .options(all)
                                          .positional(operands)
                                          .style(kStyle)
                                          .allow_unregistered()
                                          .run();
    for (const po::option& option : parsed.options)
      if (option.unregistered || (option.string_key == kOperand && option.position_key < 0))
        throw UsageError("unknown option '" + written(option) + "'");
    po::variables_map values;
    po::store(parsed, values);  // every Setting applies its occurrences here, in order
    std::vector<po::option> given;
    for (const po::option& option : parsed.options)
      if (option.position_key < 0) given.push_back(option);
    return given;
  } catch (const po::error&) {
    throw_usage_error(all);
  }
}

std::vector<std::string> take_options(const std::vector<std::string>& args,
                                      const po::options_description& options) {
  const auto end = std::find(args.begin(), args.end(), "--");
  std::vector<std::string> rest;
  try {
    // Boost refuses "--NAME=" (nothing after the '=') before it knows
    // whether NAME is one of `options`; when it is not, the word is the
    // command's, and so is the error.
    const auto others_empty_value = [&options](std::vector<std::string>& words) {
      std::vector<po::option> found;
      const std::string& word = words.front();
      if (word.size() > 3 && word.starts_with("--") && word.ends_with("=") &&
          options.find_nothrow(word.substr(2, word.size() - 3), false) == nullptr) {
        po::option option(word, {});
        option.original_tokens.push_back(word);
        found.push_back(option);
        words.erase(words.begin());
      }
      return found;
    };
    const po::parsed_options parsed = po::command_line_parser(std::vector(args.begin(), end))
                                          .options(options)
                                          .style(kStyle)
                                          .extra_style_parser(others_empty_value)
                                          .allow_unregistered()
                                          .run();
    po::variables_map values;
    po::store(parsed, values);
    rest = po::collect_unrecognized(parsed.options, po::include_positional);
  } catch (const po::error&) {
    throw_usage_error(options);
  }
  rest.insert(rest.end(), end, args.end());
  return rest;
}

po::options_description planner_options(PlannerConfig& config, scheduler::Budget& budget) {
  constexpr auto kMaxCount = std::numeric_limits<std::uint64_t>::max();
  constexpr auto kMaxThreads = static_cast<std::uint64_t>(std::numeric_limits<int>::max());
  constexpr double kMaxMebibytes = 1024.0 * 1024.0 * 1024.0 * 1024.0;  // 2^40 MiB
  po::options_description options("Planning options");
  options.add_options()  //
      ("strategy", text("NAME", config.strategy)->default_value(config.strategy),
       "the strategy ('ipem' is the paper's)")  //
      ("strategy-option", list("K=V", config.strategy_settings),
       "an option of the strategy; repeatable")  //
      ("ks-option", list("SOURCE.K=V", config.source_settings),
       "an option of a knowledge source; repeatable; wins over what the strategy sets")  //
      ("knowledge-sources",
       text("A,B",
            [&config](const std::string& value) { config.knowledge_sources = split_list(value); }),
       "run only these knowledge sources")  //
      ("threads",
       count("N", config.threads, 1, kMaxThreads)->default_value(std::to_string(config.threads)),
       "threads for flaw detection; the result does not depend on it")  //
      ("time-limit",
       text("SECONDS",
            [&budget](const std::string& value) {
              budget.time = std::chrono::duration<double>(parse_number(value, 0));
            }),
       "stop after this wall-clock time")  //
      ("step-limit", count("N", budget.cycles, 0, kMaxCount),
       "stop after N control-loop cycles")  //
      ("memory-limit",
       text("MIB",
            [&budget](const std::string& value) {
              budget.memory_bytes =
                  static_cast<std::uint64_t>(parse_number(value, 1, kMaxMebibytes) * 1024 * 1024);
            }),
       "stop when the resident set exceeds MIB mebibytes")  //
      ("on-plugin-failure",
       text("P",
            [&config](const std::string& value) {
              const auto policy = knowledge_sources::parse_on_plugin_failure(value);
              if (!policy) throw BadValue("takes 'skip-fix' or 'stop', not '" + value + "'");
              config.on_plugin_failure = *policy;
            })
           ->default_value(std::string(knowledge_sources::to_string(config.on_plugin_failure))),
       "'stop' or 'skip-fix': what a throwing plugin call does to the run")  //
      ("plugins",
       path("DIR", [&config](const std::string& value) { config.plugin_dirs.emplace_back(value); }),
       "also load plugins from DIR; repeatable");
  return options;
}

pddl::ReadOptions ReadingOptions::options() const {
  if (strict && allow_mismatch)
    throw UsageError("--strict and --allow-domain-mismatch contradict each other");
  pddl::ReadOptions options;
  options.strict_domain_name = strict;
  return options;
}

po::options_description reading_options(ReadingOptions& reading) {
  po::options_description options("Reading options");
  options.add_options()  //
      ("strict", flag(reading.strict),
       "refuse a problem whose (:domain NAME) names another domain (read with a warning "
       "otherwise)")  //
      ("allow-domain-mismatch", flag(reading.allow_mismatch),
       "the default; accepted for older scripts");
  return options;
}

}  // namespace ipem::apps

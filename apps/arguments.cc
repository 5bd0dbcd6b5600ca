#include "apps/arguments.h"

#include <charconv>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "apps/command.h"

namespace ipem::apps {

double parse_number(const std::string& option, const std::string& text, double minimum,
                    double maximum) {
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
    throw UsageError(option + " needs a number " + bounds.str() + ", not '" + text + "'");
  }
  return value;
}

std::uint64_t parse_count(const std::string& option, const std::string& text, std::uint64_t minimum,
                          std::uint64_t maximum) {
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, error] = std::from_chars(text.data(), end, value);
  if (error != std::errc() || ptr != end || value < minimum || value > maximum)
    throw UsageError(option + " needs a whole number from " + std::to_string(minimum) + " to " +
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

bool ReadingOptions::parse(const std::string& name) {
  if (name == "--strict") {
    strict_ = true;
  } else if (name == "--allow-domain-mismatch") {
    allow_mismatch_ = true;
  } else {
    return false;
  }
  return true;
}

pddl::ReadOptions ReadingOptions::options() const {
  if (strict_ && allow_mismatch_)
    throw UsageError("--strict and --allow-domain-mismatch contradict each other");
  pddl::ReadOptions options;
  options.strict_domain_name = strict_;
  return options;
}

bool parse_planner_option(const std::string& name, const std::function<std::string()>& take,
                          PlannerConfig& config, scheduler::Budget& budget) {
  if (name == "--strategy") {
    config.strategy = take();
  } else if (name == "--strategy-option") {
    config.strategy_settings.push_back(take());
  } else if (name == "--ks-option") {
    config.source_settings.push_back(take());
  } else if (name == "--knowledge-sources") {
    config.knowledge_sources = split_list(take());
  } else if (name == "--plugins") {
    config.plugin_dirs.emplace_back(take());
  } else if (name == "--threads") {
    config.threads = static_cast<int>(
        parse_count(name, take(), 1, static_cast<std::uint64_t>(std::numeric_limits<int>::max())));
  } else if (name == "--time-limit") {
    budget.time = std::chrono::duration<double>(parse_number(name, take(), 0));
  } else if (name == "--step-limit") {
    budget.cycles = parse_count(name, take(), 0, std::numeric_limits<std::uint64_t>::max());
  } else if (name == "--memory-limit") {
    constexpr double kMaxMebibytes = 1024.0 * 1024.0 * 1024.0 * 1024.0;  // 2^40 MiB
    budget.memory_bytes =
        static_cast<std::uint64_t>(parse_number(name, take(), 1, kMaxMebibytes) * 1024 * 1024);
  } else if (name == "--on-plugin-failure") {
    const std::string policy = take();
    const auto parsed_policy = knowledge_sources::parse_on_plugin_failure(policy);
    if (!parsed_policy)
      throw UsageError("--on-plugin-failure takes 'skip-fix' or 'stop', not '" + policy + "'");
    config.on_plugin_failure = *parsed_policy;
  } else {
    return false;
  }
  return true;
}

}  // namespace ipem::apps

#pragma once
// Command-line pieces the commands share: number parsing with messages that
// name the option, and the options that configure plugins, strategy and
// budgets (the same for `ipem plan` and `ipem run`).

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "apps/planner.h"
#include "pddl/reader.h"
#include "scheduler/budget.h"

namespace ipem::apps {

// A finite number in [minimum, maximum]; UsageError naming `option` if not.
double parse_number(const std::string& option, const std::string& text, double minimum,
                    double maximum = std::numeric_limits<double>::max());
// A whole number in [minimum, maximum]: converting a double instead would
// truncate "1.5" and overflow (undefined behaviour) on "1e30".
std::uint64_t parse_count(const std::string& option, const std::string& text, std::uint64_t minimum,
                          std::uint64_t maximum);
// "a,b,,c" -> {"a", "b", "c"}.
std::vector<std::string> split_list(const std::string& text);

// Handles one of the shared options (--strategy, --strategy-option,
// --ks-option, --knowledge-sources, --plugins, --threads, --time-limit,
// --step-limit, --memory-limit, --on-plugin-failure); `take` returns its
// value. False when `name` is not one of them.
bool parse_planner_option(const std::string& name, const std::function<std::string()>& take,
                          PlannerConfig& config, scheduler::Budget& budget);

// The reading options of every command that reads a domain and a problem
// (check, plan, validate, run): `--strict` refuses a problem that names
// another domain, which is otherwise read with a warning;
// `--allow-domain-mismatch`, what the flag was called when refusal was the
// default, is that default and still accepted so that older scripts run.
// Collects them across calls; true when `name` was one of them.
class ReadingOptions {
 public:
  bool parse(const std::string& name);
  // The reader's options; UsageError when both flags were given.
  pddl::ReadOptions options() const;

 private:
  bool strict_ = false;
  bool allow_mismatch_ = false;
};

inline constexpr const char* kReadingOptionsHelp =
    "  --strict                   refuse a problem whose (:domain NAME) names another\n"
    "                             domain (read with a warning otherwise)\n"
    "  --allow-domain-mismatch    the default; accepted for older scripts\n";

// The help lines of those options, for the commands' help texts.
inline constexpr const char* kPlannerOptionsHelp =
    "  --strategy NAME            the strategy (default best-first; 'ipem' is the paper's)\n"
    "  --strategy-option K=V      an option of the strategy; repeatable\n"
    "  --ks-option SOURCE.K=V     an option of a knowledge source; repeatable; wins over\n"
    "                             what the strategy sets\n"
    "  --knowledge-sources A,B    run only these knowledge sources\n"
    "  --threads N                threads for flaw detection (default 2); the result does\n"
    "                             not depend on it\n"
    "  --time-limit SECONDS       stop after this wall-clock time\n"
    "  --step-limit N             stop after N control-loop cycles\n"
    "  --memory-limit MIB         stop when the resident set exceeds MIB mebibytes\n"
    "  --on-plugin-failure P      'stop' (default) or 'skip-fix': what a throwing plugin\n"
    "                             call does to the run\n"
    "  --plugins DIR              also load plugins from DIR; repeatable\n";

}  // namespace ipem::apps

#pragma once
// Command-line pieces the commands share, over Boost.Program_options: the
// option values every command declares (checked and stored as they are
// read), parsing with messages that name the option, and the two groups of
// options several commands take: planning (plan, run, demo) and reading
// (check, plan, validate, run, demo). A command declares each option once,
// in an options_description; its `--help` prints that declaration.

#include <boost/program_options.hpp>

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "apps/planner.h"
#include "pddl/reader.h"
#include "scheduler/budget.h"

namespace ipem::apps {

namespace po = boost::program_options;

// A value its option refuses. `needs` is what the option takes, e.g.
// "needs a number of at least 0, not 'x'"; Boost adds the option's name
// (store() gives every error_with_option_name its context), and
// parse_command_line puts it first: "--time-limit needs a number ...".
class BadValue : public po::error_with_option_name {
 public:
  explicit BadValue(const std::string& needs);
  const std::string& needs() const { return needs_; }

 private:
  std::string needs_;
};

// The value of an option as the commands declare it: every occurrence is
// handed to `apply` as it is read, in command-line order, and `apply`
// checks it (throwing BadValue) and stores it. So a repeatable option
// collects every occurrence, and of any other the last one counts, as it
// always did for ipem (scripts such as bench/run_planning_bench.sh append
// overrides to their defaults); Boost's own typed values would refuse a
// second occurrence instead. The value name, a default shown in the help
// (default_value) and zero_tokens are set as for any typed_value.
class Setting : public po::typed_value<std::string> {
 public:
  explicit Setting(std::function<void(const std::string&)> apply);
  void xparse(boost::any& value_store, const std::vector<std::string>& tokens) const override;
  // What the error calls a missing value: "a value" unless set.
  const std::string& missing() const { return missing_; }
  Setting* when_missing(std::string what);

 private:
  std::function<void(const std::string&)> apply_;
  std::string missing_ = "a value";
};

// `--NAME VALUE_NAME`, the text handed to `apply`.
Setting* text(const std::string& value_name, std::function<void(const std::string&)> apply);
// Stores the text into `target`.
Setting* text(const std::string& value_name, std::string& target);
Setting* text(const std::string& value_name, std::optional<std::string>& target);
// A file or folder: a missing value says which ("--plugins needs a DIR").
Setting* path(const std::string& value_name, std::function<void(const std::string&)> apply);
Setting* path(const std::string& value_name, std::optional<std::string>& target);
// Repeatable: every occurrence appended to `target`.
Setting* list(const std::string& value_name, std::vector<std::string>& target);
// `--NAME` alone sets `target`.
Setting* flag(bool& target);

// A finite number in [minimum, maximum]; BadValue if not.
double parse_number(const std::string& text, double minimum,
                    double maximum = std::numeric_limits<double>::max());
// A whole number in [minimum, maximum]: converting a double instead would
// truncate "1.5" and overflow (undefined behaviour) on "1e30".
std::uint64_t parse_count(const std::string& text, std::uint64_t minimum, std::uint64_t maximum);
// "a,b,,c" -> {"a", "b", "c"}.
std::vector<std::string> split_list(const std::string& text);

// What count() stores into: the integer itself, or the optional's value.
template <class T>
struct Stored {
  using type = T;
};
template <class T>
struct Stored<std::optional<T>> {
  using type = T;
};

// `--NAME N` stored as parse_count reads it, into an integer or an optional.
template <class Target>
Setting* count(const std::string& value_name, Target& target, std::uint64_t minimum,
               std::uint64_t maximum) {
  return text(value_name, [&target, minimum, maximum](const std::string& value) {
    target = static_cast<typename Stored<Target>::type>(parse_count(value, minimum, maximum));
  });
}
// `--NAME X` stored as parse_number reads it, into a double or an optional.
template <class Target>
Setting* number(const std::string& value_name, Target& target, double minimum,
                double maximum = std::numeric_limits<double>::max()) {
  return text(value_name, [&target, minimum, maximum](const std::string& value) {
    target = parse_number(value, minimum, maximum);
  });
}

// `options` as `--help` shows them: Boost's layout (names, value names,
// defaults, wrapped help), without the blanks it leaves at line ends.
void print_options(std::ostream& out, const po::options_description& options);

// A number as the help shows a default: "10", "0.5", "1000000".
std::string number_text(double value);

// Parses `args` against `options`. Every word that is not an option (a
// command's files) is handed to `operand`, in order with the options.
// Returns the options given, in order, under their long names. Throws
// UsageError naming the option: an unknown option, a missing value, a value
// after an option that takes none, a value its option refuses (BadValue).
std::vector<po::option> parse_command_line(const std::vector<std::string>& args,
                                           const po::options_description& options,
                                           const std::function<void(const std::string&)>& operand);

// Takes the options of `options` out of `args`, wherever they stand before
// a "--", and returns the other words in order: main's global options,
// before the command parses the rest. Throws UsageError as
// parse_command_line does, but lets unknown options through.
std::vector<std::string> take_options(const std::vector<std::string>& args,
                                      const po::options_description& options);

// The options that configure plugins, strategy and budgets, the same for
// `ipem plan`, `ipem run` and `ipem demo`, stored into `config` and
// `budget` (whose values on entry are the defaults the help shows).
po::options_description planner_options(PlannerConfig& config, scheduler::Budget& budget);

// The reading options of every command that reads a domain and a problem
// (check, plan, validate, run, demo): `--strict` refuses a problem that
// names another domain, which is otherwise read with a warning;
// `--allow-domain-mismatch`, what the flag was called when refusal was the
// default, is that default and still accepted so that older scripts run.
struct ReadingOptions {
  bool strict = false;
  bool allow_mismatch = false;
  // The reader's options; UsageError when both flags were given.
  pddl::ReadOptions options() const;
};
po::options_description reading_options(ReadingOptions& reading);

}  // namespace ipem::apps

// Repair latency (docs/performance.md, "Repair latency"): how long the
// executive takes to mend its plan after the world changed under it, how
// much of the plan survives, and how that compares with planning again from
// scratch on the changed state.
//
// For each generated problem (bench/problem_family.h: families arm, places,
// logistics, depot, a size and a seed), effector count, strategy and event
// kind (bench/repair_events.h: a third party's move, a failed, hung or
// partly successful action), one run (bench/repair_phases.h): the project's
// executive plans, executes in a simulated world and monitors until the
// event, then repairs; the changed state is then planned from scratch.
// Prints Markdown (bench/repair_report.h): one row per run, then the
// summary per family, strategy, size, effectors and event kind.

#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <tuple>
#include <vector>

#include "bench/problem_family.h"
#include "bench/repair_events.h"
#include "bench/repair_phases.h"
#include "bench/repair_report.h"

namespace {

namespace bench = ipem::bench;

constexpr const char* kUsage =
    "usage: repair_latency [--families arm,places,logistics,depot] [--sizes 5,10,20,30,50]\n"
    "                      [--seeds K] [--first-seed S] [--events move,fail,hang,partial]\n"
    "                      [--effectors N,...] [--max-started N] [--time-limit SECONDS]\n"
    "                      [--strategies best-first,best-first/serendipity=true,ipem]\n"
    "                      [--ipem-max-size N] [--threads T] [--write-problems DIR]\n"
    "                      [--profile-control CTL,ACK]\n";

struct Options {
  std::vector<const bench::ProblemFamily*> families{bench::all_families().begin(),
                                                    bench::all_families().end()};
  std::vector<int> sizes = {5, 10, 20, 30, 50};
  int seeds = 3;
  int first_seed = 1;
  std::vector<bench::EventKind> events{bench::all_event_kinds().begin(),
                                       bench::all_event_kinds().end()};
  std::vector<int> effectors;  // empty: each family's own
  // At most this many actions started before the event (default: up to
  // half the initial plan's).
  std::optional<int> max_started;
  double time_limit = 60;  // seconds, per phase
  std::vector<std::string> strategies = {"best-first"};
  // The paper's depth-first strategy is run only up to this size: past it
  // every phase would just burn the time limit.
  int ipem_max_size = 10;
  // One detection thread by default: the machine is shared, and a second
  // thread mostly adds noise to the comparison.
  int threads = 1;
  // When set, every generated problem (and every changed state planned from
  // scratch) is written there as PDDL, so a run can be redone with `ipem plan`.
  std::string write_problems;
  // A profiler's control and acknowledgement FIFOs (bench/README.md).
  std::string profile_control, profile_ack;
};

[[noreturn]] void usage_error(const std::string& message) {
  std::cerr << "repair_latency: " << message << "\n" << kUsage;
  std::exit(2);
}

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  for (std::string part; std::getline(stream, part, ',');)
    if (!part.empty()) parts.push_back(part);
  return parts;
}

// An integer in [least, most], or exit 2 naming the option.
int to_int(const std::string& text, const std::string& option, int least, int most = 1 << 30) {
  try {
    std::size_t used = 0;
    const int value = std::stoi(text, &used);
    if (used == text.size() && value >= least && value <= most) return value;
  } catch (const std::exception&) {
  }
  usage_error(option + " wants an integer from " + std::to_string(least) +
              (most < (1 << 30) ? " to " + std::to_string(most) : " up") + ", not '" + text + "'");
}

std::vector<int> to_ints(const std::string& text, const std::string& option, int least,
                         int most = 1 << 30) {
  std::vector<int> values;
  for (const std::string& part : split_commas(text))
    values.push_back(to_int(part, option, least, most));
  if (values.empty()) usage_error(option + " wants at least one value");
  return values;
}

Options parse_options(int argc, char** argv, const bench::Planners& planners) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      std::cout << kUsage;
      std::exit(0);
    }
    if (i + 1 >= argc) usage_error("missing value after " + arg);
    const std::string value = argv[++i];
    if (arg == "--families") {
      options.families.clear();
      for (const std::string& name : split_commas(value)) {
        const bench::ProblemFamily* family = bench::find_family(name);
        if (!family)
          usage_error("--families: no family '" + name + "' (" + bench::family_names() + ")");
        options.families.push_back(family);
      }
      if (options.families.empty()) usage_error("--families wants at least one family");
    } else if (arg == "--sizes") {
      options.sizes = to_ints(value, arg, 1);
    } else if (arg == "--seeds") {
      options.seeds = to_int(value, arg, 1);
    } else if (arg == "--first-seed") {
      options.first_seed = to_int(value, arg, 0);
    } else if (arg == "--events") {
      options.events.clear();
      for (const std::string& name : split_commas(value)) {
        const std::optional<bench::EventKind> kind = bench::event_named(name);
        if (!kind)
          usage_error("--events: no event kind '" + name + "' (" + bench::event_names() + ")");
        options.events.push_back(*kind);
      }
      if (options.events.empty()) usage_error("--events wants at least one event kind");
    } else if (arg == "--effectors") {
      options.effectors = to_ints(value, arg, 1, 64);
    } else if (arg == "--max-started") {
      options.max_started = to_int(value, arg, 0);
    } else if (arg == "--time-limit") {
      // Seconds, at most a day: the phases' deadlines are clock points.
      std::size_t used = 0;
      try {
        options.time_limit = std::stod(value, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != value.size() || !(options.time_limit > 0 && options.time_limit <= 86400))
        usage_error("--time-limit wants a number of seconds above 0 and at most 86400, not '" +
                    value + "'");
    } else if (arg == "--strategies") {
      options.strategies = split_commas(value);
      if (options.strategies.empty()) usage_error("--strategies wants at least one strategy");
      for (const std::string& spec : options.strategies) try {
          planners.assemble(spec);
        } catch (const std::exception& e) {
          usage_error("--strategies: '" + spec + "': " + e.what());
        }
    } else if (arg == "--ipem-max-size") {
      options.ipem_max_size = to_int(value, arg, 1);
    } else if (arg == "--threads") {
      options.threads = to_int(value, arg, 1, 256);
    } else if (arg == "--write-problems") {
      std::error_code error;
      std::filesystem::create_directories(value, error);
      if (error || !std::filesystem::is_directory(value))
        usage_error("--write-problems: cannot make the folder '" + value + "'" +
                    (error ? ": " + error.message() : ""));
      options.write_problems = value;
    } else if (arg == "--profile-control") {
      const std::size_t comma = value.find(',');
      if (comma == std::string::npos || comma == 0 || comma + 1 == value.size())
        usage_error("--profile-control wants CONTROL,ACK (two FIFOs), not '" + value + "'");
      options.profile_control = value.substr(0, comma);
      options.profile_ack = value.substr(comma + 1);
    } else {
      usage_error("unknown option " + arg);
    }
  }
  for (const bench::ProblemFamily* family : options.families)
    for (int size : options.sizes)
      if (size < family->min_size())
        usage_error("--sizes: " + std::string(family->name()) + " needs at least " +
                    std::to_string(family->min_size()) + " " + std::string(family->size_unit()) +
                    ", not " + std::to_string(size));
  return options;
}

std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const bench::Planners planners;
    const Options options = parse_options(argc, argv, planners);
    std::optional<bench::ProfilerControl> profiler;
    if (!options.profile_control.empty())
      profiler.emplace(options.profile_control, options.profile_ack);
    const bench::MeasureOptions measure{options.time_limit, options.threads, options.write_problems,
                                        options.max_started, profiler ? &*profiler : nullptr};
    std::cout << "repair_latency: " << options.seeds << " seeds from " << options.first_seed
              << ", time limit " << options.time_limit << " s per phase, detection threads "
              << options.threads << ", ipem strategy up to size " << options.ipem_max_size
              << "\n\n";
    bench::print_row_header(std::cout);
    std::vector<bench::Run> runs;
    // The initial plan does not depend on the event kind: once a problem
    // got none, its other event kinds are not run again (same problem,
    // same planner, same limit), only reported.
    std::map<std::tuple<const bench::ProblemFamily*, std::string, int, int, int>, bench::Phase>
        no_initial_plan;
    for (const bench::ProblemFamily* family : options.families) {
      const std::string domain_text =
          read_text_file(std::filesystem::path(IPEM_SOURCE_DIR) / family->domain_file());
      const std::vector<int> effector_counts =
          options.effectors.empty() ? family->default_effectors() : options.effectors;
      for (const std::string& strategy : options.strategies)
        for (int size : options.sizes) {
          if (strategy.starts_with("ipem") && size > options.ipem_max_size) continue;
          for (int effectors : effector_counts)
            for (bench::EventKind event : options.events)
              for (int seed = options.first_seed; seed < options.first_seed + options.seeds;
                   ++seed) {
                const bench::RunConfig config{family, size, effectors, seed, strategy, event};
                const auto problem = std::make_tuple(family, strategy, size, effectors, seed);
                bench::Run run;
                if (const auto failed = no_initial_plan.find(problem);
                    failed != no_initial_plan.end()) {
                  run.config = config;
                  run.initial = failed->second;
                  run.event = "none (no initial plan)";
                } else {
                  std::cerr << "repair_latency: " << family->name() << ", " << strategy << ", "
                            << size << " " << family->size_unit() << ", " << effectors
                            << " effectors, " << bench::event_name(event) << ", seed " << seed
                            << "\n";
                  run = bench::measure(planners, config, domain_text, measure);
                  if (!run.initial.ready) no_initial_plan[problem] = run.initial;
                }
                bench::print_row(std::cout, run);
                runs.push_back(std::move(run));
              }
        }
    }
    bench::print_summary(std::cout, runs);
  } catch (const std::exception& e) {
    std::cerr << "repair_latency: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

// Repair latency (docs/performance.md, "Repair latency"): how long the
// planner takes to repair a finished plan after the world changed under it,
// against planning again from scratch on the changed state.
//
// For each generated blocks problem (bench/blocks_problems.h: N blocks in
// random towers, a goal of random towers, in the paper's domain of indexed
// places or in the competitions' domain with an arm) and each strategy:
//   1. plan from scratch until the plan is *ready*: the scheduler, with every
//      knowledge source (planning and the five execution ones) and
//      pause_at_commitments, stops before a commitment of class
//      unexecuted-action (nothing is left but executing), or solves the task;
//   2. a world event on that plan's CWD, the paper's baby: a clear block is
//      moved to another clear place; the plan is rebased on the change and
//      run until ready again: the repair latency;
//   3. a new plan whose CWD is the changed state, from scratch until ready.
// Commitments other than executions (an excision the world caused) are
// committed on the way, as the executive does; nothing is ever executed.
//
// Prints Markdown: one row per run, then the medians per strategy and size.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "bench/blocks_problems.h"
#include "blackboard/pddl/reader.h"
#include "blackboard/plan.h"
#include "knowledge_sources/guard.h"
#include "knowledge_sources/registry.h"
#include "plugins/builtin/builtin_plugins.h"
#include "plugins/common/flaw_classes.h"
#include "plugins/common/method_preconditions.h"
#include "scheduler/executive.h"
#include "scheduler/scheduler.h"

namespace {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;
namespace sch = ipem::scheduler;
using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

struct Options {
  std::vector<ipem::bench::BlocksFamily> families = {ipem::bench::BlocksFamily::kPlaces,
                                                     ipem::bench::BlocksFamily::kArm};
  std::vector<int> sizes = {5, 10, 20, 30, 40, 50};
  int seeds = 3;
  int first_seed = 1;
  double time_limit = 60;  // seconds, per phase (initial plan, repair, scratch)
  std::vector<std::string> strategies = {"best-first", "ipem"};
  // The paper's depth-first strategy is run only up to this many blocks:
  // past it every phase would just burn the time limit.
  int ipem_max_blocks = 10;
  // One detection thread by default: the machine is shared, and a second
  // thread mostly adds noise to the comparison.
  int threads = 1;
  // When set, every generated problem is also written there as PDDL, so a
  // run can be reproduced with `ipem plan`.
  std::string write_problems;
};

[[noreturn]] void usage_error(const std::string& message) {
  std::cerr << "repair_latency: " << message << "\n"
            << "usage: repair_latency [--families places,arm] [--sizes 5,10,...] [--seeds K]\n"
               "                      [--first-seed S]\n"
               "                      [--time-limit SECONDS] [--strategies "
               "best-first,ipem/serendipity=true]\n"
               "                      [--ipem-max-blocks N] [--threads T] [--write-problems DIR]\n";
  std::exit(2);
}

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  for (std::string part; std::getline(stream, part, ',');)
    if (!part.empty()) parts.push_back(part);
  return parts;
}

int to_int(const std::string& text, const std::string& option) {
  try {
    std::size_t used = 0;
    const int value = std::stoi(text, &used);
    if (used == text.size() && value > 0) return value;
  } catch (const std::exception&) {
  }
  usage_error(option + " wants a positive integer, not '" + text + "'");
}

Options parse_options(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help")
      usage_error("measures repair against planning from scratch");
    if (i + 1 >= argc) usage_error("missing value after " + arg);
    const std::string value = argv[++i];
    if (arg == "--families") {
      options.families.clear();
      for (const std::string& name : split_commas(value)) {
        const std::optional<ipem::bench::BlocksFamily> family = ipem::bench::family_named(name);
        if (!family) usage_error("--families: no family '" + name + "' (places, arm)");
        options.families.push_back(*family);
      }
    } else if (arg == "--sizes") {
      options.sizes.clear();
      for (const std::string& size : split_commas(value))
        options.sizes.push_back(to_int(size, arg));
    } else if (arg == "--seeds") {
      options.seeds = to_int(value, arg);
    } else if (arg == "--first-seed") {
      options.first_seed = to_int(value, arg);
    } else if (arg == "--time-limit") {
      options.time_limit = to_int(value, arg);
    } else if (arg == "--strategies") {
      options.strategies = split_commas(value);
    } else if (arg == "--ipem-max-blocks") {
      options.ipem_max_blocks = to_int(value, arg);
    } else if (arg == "--threads") {
      options.threads = to_int(value, arg);
    } else if (arg == "--write-problems") {
      options.write_problems = value;
    } else {
      usage_error("unknown option " + arg);
    }
  }
  return options;
}

std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// ---- the planner, as `ipem run` assembles it ----

class Planners {
 public:
  Planners() { ipem::plugins::register_builtin_plugins(registry_); }

  // A scheduler over `plan` with a fresh strategy and fresh instances of
  // every knowledge source, each given the settings the strategy requires
  // (as apps::assemble does for Purpose::kExecution).
  std::unique_ptr<sch::Scheduler> make(bb::Plan& plan, const std::string& strategy_name,
                                       int threads) const {
    // "best-first/serendipity=false": the name, then the strategy's options.
    std::vector<std::string> strategy_settings;
    std::stringstream spec(strategy_name);
    std::string name;
    std::getline(spec, name, '/');
    for (std::string setting; std::getline(spec, setting, '/');)
      strategy_settings.push_back(setting);
    const std::optional<std::uint32_t> index = registry_.find_strategy(name);
    if (!index) throw std::invalid_argument("unknown strategy '" + name + "'");
    const ks::StrategyEntry& entry = registry_.strategies()[*index];
    const std::shared_ptr<ks::Strategy> strategy =
        registry_.create_strategy(*index, strategy_settings);
    const ks::SearchSettings settings = strategy->search_settings();
    std::vector<ks::GuardedKnowledgeSource> sources =
        ks::make_guarded_knowledge_sources(registry_, settings.knowledge_source_settings);
    sch::SchedulerOptions options;
    options.threads = threads;
    options.pause_at_commitments = true;
    return std::make_unique<sch::Scheduler>(
        plan, std::move(sources),
        sch::StrategyHandle{strategy, entry.info.name, registry_.plugin_of(entry).name}, options);
  }

 private:
  ks::Registry registry_;
};

// How one phase ended.
struct Phase {
  bool ready = false;
  std::string status;  // "ready", "solved", "time limit", "no solution", ...
  double seconds = 0;
  std::uint64_t cycles = 0;
  std::size_t steps = 0;  // the plan's actions at the end (BEGIN and END left out)
  // A repair only: the local repair found no plan, and a new one was made
  // from the CWD (counted in seconds and cycles).
  bool afresh = false;
};

std::size_t action_count(const bb::Plan& plan) { return plan.live_steps().size() - 2; }

// Runs `scheduler` until the plan is ready or `deadline` passes, committing
// the commitments that are not executions (excisions the world caused) on
// the way. `started` is when the phase's clock started.
//
// `allowance`, for a repair: the cycles the search may take to the next
// commitment, as ExecutiveOptions::repair_cycles gives the executive; past
// them the phase ends with status "step limit".
Phase run_until_ready(sch::Scheduler& scheduler, Clock::time_point started,
                      Clock::time_point deadline,
                      std::optional<std::uint64_t> allowance = std::nullopt) {
  const std::uint64_t cycles_before = scheduler.statistics().cycles;
  Phase phase;
  while (true) {
    const Seconds left = deadline - Clock::now();
    std::optional<std::uint64_t> cycle_limit;
    if (allowance) cycle_limit = scheduler.statistics().cycles + *allowance;
    sch::RunStatus status = sch::RunStatus::kTimeLimit;
    if (left.count() > 0) status = scheduler.run(sch::Budget{left, cycle_limit, std::nullopt});
    if (status == sch::RunStatus::kCommitment) {
      if (scheduler.pending_commitment()->record.flaw_class ==
          ipem::plugins::common::kUnexecutedAction) {
        phase.ready = true;
        phase.status = "ready";
        break;
      }
      status = scheduler.commit();
      if (status == sch::RunStatus::kRunning) continue;
    }
    if (status == sch::RunStatus::kSolved) {
      phase.ready = true;
      phase.status = "solved";
      break;
    }
    phase.status = std::string(sch::to_string(status));
    // Which classes the search spent its fixes on says where it lost itself.
    std::cerr << "repair_latency:   not ready (" << phase.status << "), fixes by class:";
    for (const auto& [flaw_class, count] : scheduler.statistics().fixed_by_class)
      std::cerr << " " << flaw_class << "=" << count;
    std::cerr << "\n";
    break;
  }
  phase.seconds = Seconds(Clock::now() - started).count();
  phase.cycles = scheduler.statistics().cycles - cycles_before;
  phase.steps = action_count(scheduler.plan());
  return phase;
}

struct Run {
  ipem::bench::BlocksFamily family = ipem::bench::BlocksFamily::kPlaces;
  int blocks = 0;
  int seed = 0;
  std::string strategy;
  Phase initial;
  std::string event;
  std::optional<Phase> repair;   // unset when the initial plan never got ready
  std::optional<Phase> scratch;  // likewise
};

Run measure(const Planners& planners, ipem::bench::BlocksFamily family,
            const std::string& domain_text, int blocks, int seed, const std::string& strategy,
            const Options& options) {
  Run run{family, blocks, seed, strategy, {}, "-", std::nullopt, std::nullopt};
  const Seconds limit(options.time_limit);
  const std::string problem_text = ipem::bench::generate_problem(family, blocks, seed);
  if (!options.write_problems.empty()) {
    std::filesystem::create_directories(options.write_problems);
    std::ofstream(std::filesystem::path(options.write_problems) /
                  (std::string(ipem::bench::family_name(family)) + "-" + std::to_string(blocks) +
                   "-" + std::to_string(seed) + ".pddl"))
        << problem_text;
  }
  bb::PlanningTask task =
      ipem::pddl::read_strings(domain_text, problem_text, "domain.pddl", "generated.pddl");
  ipem::plugins::common::prepare_hierarchical_task(task);

  // 1. From scratch to ready: the plan the world will change under.
  Clock::time_point started = Clock::now();
  bb::Plan plan(task);
  std::unique_ptr<sch::Scheduler> scheduler = planners.make(plan, strategy, options.threads);
  run.initial = run_until_ready(*scheduler, started,
                                started + std::chrono::duration_cast<Clock::duration>(limit));
  if (!run.initial.ready || run.initial.status == "solved") return run;

  // 2. The world event, posted to the CWD as the executive posts
  // observations, then repaired by the same scheduler.
  std::mt19937 random(static_cast<std::uint32_t>(seed * 104729 + blocks));
  const ipem::bench::WorldEvent event = ipem::bench::baby_move(family, plan, random);
  run.event = event.text;
  started = Clock::now();
  const std::size_t mark = plan.mark();
  for (const bb::GroundAtom& atom : event.removed)
    if (!plan.remove_cwd_fact(atom)) throw std::logic_error("not in the CWD: " + event.text);
  for (const bb::GroundAtom& atom : event.added)
    if (!plan.add_cwd_fact(atom)) throw std::logic_error("already in the CWD: " + event.text);
  scheduler->rebase(mark);
  // The task whose init is the CWD the repair starts from (the event
  // applied), not the repaired plan's.
  bb::PlanningTask changed = task;
  changed.problem.init.clear();
  for (bb::CwdFactId fact = 0; fact < plan.cwd_slot_count(); ++fact)
    if (plan.cwd_fact_alive(fact)) changed.problem.init.push_back(plan.cwd_fact(fact));
  std::sort(changed.problem.init.begin(), changed.problem.init.end());
  const Clock::time_point repair_deadline =
      started + std::chrono::duration_cast<Clock::duration>(limit);
  // The executive's rule (ExecutiveOptions::repair_cycles unset): as many
  // cycles as the plan took, at least kMinimumRepairCycles.
  const std::uint64_t allowance =
      std::max<std::uint64_t>(sch::ExecutiveOptions::kMinimumRepairCycles, run.initial.cycles);
  run.repair = run_until_ready(*scheduler, started, repair_deadline, allowance);
  if (run.repair->status == "no solution" || run.repair->status == "step limit") {
    // No repair below the world's change, or none within the allowance:
    // the executive (policy afresh, the default) plans again from the CWD,
    // and so does the repair here, on the same clock.
    scheduler.reset();
    bb::Plan again(changed);
    std::unique_ptr<sch::Scheduler> again_scheduler =
        planners.make(again, strategy, options.threads);
    const Phase local = *run.repair;
    run.repair = run_until_ready(*again_scheduler, started, repair_deadline);
    run.repair->cycles += local.cycles;
    run.repair->afresh = true;
  }

  // 3. From scratch on the changed state.
  scheduler.reset();  // the old plan's search is done; free it before the next
  started = Clock::now();
  bb::Plan fresh(changed);
  std::unique_ptr<sch::Scheduler> fresh_scheduler = planners.make(fresh, strategy, options.threads);
  run.scratch = run_until_ready(*fresh_scheduler, started,
                                started + std::chrono::duration_cast<Clock::duration>(limit));
  return run;
}

// ---- reporting ----

std::string fixed(double value, int digits) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(digits);
  out << value;
  return out.str();
}

std::string phase_cells(const std::optional<Phase>& phase) {
  if (!phase) return "- | - | - | -";
  return (phase->afresh ? "afresh, " : "") + phase->status + " | " + fixed(phase->seconds, 3) +
         " | " + std::to_string(phase->cycles) + " | " + std::to_string(phase->steps);
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : (values[n / 2 - 1] + values[n / 2]) / 2;
}

bool both_ready(const Run& run) {
  return run.repair && run.scratch && run.repair->ready && run.scratch->ready;
}

void print_summary(const std::vector<Run>& runs, const Options& options) {
  std::cout
      << "\n| family | strategy | blocks | runs | initial ready | repair ready | scratch ready "
         "| repairs afresh | repair (s) | scratch (s) | scratch / repair | repair cycles | "
         "scratch cycles |\n"
         "|---|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n";
  for (const ipem::bench::BlocksFamily family : options.families)
    for (const std::string& strategy : options.strategies)
      for (int blocks : options.sizes) {
        std::vector<const Run*> group;
        for (const Run& run : runs)
          if (run.family == family && run.strategy == strategy && run.blocks == blocks)
            group.push_back(&run);
        if (group.empty()) continue;
        int initial_ready = 0, repair_ready = 0, scratch_ready = 0, afresh = 0;
        std::vector<double> repair_s, scratch_s, ratio, repair_c, scratch_c;
        for (const Run* run : group) {
          initial_ready += run->initial.ready;
          repair_ready += run->repair && run->repair->ready;
          afresh += run->repair && run->repair->afresh;
          scratch_ready += run->scratch && run->scratch->ready;
          if (!both_ready(*run)) continue;
          repair_s.push_back(run->repair->seconds);
          scratch_s.push_back(run->scratch->seconds);
          ratio.push_back(run->scratch->seconds / std::max(run->repair->seconds, 1e-9));
          repair_c.push_back(static_cast<double>(run->repair->cycles));
          scratch_c.push_back(static_cast<double>(run->scratch->cycles));
        }
        const std::string n = "/" + std::to_string(group.size());
        std::cout << "| " << ipem::bench::family_name(family) << " | " << strategy << " | "
                  << blocks << " | " << group.size() << " | " << initial_ready << n << " | "
                  << repair_ready << n << " | " << scratch_ready << n << " | " << afresh << n
                  << " | ";
        if (ratio.empty()) {
          std::cout << "- | - | - | - | - |\n";
          continue;
        }
        std::cout << fixed(median(repair_s), 3) << " | " << fixed(median(scratch_s), 3) << " | **"
                  << fixed(median(ratio), 1) << "×** | " << fixed(median(repair_c), 0) << " | "
                  << fixed(median(scratch_c), 0) << " |\n";
      }
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse_options(argc, argv);
  try {
    const Planners planners;
    std::cout << "repair_latency: generated blocks problems, " << options.seeds << " seeds from "
              << options.first_seed << ", time limit " << options.time_limit
              << " s per phase, detection threads " << options.threads << "; ipem strategy up to "
              << options.ipem_max_blocks << " blocks\n\n"
              << "| family | strategy | blocks | seed | world event | initial | initial (s) | "
                 "initial cycles | plan steps | repair | repair (s) | repair cycles | repaired "
                 "steps | scratch | scratch (s) | scratch cycles | scratch steps |\n"
                 "|---|---|--:|--:|---|---|--:|--:|--:|---|--:|--:|--:|---|--:|--:|--:|\n";
    std::vector<Run> runs;
    for (const ipem::bench::BlocksFamily family : options.families) {
      const std::string domain_text =
          read_text_file(std::filesystem::path(IPEM_SOURCE_DIR) / ipem::bench::domain_file(family));
      const std::string_view family_name = ipem::bench::family_name(family);
      for (const std::string& strategy : options.strategies)
        for (int blocks : options.sizes) {
          if (strategy.starts_with("ipem") && blocks > options.ipem_max_blocks) continue;
          for (int seed = options.first_seed; seed < options.first_seed + options.seeds; ++seed) {
            std::cerr << "repair_latency: " << family_name << ", " << strategy << ", " << blocks
                      << " blocks, seed " << seed << "\n";
            Run run = measure(planners, family, domain_text, blocks, seed, strategy, options);
            std::cout << "| " << family_name << " | " << run.strategy << " | " << run.blocks
                      << " | " << run.seed << " | " << run.event << " | "
                      << phase_cells(std::optional<Phase>(run.initial)) << " | "
                      << phase_cells(run.repair) << " | " << phase_cells(run.scratch) << " |"
                      << std::endl;
            runs.push_back(std::move(run));
          }
        }
    }
    print_summary(runs, options);
  } catch (const std::exception& e) {
    std::cerr << "repair_latency: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

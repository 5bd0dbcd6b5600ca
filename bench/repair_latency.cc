// Repair latency (docs/performance.md, "Repair latency"): how long the
// planner takes to repair a finished plan after the world changed under it,
// against planning again from scratch on the changed state.
//
// For each generated blocks problem (examples/domains/blocks/domain.pddl:
// N blocks in random towers on a few table places, a goal of random towers)
// and each strategy:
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

#include "blackboard/pddl/reader.h"
#include "blackboard/plan.h"
#include "knowledge_sources/guard.h"
#include "knowledge_sources/registry.h"
#include "plugins/common/flaw_classes.h"
#include "plugins/common/method_preconditions.h"
#include "scheduler/scheduler.h"

IPEM_DECLARE_STATIC_PLUGIN(reduce);
IPEM_DECLARE_STATIC_PLUGIN(linearize);
IPEM_DECLARE_STATIC_PLUGIN(expand);
IPEM_DECLARE_STATIC_PLUGIN(excise_range);
IPEM_DECLARE_STATIC_PLUGIN(execute);
IPEM_DECLARE_STATIC_PLUGIN(excise_timed_out);
IPEM_DECLARE_STATIC_PLUGIN(extend_range);
IPEM_DECLARE_STATIC_PLUGIN(excise_redundant);
IPEM_DECLARE_STATIC_PLUGIN(ipem_strategy);
IPEM_DECLARE_STATIC_PLUGIN(best_first);

namespace {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;
namespace sch = ipem::scheduler;
using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

struct Options {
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
            << "usage: repair_latency [--sizes 5,10,...] [--seeds K] [--first-seed S]\n"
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
    if (arg == "--sizes") {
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

// ---- generated problems ----

// A state of the blocks world: towers, bottom first, each on its own place.
struct Tower {
  int place = 0;  // index of the table place t<place+1>
  std::vector<int> blocks;
};

// N blocks in random towers, at most places-1 of them so one place is free.
std::vector<Tower> random_towers(int blocks, int places, std::mt19937& random) {
  std::vector<int> order(blocks);
  for (int i = 0; i < blocks; ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), random);
  const int most = std::min(blocks, places - 1);
  const int count = std::uniform_int_distribution<int>(1, most)(random);
  // count-1 distinct cut points in 1..blocks-1 split the order into towers.
  std::vector<int> cuts(blocks - 1);
  for (int i = 0; i < blocks - 1; ++i) cuts[i] = i + 1;
  std::shuffle(cuts.begin(), cuts.end(), random);
  cuts.resize(count - 1);
  cuts.push_back(0);
  cuts.push_back(blocks);
  std::sort(cuts.begin(), cuts.end());
  std::vector<int> place_order(places);
  for (int i = 0; i < places; ++i) place_order[i] = i;
  std::shuffle(place_order.begin(), place_order.end(), random);
  std::vector<Tower> towers;
  for (int t = 0; t < count; ++t)
    towers.push_back(
        {place_order[t], std::vector<int>(order.begin() + cuts[t], order.begin() + cuts[t + 1])});
  return towers;
}

std::string block_name(int block) { return "b" + std::to_string(block + 1); }
std::string place_name(int place) { return "t" + std::to_string(place + 1); }

// A few table places, growing slowly with the problem: 3 for 5 blocks, 8 for 50.
int places_for(int blocks) { return 3 + blocks / 10; }

// The problem's PDDL text: init and goal are independent random towers.
std::string generate_problem(int blocks, int seed) {
  std::mt19937 random(static_cast<std::uint32_t>(seed * 7919 + blocks));
  const int places = places_for(blocks);
  const std::vector<Tower> init = random_towers(blocks, places, random);
  const std::vector<Tower> goal = random_towers(blocks, places, random);
  std::ostringstream out;
  out << "(define (problem blocks-" << blocks << "-" << seed << ") (:domain blocks)\n (:objects";
  for (int b = 0; b < blocks; ++b) out << " " << block_name(b);
  out << " - block";
  for (int p = 0; p < places; ++p) out << " " << place_name(p);
  out << " - location)\n (:init";
  std::vector<bool> place_used(places, false);
  for (const Tower& tower : init) {
    place_used[tower.place] = true;
    std::string below = place_name(tower.place);
    for (int b : tower.blocks) {
      out << " (on " << block_name(b) << " " << below << ")";
      below = block_name(b);
    }
    out << " (clear " << below << ")";
  }
  for (int p = 0; p < places; ++p)
    if (!place_used[p]) out << " (clear " << place_name(p) << ")";
  out << ")\n (:goal (and";
  for (const Tower& tower : goal) {
    std::string below = place_name(tower.place);
    for (int b : tower.blocks) {
      out << " (on " << block_name(b) << " " << below << ")";
      below = block_name(b);
    }
  }
  out << ")))\n";
  return out.str();
}

std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// ---- the planner, as `ipem run` assembles it ----

class Planners {
 public:
  Planners() {
    registry_.register_static(IPEM_STATIC_PLUGIN_INFO(reduce)());
    registry_.register_static(IPEM_STATIC_PLUGIN_INFO(linearize)());
    registry_.register_static(IPEM_STATIC_PLUGIN_INFO(expand)());
    registry_.register_static(IPEM_STATIC_PLUGIN_INFO(excise_range)());
    registry_.register_static(IPEM_STATIC_PLUGIN_INFO(execute)());
    registry_.register_static(IPEM_STATIC_PLUGIN_INFO(excise_timed_out)());
    registry_.register_static(IPEM_STATIC_PLUGIN_INFO(extend_range)());
    registry_.register_static(IPEM_STATIC_PLUGIN_INFO(excise_redundant)());
    registry_.register_static(IPEM_STATIC_PLUGIN_INFO(ipem_strategy)());
    registry_.register_static(IPEM_STATIC_PLUGIN_INFO(best_first)());
  }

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
    std::vector<ks::GuardedKnowledgeSource> sources;
    for (std::uint32_t i = 0; i < registry_.knowledge_sources().size(); ++i) {
      const std::string prefix = registry_.knowledge_sources()[i].info.name + ".";
      std::vector<std::string> own;
      for (const std::string& setting : settings.knowledge_source_settings)
        if (setting.starts_with(prefix)) own.push_back(setting.substr(prefix.size()));
      sources.push_back(ks::make_guarded_knowledge_source(registry_, i, own));
    }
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
};

std::size_t action_count(const bb::Plan& plan) { return plan.live_steps().size() - 2; }

// Runs `scheduler` until the plan is ready or `deadline` passes, committing
// the commitments that are not executions (excisions the world caused) on
// the way. `started` is when the phase's clock started.
Phase run_until_ready(sch::Scheduler& scheduler, Clock::time_point started,
                      Clock::time_point deadline) {
  const std::uint64_t cycles_before = scheduler.statistics().cycles;
  Phase phase;
  while (true) {
    const Seconds left = deadline - Clock::now();
    sch::RunStatus status = sch::RunStatus::kTimeLimit;
    if (left.count() > 0) status = scheduler.run(sch::Budget{left, std::nullopt, std::nullopt});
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

std::uint32_t id_named(const bb::Domain& domain, const auto& table, std::string_view name) {
  for (std::uint32_t i = 0; i < table.size(); ++i)
    if (domain.symbols.name(table[i].name) == name) return i;
  throw std::invalid_argument("no such name: " + std::string(name));
}

// The baby's move, chosen at random from the CWD: a clear block from where
// it stands onto another clear place (a clear block or a free table place).
struct WorldEvent {
  std::vector<bb::GroundAtom> removed;
  std::vector<bb::GroundAtom> added;
  std::string text;
};

WorldEvent baby_move(const bb::Plan& plan, std::mt19937& random) {
  const bb::PlanningTask& task = plan.task();
  const bb::PredicateId on = id_named(task.domain, task.domain.predicates, "on");
  const bb::PredicateId clear = id_named(task.domain, task.domain.predicates, "clear");
  std::vector<bb::ObjectId> clear_places;
  std::vector<std::pair<bb::ObjectId, bb::ObjectId>> on_facts;  // (block, below)
  for (bb::CwdFactId fact = 0; fact < plan.cwd_slot_count(); ++fact) {
    if (!plan.cwd_fact_alive(fact)) continue;
    const bb::GroundAtom& atom = plan.cwd_fact(fact);
    if (atom.predicate == clear) clear_places.push_back(atom.args[0]);
    if (atom.predicate == on) on_facts.emplace_back(atom.args[0], atom.args[1]);
  }
  std::vector<std::pair<bb::ObjectId, bb::ObjectId>> movable;  // (block, below), block clear
  for (const auto& [block, below] : on_facts)
    if (std::find(clear_places.begin(), clear_places.end(), block) != clear_places.end())
      movable.emplace_back(block, below);
  std::sort(movable.begin(), movable.end());  // the CWD's order must not choose
  std::sort(clear_places.begin(), clear_places.end());
  std::shuffle(movable.begin(), movable.end(), random);
  for (const auto& [block, below] : movable) {
    std::vector<bb::ObjectId> targets;
    for (bb::ObjectId place : clear_places)
      if (place != block && place != below) targets.push_back(place);
    if (targets.empty()) continue;
    const bb::ObjectId target =
        targets[std::uniform_int_distribution<std::size_t>(0, targets.size() - 1)(random)];
    const auto name = [&](bb::ObjectId object) {
      return task.domain.symbols.name(task.problem.objects[object].name);
    };
    return {{{on, {block, below}}, {clear, {target}}},
            {{on, {block, target}}, {clear, {below}}},
            "move " + name(block) + " " + name(below) + " " + name(target)};
  }
  throw std::runtime_error("no clear block can be moved");
}

struct Run {
  int blocks = 0;
  int seed = 0;
  std::string strategy;
  Phase initial;
  std::string event;
  std::optional<Phase> repair;   // unset when the initial plan never got ready
  std::optional<Phase> scratch;  // likewise
};

Run measure(const Planners& planners, const std::string& domain_text, int blocks, int seed,
            const std::string& strategy, const Options& options) {
  Run run{blocks, seed, strategy, {}, "-", std::nullopt, std::nullopt};
  const Seconds limit(options.time_limit);
  const std::string problem_text = generate_problem(blocks, seed);
  if (!options.write_problems.empty()) {
    std::filesystem::create_directories(options.write_problems);
    std::ofstream(std::filesystem::path(options.write_problems) /
                  ("blocks-" + std::to_string(blocks) + "-" + std::to_string(seed) + ".pddl"))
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
  const WorldEvent event = baby_move(plan, random);
  run.event = event.text;
  started = Clock::now();
  const std::size_t mark = plan.mark();
  for (const bb::GroundAtom& atom : event.removed)
    if (!plan.remove_cwd_fact(atom)) throw std::logic_error("not in the CWD: " + event.text);
  for (const bb::GroundAtom& atom : event.added)
    if (!plan.add_cwd_fact(atom)) throw std::logic_error("already in the CWD: " + event.text);
  scheduler->rebase(mark);
  run.repair = run_until_ready(*scheduler, started,
                               started + std::chrono::duration_cast<Clock::duration>(limit));

  // 3. From scratch on the changed state: a task whose init is the CWD the
  // repair started from (the event applied), not the repaired plan's.
  bb::PlanningTask changed = task;
  changed.problem.init.clear();
  for (bb::CwdFactId fact = 0; fact < plan.cwd_slot_count(); ++fact)
    if (plan.cwd_fact_alive(fact)) changed.problem.init.push_back(plan.cwd_fact(fact));
  std::sort(changed.problem.init.begin(), changed.problem.init.end());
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
  return phase->status + " | " + fixed(phase->seconds, 3) + " | " + std::to_string(phase->cycles) +
         " | " + std::to_string(phase->steps);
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
  std::cout << "\n| strategy | blocks | runs | initial ready | repair ready | scratch ready "
               "| repair (s) | scratch (s) | scratch / repair | repair cycles | scratch cycles |\n"
               "|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n";
  for (const std::string& strategy : options.strategies)
    for (int blocks : options.sizes) {
      std::vector<const Run*> group;
      for (const Run& run : runs)
        if (run.strategy == strategy && run.blocks == blocks) group.push_back(&run);
      if (group.empty()) continue;
      int initial_ready = 0, repair_ready = 0, scratch_ready = 0;
      std::vector<double> repair_s, scratch_s, ratio, repair_c, scratch_c;
      for (const Run* run : group) {
        initial_ready += run->initial.ready;
        repair_ready += run->repair && run->repair->ready;
        scratch_ready += run->scratch && run->scratch->ready;
        if (!both_ready(*run)) continue;
        repair_s.push_back(run->repair->seconds);
        scratch_s.push_back(run->scratch->seconds);
        ratio.push_back(run->scratch->seconds / std::max(run->repair->seconds, 1e-9));
        repair_c.push_back(static_cast<double>(run->repair->cycles));
        scratch_c.push_back(static_cast<double>(run->scratch->cycles));
      }
      const std::string n = "/" + std::to_string(group.size());
      std::cout << "| " << strategy << " | " << blocks << " | " << group.size() << " | "
                << initial_ready << n << " | " << repair_ready << n << " | " << scratch_ready << n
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
    const std::string domain_text = read_text_file(std::filesystem::path(IPEM_SOURCE_DIR) /
                                                   "examples/domains/blocks/domain.pddl");
    const Planners planners;
    std::cout << "repair_latency: blocks problems, " << options.seeds << " seeds from "
              << options.first_seed << ", time limit " << options.time_limit
              << " s per phase, detection threads " << options.threads << "; ipem strategy up to "
              << options.ipem_max_blocks << " blocks\n\n"
              << "| strategy | blocks | seed | world event | initial | initial (s) | initial "
                 "cycles | plan steps | repair | repair (s) | repair cycles | repaired steps | "
                 "scratch | scratch (s) | scratch cycles | scratch steps |\n"
                 "|---|--:|--:|---|---|--:|--:|--:|---|--:|--:|--:|---|--:|--:|--:|\n";
    std::vector<Run> runs;
    for (const std::string& strategy : options.strategies)
      for (int blocks : options.sizes) {
        if (strategy.starts_with("ipem") && blocks > options.ipem_max_blocks) continue;
        for (int seed = options.first_seed; seed < options.first_seed + options.seeds; ++seed) {
          std::cerr << "repair_latency: " << strategy << ", " << blocks << " blocks, seed " << seed
                    << "\n";
          Run run = measure(planners, domain_text, blocks, seed, strategy, options);
          std::cout << "| " << run.strategy << " | " << run.blocks << " | " << run.seed << " | "
                    << run.event << " | " << phase_cells(std::optional<Phase>(run.initial)) << " | "
                    << phase_cells(run.repair) << " | " << phase_cells(run.scratch) << " |"
                    << std::endl;
          runs.push_back(std::move(run));
        }
      }
    print_summary(runs, options);
  } catch (const std::exception& e) {
    std::cerr << "repair_latency: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

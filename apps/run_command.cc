// `ipem run SCENARIO`, `ipem demo` and `ipem replay TRACE`: plan, execute
// and monitor in the simulator a scenario file describes (docs/running.md).

#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "apps/arguments.h"
#include "apps/command.h"
#include "apps/examples_dir.h"
#include "apps/planner.h"
#include "apps/run_scenario.h"
#include "apps/run_trace.h"
#include "blackboard/plan_graph.h"
#include "pddl/reader.h"
#include "scheduler/executive.h"
#include "sim/process_effector.h"
#include "sim/scenario.h"
#include "sim/simulator.h"

namespace ipem::apps {
namespace {

namespace bb = ipem::blackboard;
namespace fs = std::filesystem;
using nlohmann::json;

constexpr std::uint64_t kDefaultStepLimit = 1'000'000;

// `--world "PROGRAM ARGS"` as words, split as a shell would (Boost's
// split_unix): a quoted part keeps its spaces; a backslash takes the next
// quote, space or backslash as it is. Unlike a shell, a quote of either
// kind ends a quoted part, and empty words are dropped.
std::vector<std::string> world_words(const std::string& command) {
  bool quoted = false;  // split_unix does not mind an open quote; a typo would
  for (std::size_t i = 0; i < command.size(); ++i) {
    if (command[i] == '\\')
      ++i;
    else if (command[i] == '\'' || command[i] == '"')
      quoted = !quoted;
  }
  if (quoted) throw BadValue("has an unclosed quote: " + command);
  std::vector<std::string> words;
  try {
    words = po::split_unix(command);
  } catch (const std::exception& e) {  // an escape at the end or of another character
    throw BadValue("cannot be split into words (" + std::string(e.what()) + "): " + command);
  }
  if (words.empty()) throw BadValue("needs a command");
  return words;
}

// The options of `ipem run` and `ipem demo` of their own that decide what
// happens: recorded in a trace's header with the planning and reading
// options, so that `ipem replay` runs the same.
po::options_description run_options(RunArguments& parsed) {
  constexpr auto kMaxCount = std::numeric_limits<std::uint64_t>::max();
  const sim::ProcessEffectorOptions world_defaults;
  po::options_description options("Options");
  options.add_options()  //
      ("effectors", count("N", parsed.effectors, 1, 1'000'000),
       "effectors (manipulators) in the world; overrides the scenario")  //
      ("seed", count("N", parsed.seed, 0, kMaxCount),
       "seed of the world's random streams; overrides the scenario")  //
      ("policy",
       text("P",
            [&parsed](const std::string& value) {
              const auto policy = scheduler::parse_backtrack_policy(value);
              if (!policy) throw BadValue("takes 'carry-on' or 'afresh', not '" + value + "'");
              parsed.policy = *policy;
            })
           ->default_value(std::string(scheduler::to_string(parsed.policy))),
       "after a dead end below a commitment: 'afresh' (a new plan for the same goals) or "
       "'carry-on' (backtrack to earlier choice points; depth-first strategies)")  //
      ("repair-cycles", count("N", parsed.repair_cycles, 0, kMaxCount),
       "cycles a repair after a world change may take before the run starts afresh (default: "
       "as many as the plan took, at least 100; 0: never)")  //
      ("cycle-time", number("T", parsed.cycle_time, 0),
       "simulated time one planning cycle takes (default: the scenario's, else 0)")  //
      ("horizon", number("T", parsed.horizon, 0),
       "give up after simulated time T (default: the scenario's, else none)")  //
      ("world",
       text("\"PROGRAM ARGS\"",
            [&parsed](const std::string& value) { parsed.world_command = world_words(value); }),
       "the world is this program (e.g. bin/ipem-sim-world DOMAIN PROBLEM), over the "
       "line-JSON effector protocol (docs/effector-protocol.md); split into words as a shell "
       "would, quotes keeping spaces. The scenario then gives only the domain, problem, "
       "horizon and cycle time. A world that exits, hangs or babbles ends the run (exit 1)")  //
      ("world-timeout",
       number("T", parsed.world_timeout, 1e-3)
           ->default_value(number_text(world_defaults.response_timeout)),
       "seconds the world program may stay silent before an answer (its hello included) "
       "before it counts as hung")                                                 //
      ("realtime", flag(parsed.realtime), "run the world against the wall clock")  //
      ("speed", number("X", parsed.speed, 1e-6)->default_value(number_text(parsed.speed)),
       "with --realtime: simulated time units per second");
  return options;
}

// The options that only say what is shown or written: not recorded, so
// that a replay neither writes over the trace it reads nor asks a person.
po::options_description output_options(RunArguments& parsed) {
  po::options_description options("Output options");
  options.add_options()  //
      ("trace", path("FILE", parsed.trace),
       "write every event as JSON lines (ipem replay reads it)")  //
      ("dot", path("DIR", parsed.dot_dir),
       "write the plan after every cycle as DIR/cycle-N.dot")  //
      ("interactive", flag(parsed.interactive),
       "before every cycle, show the plan and take changes to the world: add (FACT), "
       "del (FACT), fail, step, continue")  //
      ("quiet,q", flag(parsed.quiet), "print only the outcome");
  return options;
}

// Everything `ipem run` and `ipem demo` take, in the order --help lists it.
po::options_description all_run_options(RunArguments& parsed) {
  po::options_description options = run_options(parsed);
  options.add(output_options(parsed));
  options.add(planner_options(parsed.config, parsed.budget));
  options.add(reading_options(parsed.reading));
  return options;
}

void print_run_options(std::ostream& out) {
  RunArguments unused;
  print_options(out, all_run_options(unused));
}

}  // namespace

RunArguments parse_run_arguments(const std::vector<std::string>& args, bool scenario_given) {
  RunArguments parsed;
  std::vector<std::string> files;
  const std::vector<po::option> given = parse_command_line(
      args, all_run_options(parsed), [&files](const std::string& file) { files.push_back(file); });
  RunArguments unused;
  const po::options_description output = output_options(unused);
  for (const po::option& option : given) {
    if (output.find_nothrow(option.string_key, false) != nullptr) continue;
    parsed.replayable.push_back("--" + option.string_key);
    parsed.replayable.insert(parsed.replayable.end(), option.value.begin(), option.value.end());
  }
  if (scenario_given) {
    if (!files.empty()) throw UsageError("'ipem demo' takes no file, found '" + files[0] + "'");
  } else if (files.size() != 1) {
    throw UsageError("expected one SCENARIO file, found " + std::to_string(files.size()));
  } else {
    parsed.scenario = files[0];
  }
  parsed.read_options = parsed.reading.options();
  if (parsed.interactive && !parsed.world_command.empty())
    throw UsageError("--interactive changes the simulated world; it cannot be used with --world");
  if (parsed.world_timeout && parsed.world_command.empty())
    throw UsageError("--world-timeout is for a world program; give one with --world");
  return parsed;
}

namespace {

// Whether the goal holds in the simulated world: for a goal with variables,
// under some assignment of objects that fit their types (few variables, so
// trying them all is fine). The first unmet part of the last try, if not.
std::optional<std::string> goal_unmet(const bb::PlanningTask& task, const sim::World& world) {
  const bb::Problem& problem = task.problem;
  std::vector<bb::ObjectId> args(problem.goal_parameters.size());
  std::optional<std::string> unmet = "the goal";
  const std::function<bool(std::size_t)> assign = [&](std::size_t i) {
    if (i == args.size()) {
      unmet = sim::unmet(task, problem.goal, args, world);
      return !unmet;
    }
    for (bb::ObjectId o = 0; o < problem.objects.size(); ++o) {
      if (!task.domain.fits(problem.objects[o].types, problem.goal_parameters[i].type)) continue;
      args[i] = o;
      if (assign(i + 1)) return true;
    }
    return false;
  };
  if (assign(0)) return std::nullopt;
  return unmet;
}

// How long the world program may stay silent: --world-timeout for its
// hello and for every answer, else the effector's defaults.
sim::ProcessEffectorOptions world_options(const RunArguments& parsed) {
  sim::ProcessEffectorOptions options;
  if (parsed.world_timeout)
    options.hello_timeout = options.response_timeout = *parsed.world_timeout;
  return options;
}

// The built-in scenario: the paper's Figure 1, next to the installed
// binary or in the source tree it was built from.
fs::path demo_scenario() { return examples_dir() / "scenarios/figure1.scenario"; }

// The interactive prompt, before a cycle: shows the plan, takes changes.
class Prompt {
 public:
  Prompt(const bb::PlanningTask& task, sim::Simulator& simulator, CommandIo io)
      : task_(task), simulator_(simulator), io_(io) {}

  // Returns what the person changed (empty when they only continued).
  std::vector<Intervention> ask(const bb::Plan& plan, std::uint64_t cycle) {
    std::vector<Intervention> made;
    if (running_free_) return made;
    io_.out << "-- before cycle " << cycle << ", t=" << simulator_.now() << "; plan:\n";
    for (bb::StepId s : plan.live_steps())
      io_.out << "   " << plan.step_name(s) << " [" << bb::to_string(plan.state(s)) << "]\n";
    while (true) {
      io_.out << "ipem> " << std::flush;
      std::string line;
      if (!std::getline(std::cin, line)) {
        running_free_ = true;  // end of input: let the run finish on its own
        return made;
      }
      std::istringstream words(line);
      std::string command;
      words >> command;
      std::string rest;
      std::getline(words, rest);
      if (command.empty() || command == "step" || command == "s") return made;
      if (command == "continue" || command == "c") {
        running_free_ = true;
        return made;
      }
      if (command == "add" || command == "del") {
        std::string error;
        const auto atom = parse_ground_atom(task_, rest, error);
        if (!atom) {
          io_.out << "   " << error << "\n";
          continue;
        }
        Intervention intervention{cycle, {sim::GroundLiteral{*atom, command == "add"}}, {}};
        simulator_.inject(intervention.changes);
        made.push_back(std::move(intervention));
        io_.out << "   done; it reaches the plan before this cycle\n";
        continue;
      }
      if (command == "fail") {
        const std::vector<sim::ExecutionId> running = simulator_.running_executions();
        if (running.empty()) {
          io_.out << "   nothing is running\n";
          continue;
        }
        simulator_.fail_now(running.front(), "failed at the prompt");
        made.push_back(Intervention{cycle, {}, running.front()});
        io_.out << "   execution " << running.front() << " fails now\n";
        continue;
      }
      io_.out << "   commands: step (or Enter) | continue | add (FACT) | del (FACT) | fail\n";
    }
  }

 private:
  const bb::PlanningTask& task_;
  sim::Simulator& simulator_;
  CommandIo io_;
  bool running_free_ = false;
};

}  // namespace

// Everything one run needs, built from a scenario and arguments; replay
// builds it again from a trace's header.
int run_scenario(const RunArguments& parsed, const fs::path& scenario_path, CommandIo io,
                 const std::vector<Intervention>* replayed, std::vector<json>* events_out) {
  sim::Scenario scenario;
  std::vector<pddl::Diagnostic> warnings;
  pddl::ReadOptions read_options = parsed.read_options;
  read_options.warnings = &warnings;
  auto print_warnings = [&] {
    for (const pddl::Diagnostic& w : warnings)
      io.err << w.where() << ": warning: " << w.message << "\n";
  };
  try {
    scenario = sim::read_scenario(scenario_path, read_options);
  } catch (const pddl::ReadError& e) {
    print_warnings();
    io.err << e.diagnostic().where() << ": error: " << e.diagnostic().message << "\n";
    return kExitBadInput;
  }
  print_warnings();
  if (parsed.effectors) scenario.settings.effectors = *parsed.effectors;
  if (parsed.seed) scenario.settings.seed = *parsed.seed;
  // The executive's copy is prepared (method preconditions become synthetic
  // actions, after the domain's own); the simulator keeps the original.
  bb::PlanningTask task = *scenario.task;
  std::unique_ptr<sim::Simulator> simulator;
  std::unique_ptr<sim::ProcessEffector> process;
  Assembly assembly;
  try {
    if (parsed.world_command.empty())
      simulator = std::make_unique<sim::Simulator>(*scenario.task, scenario.settings);
    else
      process = std::make_unique<sim::ProcessEffector>(*scenario.task, parsed.world_command,
                                                       world_options(parsed));
    assembly = assemble(task, parsed.config, Purpose::kExecution);
  } catch (const std::invalid_argument& e) {
    io.err << scenario_path.string() << ": error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::runtime_error& e) {  // SetupError, or the world program
    io.err << "ipem run: " << e.what() << "\n";
    return kExitBadInput;
  }

  std::ofstream trace_file;
  if (parsed.trace) {
    trace_file.open(*parsed.trace);
    if (!trace_file) {
      io.err << "ipem run: cannot write the trace " << *parsed.trace << "\n";
      return kExitBadInput;
    }
    trace_file << trace_header(fs::absolute(scenario_path), parsed.replayable).dump() << "\n";
  }
  if (parsed.dot_dir) {
    std::error_code error;
    fs::create_directories(*parsed.dot_dir, error);
    if (error) {
      io.err << "ipem run: cannot make " << *parsed.dot_dir << ": " << error.message() << "\n";
      return kExitBadInput;
    }
  }

  scheduler::ExecutiveOptions options;
  options.scheduler.threads = parsed.config.threads;
  options.scheduler.on_plugin_failure = parsed.config.on_plugin_failure;
  options.policy = parsed.policy;
  options.repair_cycles = parsed.repair_cycles;
  options.cycle_time = parsed.cycle_time.value_or(scenario.cycle_time.value_or(0));
  options.horizon = parsed.horizon ? parsed.horizon : scenario.horizon;
  options.budget = parsed.budget;
  // A search that never ends would hang the run: without a limit of the
  // user's, one generous enough for any scenario that can succeed.
  if (!options.budget.time && !options.budget.cycles) options.budget.cycles = kDefaultStepLimit;
  options.realtime = parsed.realtime;
  options.realtime_speed = parsed.speed;
  options.on_event = [&](const scheduler::TraceEvent& event) {
    if (!parsed.quiet) io.out << readable(event) << "\n";
    const json line = trace_event(task, event);
    // Flushed line by line: when the world stops answering, the trace says
    // how far the run got while ipem waits, and a run killed from outside
    // leaves every event before that.
    if (trace_file.is_open()) trace_file << line.dump() << std::endl;
    if (events_out) events_out->push_back(line);
  };
  if (parsed.dot_dir)
    options.after_cycle = [&](const bb::Plan& plan, std::uint64_t cycle, sim::Time) {
      char name[32];
      std::snprintf(name, sizeof name, "cycle-%05llu.dot", static_cast<unsigned long long>(cycle));
      std::ofstream dot(fs::path(*parsed.dot_dir) / name);
      bb::write_dot(plan, dot);
    };
  std::unique_ptr<Prompt> prompt;
  if (parsed.interactive) prompt = std::make_unique<Prompt>(*scenario.task, *simulator, io);
  std::size_t next_replayed = 0;
  std::uint64_t cycles_seen = 0;
  options.before_cycle = [&](const bb::Plan& plan, sim::Time) {
    const std::uint64_t cycle = ++cycles_seen;
    std::vector<Intervention> made;
    if (prompt) made = prompt->ask(plan, cycle);
    if (replayed) {
      for (; next_replayed < replayed->size() && (*replayed)[next_replayed].cycle == cycle;
           ++next_replayed) {
        const Intervention& intervention = (*replayed)[next_replayed];
        if (!simulator) continue;
        if (intervention.fail)
          simulator->fail_now(*intervention.fail, "failed at the prompt");
        else
          simulator->inject(intervention.changes);
      }
    }
    for (const Intervention& intervention : made)
      if (trace_file.is_open())
        trace_file << intervention_json(*scenario.task, intervention).dump() << "\n";
  };

  std::unique_ptr<scheduler::Executive> executive;
  try {
    executive = std::make_unique<scheduler::Executive>(
        task, std::move(assembly.sources), assembly.strategy,
        simulator ? static_cast<sim::Effector&>(*simulator) : *process, std::move(options));
  } catch (const std::invalid_argument& e) {
    io.err << "ipem run: the problem cannot be planned for: " << e.what() << "\n";
    return kExitBadInput;
  }
  const scheduler::ExecutionResult result = executive->run();
  if (trace_file.is_open()) trace_file << trace_result(result).dump() << "\n";

  io.err << "outcome: " << scheduler::to_string(result.outcome) << " (" << result.message << ")\n"
         << "simulated time: " << result.time << "\n"
         << "cycles: " << result.cycles << "\n"
         << "executions: " << result.executions << "\n"
         << "world changes observed: " << result.observations << "\n"
         << "fresh starts: " << result.restarts << "\n";
  if (result.outcome == scheduler::ExecutionOutcome::kGoalsAchieved && simulator) {
    // What the executive believes, checked against the world itself.
    const std::optional<std::string> unmet = goal_unmet(*scenario.task, simulator->world());
    if (unmet) {
      io.err << "ipem run: the plan finished but the world disagrees: " << *unmet << "\n";
      return kExitNotReached;
    }
    return kExitOk;
  }
  if (result.outcome == scheduler::ExecutionOutcome::kGoalsAchieved) return kExitOk;
  if (result.outcome == scheduler::ExecutionOutcome::kWorldFailed) {
    // Not bad input: the run started and the world ended it. The program is
    // gone (ProcessEffector kills and reaps it, with its process group).
    io.err << "ipem run: the world failed: " << result.message << "\n";
    return kExitNotReached;
  }
  if (result.outcome == scheduler::ExecutionOutcome::kStopped) {
    io.err << "ipem run: stopped: " << result.message << "\n";
    return kExitBadInput;
  }
  io.err << "ipem run: the goals were not reached: " << result.message << "\n";
  return kExitNotReached;
}

namespace {

int run_run(const std::vector<std::string>& args, CommandIo io) {
  const RunArguments parsed = parse_run_arguments(args, false);
  return run_scenario(parsed, parsed.scenario, io, nullptr, nullptr);
}

int run_demo(const std::vector<std::string>& args, CommandIo io) {
  const RunArguments parsed = parse_run_arguments(args, true);
  const fs::path scenario = demo_scenario();
  io.out << "ipem demo: the paper's Figure 1 (" << scenario.string() << ")\n";
  return run_scenario(parsed, scenario, io, nullptr, nullptr);
}

}  // namespace

Command run_command() {
  static const std::string description =
      "Reads a scenario (docs/scenarios.md: a domain, a problem and how the world\n"
      "behaves), then plans, executes and monitors in the simulator until the goals\n"
      "hold in the world. Prints one line per event: the decisions the search kept, the\n"
      "commitments (executions, excisions the world caused), the actions started and\n"
      "what the world did, with the simulated time and the cycle. Exit 0 when the goals\n"
      "hold; 1 when they cannot be reached or a limit ran out (the 'outcome:' line says\n"
      "why); 2 on bad input or a failing plugin. Without --time-limit or --step-limit a\n"
      "run stops after " +
      std::to_string(kDefaultStepLimit) + " cycles.\n";
  return Command{"run",
                 "Plan, execute and monitor a scenario in the simulator",
                 "ipem run SCENARIO [options]",
                 description,
                 &print_run_options,
                 &run_run};
}

Command demo_command() {
  return Command{"demo",
                 "Run the paper's Figure 1 scenario (see 'ipem run')",
                 "ipem demo [options]",
                 "Runs the paper's Figure 1 scenario (examples/scenarios/figure1.scenario): the\n"
                 "baby moves blocks before and during execution, a move bumps into a block, and\n"
                 "the plan is repaired until the goals hold. Takes the options of 'ipem run'.\n",
                 &print_run_options,
                 &run_demo};
}

}  // namespace ipem::apps

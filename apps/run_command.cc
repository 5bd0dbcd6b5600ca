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

}  // namespace

RunArguments parse_run_arguments(const std::vector<std::string>& args, bool scenario_given) {
  RunArguments parsed;
  ReadingOptions reading;
  std::vector<std::string> files;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    std::string name = arg, value;
    bool has_value = false;
    if (arg.rfind("--", 0) == 0 && arg.find('=') != std::string::npos) {
      name = arg.substr(0, arg.find('='));
      value = arg.substr(arg.find('=') + 1);
      has_value = true;
    }
    std::string taken;
    auto take = [&]() -> std::string {
      if (has_value) return taken = value;
      if (i + 1 >= args.size()) throw UsageError(name + " needs a value");
      return taken = args[++i];
    };
    bool replayable = true;
    if (parse_planner_option(name, take, parsed.config, parsed.budget)) {
    } else if (name == "--effectors") {
      parsed.effectors = parse_count(name, take(), 1, 1'000'000);
    } else if (name == "--seed") {
      parsed.seed = parse_count(name, take(), 0, std::numeric_limits<std::uint64_t>::max());
    } else if (name == "--policy") {
      const std::string policy = take();
      const auto parsed_policy = scheduler::parse_backtrack_policy(policy);
      if (!parsed_policy)
        throw UsageError("--policy takes 'carry-on' or 'afresh', not '" + policy + "'");
      parsed.policy = *parsed_policy;
    } else if (name == "--repair-cycles") {
      parsed.repair_cycles =
          parse_count(name, take(), 0, std::numeric_limits<std::uint64_t>::max());
    } else if (name == "--cycle-time") {
      parsed.cycle_time = parse_number(name, take(), 0);
    } else if (name == "--horizon") {
      parsed.horizon = parse_number(name, take(), 0);
    } else if (name == "--trace") {
      parsed.trace = take();
      replayable = false;
    } else if (name == "--dot") {
      parsed.dot_dir = take();
      replayable = false;
    } else if (name == "--world-timeout") {
      parsed.world_timeout = parse_number(name, take(), 1e-3);
    } else if (name == "--world") {
      std::istringstream words(take());
      parsed.world_command.clear();
      for (std::string word; words >> word;) parsed.world_command.push_back(word);
      if (parsed.world_command.empty()) throw UsageError("--world needs a command");
    } else if (name == "--realtime" && !has_value) {
      parsed.realtime = true;
    } else if (name == "--speed") {
      parsed.speed = parse_number(name, take(), 1e-6);
    } else if (name == "--interactive" && !has_value) {
      parsed.interactive = true;
      replayable = false;
    } else if (!has_value && reading.parse(name)) {
    } else if ((name == "--quiet" || name == "-q") && !has_value) {
      parsed.quiet = true;
      replayable = false;
    } else if (arg.size() > 1 && arg[0] == '-') {
      throw UsageError("unknown option '" + arg + "'");
    } else {
      files.push_back(arg);
      continue;
    }
    if (replayable) {
      parsed.replayable.push_back(name);
      if (!taken.empty()) parsed.replayable.push_back(taken);
    }
  }
  if (scenario_given) {
    if (!files.empty()) throw UsageError("'ipem demo' takes no file, found '" + files[0] + "'");
  } else if (files.size() != 1) {
    throw UsageError("expected one SCENARIO file, found " + std::to_string(files.size()));
  } else {
    parsed.scenario = files[0];
  }
  parsed.read_options = reading.options();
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

constexpr const char* kRunOptionsHelp =
    "  --effectors N              effectors (manipulators) in the world; overrides the scenario\n"
    "  --seed N                   seed of the world's random streams; overrides the scenario\n"
    "  --policy P                 after a dead end below a commitment: 'afresh' (default, a\n"
    "                             new plan for the same goals) or 'carry-on' (backtrack to\n"
    "                             earlier choice points; depth-first strategies)\n"
    "  --repair-cycles N          cycles a repair after a world change may take before the\n"
    "                             run starts afresh (default: as many as the plan took, at\n"
    "                             least 100; 0: never)\n"
    "  --cycle-time T             simulated time one planning cycle takes (scenario, else 0)\n"
    "  --horizon T                give up after simulated time T (scenario, else none)\n"
    "  --trace FILE               write every event as JSON lines (ipem replay reads it)\n"
    "  --dot DIR                  write the plan after every cycle as DIR/cycle-N.dot\n"
    "  --world \"PROGRAM ARGS\"     the world is this program (e.g. bin/ipem-sim-world DOMAIN\n"
    "                             PROBLEM), over the line-JSON effector protocol\n"
    "                             (docs/effector-protocol.md); the scenario then gives only\n"
    "                             the domain, problem, horizon and cycle time. A world that\n"
    "                             exits, hangs or babbles ends the run (exit 1)\n"
    "  --world-timeout T          seconds the world program may stay silent before an\n"
    "                             answer (its hello included) before it counts as hung (10)\n"
    "  --realtime                 run the world against the wall clock\n"
    "  --speed X                  with --realtime: simulated time units per second (1)\n"
    "  --interactive              before every cycle, show the plan and take changes to\n"
    "                             the world: add (FACT), del (FACT), fail, step, continue\n"
    "  -q, --quiet                print only the outcome\n"
    "Without --time-limit or --step-limit a run stops after 1000000 cycles.\n";

}  // namespace

Command run_command() {
  static const std::string help =
      "Reads a scenario (docs/scenarios.md: a domain, a problem and how the world\n"
      "behaves), then plans, executes and monitors in the simulator until the goals\n"
      "hold in the world. Prints one line per event: the decisions the search kept, the\n"
      "commitments (executions, excisions the world caused), the actions started and\n"
      "what the world did, with the simulated time and the cycle. Exit 0 when the goals\n"
      "hold; 1 when they cannot be reached or a limit ran out (the 'outcome:' line says\n"
      "why); 2 on bad input or a failing plugin.\n"
      "\n"
      "Options:\n" +
      std::string(kRunOptionsHelp) + std::string(kPlannerOptionsHelp) + kReadingOptionsHelp;
  return Command{"run", "Plan, execute and monitor a scenario in the simulator",
                 "ipem run SCENARIO [options]", help, &run_run};
}

Command demo_command() {
  static const std::string help =
      "Runs the paper's Figure 1 scenario (examples/scenarios/figure1.scenario): the\n"
      "baby moves blocks before and during execution, a move bumps into a block, and\n"
      "the plan is repaired until the goals hold. Takes the options of 'ipem run'.\n";
  return Command{"demo", "Run the paper's Figure 1 scenario (see 'ipem run')",
                 "ipem demo [options]", help, &run_demo};
}

}  // namespace ipem::apps

// A seeded property test of the executive: for many seeds, a random world
// (durations, time-outs, effect delays, failures of every mode, hangs,
// exogenous moves of a third party, 1 to 4 effectors, a cycle time, a
// horizon) around one of the project's own problems (PDDL and HDDL: the
// paper's blocks, the one-arm blocks, logistics, depot, transport and the
// dinner), run with both shipped strategies. Whatever the outcome, after
// every cycle
// - the plan is well-formed (blackboard::check_well_formed);
// - every fact change the world reported reached the blackboard exactly
//   once and in order: the trace's kObserved events are the effector's fact
//   observations, and the CWD's live facts are the problem's init with them
//   applied, which is also the simulated world itself;
// and at the end a run that claims the goals achieved has them hold in the
// simulated world, the same seed gives the same events again, and the
// default strategy reaches the goals of every seed whose goals stay
// reachable: a run that ends without them fails unless an independent
// ground search (guides::forward_search, or guides::htn_search for the
// initial task network) finds no plan from the world as the run left it.
//
// The number of seeds: IPEM_PROPERTY_SEEDS in the environment, else fewer
// under sanitizers (IPEM_TEST_SANITIZED, set by CMake) than in a plain build.
// IPEM_PROPERTY_VERBOSE=1 prints each seed's world, outcome and time;
// IPEM_PROPERTY_DUMP=N prints the events of seed N's runs.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "blackboard/method_preconditions.h"
#include "blackboard/well_formed.h"
#include "knowledge_sources/registry.h"
#include "pddl/reader.h"
#include "plugins/builtin/builtin_plugins.h"
#include "plugins/guides/forward_search.h"
#include "plugins/guides/htn_search.h"
#include "scheduler/executive.h"
#include "sim/scenario.h"
#include "sim/simulator.h"
#include "tests/scheduler/third_parties.h"

namespace ipem::scheduler {
namespace {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;
namespace fs = std::filesystem;
using testing::arm_baby_move;
using testing::baby_move;
using testing::find_predicate;
using testing::package_carried;

#ifndef IPEM_TEST_SANITIZED
#define IPEM_TEST_SANITIZED 0
#endif

int seed_count() {
  if (const char* text = std::getenv("IPEM_PROPERTY_SEEDS")) return std::max(1, std::atoi(text));
  return IPEM_TEST_SANITIZED ? 30 : 100;
}

fs::path examples() { return fs::path(IPEM_SOURCE_DIR) / "examples"; }

// The problems the worlds are built around. Read once: the simulator keeps
// the original task, every executive a prepared copy of its own.
// How a third party may change a problem's world behind the plan's back.
enum class ThirdParty : std::uint8_t {
  kNone,
  kBlocks,     // on/clear: a clear block onto another clear place (the baby)
  kArm,        // on/on-table/clear/arm-empty: a clear block to or from the table
  kLogistics,  // at: a package lying somewhere carried to another location
};

struct BaseProblem {
  std::string name;
  std::shared_ptr<const bb::PlanningTask> task;
  sim::SimulationSettings settings;  // what the world must know (sensing)
  ThirdParty third_party = ThirdParty::kNone;
};

const std::vector<BaseProblem>& base_problems() {
  static const std::vector<BaseProblem> problems = [] {
    std::vector<BaseProblem> out;
    const auto read = [&](const std::string& name, const std::string& domain,
                          const std::string& problem, ThirdParty third_party) {
      out.push_back(
          BaseProblem{name,
                      std::make_shared<const bb::PlanningTask>(pddl::read_files(
                          examples() / "domains" / domain, examples() / "domains" / problem)),
                      {},
                      third_party});
    };
    read("sussman", "blocks/domain.pddl", "blocks/sussman.pddl", ThirdParty::kBlocks);
    read("blocks figure1", "blocks/domain.pddl", "blocks/figure1.pddl", ThirdParty::kBlocks);
    read("typed figure1", "figure1/domain.pddl", "figure1/problem.pddl", ThirdParty::kBlocks);
    read("one-arm sussman", "blocks-arm/domain.pddl", "blocks-arm/sussman.pddl", ThirdParty::kArm);
    read("logistics", "logistics/domain.pddl", "logistics/two-cities.pddl", ThirdParty::kLogistics);
    read("depot", "depot/domain.pddl", "depot/two-crates.pddl", ThirdParty::kNone);
    read("transport", "transport/domain.hddl", "transport/two-packages.hddl", ThirdParty::kNone);
    // The dinner scenario says what asking Sandy reveals; its other
    // settings are replaced by random ones.
    sim::Scenario dinner = sim::read_scenario(examples() / "scenarios" / "dinner.scenario");
    sim::SimulationSettings sensing;
    for (const auto& [action, settings] : dinner.settings.actions)
      if (!settings.sensed.empty()) sensing.actions[action].sensed = settings.sensed;
    out.push_back(BaseProblem{"dinner", dinner.task, sensing, ThirdParty::kNone});
    return out;
  }();
  return problems;
}

// One random world around a problem, and how the executive runs in it.
struct RandomRun {
  const BaseProblem* problem = nullptr;
  sim::SimulationSettings settings;
  BacktrackPolicy policy = BacktrackPolicy::kAfresh;
  sim::Time cycle_time = 0;
  sim::Time horizon = 0;
  std::string description;  // for failure messages
  // Actions this world never lets end: their time-out comes before their
  // end, so every execution is cancelled. The goals count as reachable
  // only without them.
  std::vector<bb::ActionId> never_completes;
};

RandomRun make_random_run(std::uint64_t seed) {
  std::mt19937_64 random(seed * 7919 + 17);
  const auto uniform = [&](double low, double high) {
    return std::uniform_real_distribution<double>(low, high)(random);
  };
  const auto pick = [&](std::size_t count) {
    return std::uniform_int_distribution<std::size_t>(0, count - 1)(random);
  };
  RandomRun run;
  const std::vector<BaseProblem>& problems = base_problems();
  run.problem = &problems[seed % problems.size()];
  const bb::PlanningTask& task = *run.problem->task;
  run.settings = run.problem->settings;
  run.settings.seed = seed;
  run.settings.effectors = 1 + pick(4);
  std::ostringstream description;
  description << "seed " << seed << " on " << run.problem->name << ", " << run.settings.effectors
              << " effector(s)";

  sim::Time shortest = 1e9;
  for (bb::ActionId action = 0; action < task.domain.actions.size(); ++action) {
    sim::ActionSettings& settings = run.settings.actions[action];
    settings.duration = uniform(0.5, 4.0);
    shortest = std::min(shortest, settings.duration);
    // Mostly a time-out after the end; sometimes before it, so that only
    // the time-out ends the step and the execution is cancelled.
    settings.timeout = settings.duration * (pick(16) == 0 ? uniform(0.5, 0.95) : uniform(1.1, 3));
    if (settings.timeout < settings.duration) run.never_completes.push_back(action);
    // Some effects land early (the pick-up of Figure 1): in the second half
    // of the move, after the baby's events below.
    for (std::uint32_t effect = 0; effect < task.domain.actions[action].effects.size(); ++effect)
      if (pick(4) == 0) settings.effect_delays[effect] = settings.duration * uniform(0.5, 1.0);
  }

  // Failures that leave the world physically possible: nothing lands, or
  // everything does (with a hang only the time-out catches).
  const int failure_rules = static_cast<int>(pick(3));
  for (int i = 0; i < failure_rules; ++i) {
    sim::FailureRule rule;
    rule.action = static_cast<bb::ActionId>(pick(task.domain.actions.size()));
    if (pick(3) == 0)
      rule.occurrence = static_cast<std::uint32_t>(1 + pick(2));
    else
      rule.probability = uniform(0.05, 0.3);
    switch (pick(4)) {
      case 0:
        rule.mode = sim::FailureRule::Mode::kNothing;
        break;
      case 1:
        rule.mode = sim::FailureRule::Mode::kPartial;
        rule.effects = std::vector<std::uint32_t>{};
        break;
      case 2:
        rule.mode = sim::FailureRule::Mode::kSideEffects;
        break;
      default:
        rule.mode = sim::FailureRule::Mode::kHang;
        break;
    }
    description << ", failure of "
                << task.domain.symbols.name(task.domain.actions[rule.action].name) << " mode "
                << static_cast<int>(rule.mode);
    run.settings.failures.push_back(std::move(rule));
  }

  // The third party: up to two changes, each possible in the world the
  // previous one left, before any execution has landed an effect.
  if (run.problem->third_party != ThirdParty::kNone) {
    std::set<bb::GroundAtom> world(task.problem.init.begin(), task.problem.init.end());
    const int moves = static_cast<int>(pick(3));
    sim::Time at = 0;
    for (int i = 0; i < moves; ++i) {
      at = uniform(at, 0.45 * shortest);
      std::optional<std::vector<sim::GroundLiteral>> changes;
      switch (run.problem->third_party) {
        case ThirdParty::kBlocks:
          changes = baby_move(task, world, random);
          break;
        case ThirdParty::kArm:
          changes = arm_baby_move(task, world, random);
          break;
        case ThirdParty::kLogistics:
          changes = package_carried(task, world, random);
          break;
        case ThirdParty::kNone:
          break;
      }
      if (changes) run.settings.events.push_back(sim::ScheduledEvent{at, std::move(*changes)});
    }
    description << ", " << run.settings.events.size() << " third-party change(s)";
  }

  run.policy = pick(2) == 0 ? BacktrackPolicy::kAfresh : BacktrackPolicy::kCarryOn;
  const double cycle_times[] = {0, 0, 0.05, 0.2};
  run.cycle_time = cycle_times[pick(4)];
  // Far enough for every plan of these problems, hangs and repairs
  // included: a run ends at its goals, not at the horizon.
  run.horizon = uniform(300, 400);
  description << ", " << to_string(run.policy) << ", cycle time " << run.cycle_time << ", horizon "
              << run.horizon;
  run.description = description.str();
  return run;
}

// The simulator behind the executive, recording every fact change it
// reports, so that the test can tell each reached the blackboard once.
class RecordingEffector : public sim::Effector {
 public:
  explicit RecordingEffector(sim::Simulator& world) : world_(world) {}

  sim::Time now() const override { return world_.now(); }
  std::size_t effector_count() const override { return world_.effector_count(); }
  std::size_t free_effectors() const override { return world_.free_effectors(); }
  sim::StartResult start(const sim::GroundAction& action) override { return world_.start(action); }
  sim::Time timeout(bb::ActionId action) const override { return world_.timeout(action); }
  bool cancel(sim::ExecutionId execution) override { return world_.cancel(execution); }
  std::optional<sim::Time> next_event_time() const override { return world_.next_event_time(); }
  std::vector<sim::Observation> advance_until(sim::Time until) override {
    std::vector<sim::Observation> observations = world_.advance_until(until);
    for (const sim::Observation& observation : observations)
      if (observation.kind == sim::Observation::Kind::kFactAdded ||
          observation.kind == sim::Observation::Kind::kFactDeleted)
        fact_changes_.push_back(observation);
    return observations;
  }

  const std::vector<sim::Observation>& fact_changes() const { return fact_changes_; }

 private:
  sim::Simulator& world_;
  std::vector<sim::Observation> fact_changes_;
};

// Whether the goal holds in `world`: for a goal with variables, under some
// assignment of objects of their types.
bool goal_holds(const bb::PlanningTask& task, const sim::World& world) {
  const bb::Problem& problem = task.problem;
  std::vector<bb::ObjectId> args(problem.goal_parameters.size());
  const std::function<bool(std::size_t)> assign = [&](std::size_t i) {
    if (i == args.size()) return !sim::unmet(task, problem.goal, args, world).has_value();
    for (bb::ObjectId o = 0; o < problem.objects.size(); ++o) {
      if (!task.domain.fits(problem.objects[o].types, problem.goal_parameters[i].type)) continue;
      args[i] = o;
      if (assign(i + 1)) return true;
    }
    return false;
  };
  return assign(0);
}

std::string describe_atoms(const bb::PlanningTask& task, const std::set<bb::GroundAtom>& atoms) {
  std::string out;
  for (const bb::GroundAtom& atom : atoms) out += " " + sim::describe(task, atom);
  return out;
}

// Whether an independent ground search finds a plan for the goals (and,
// for an HTN problem, the initial task network) from `world`: the state
// space planner for PDDL, the progression HTN planner for HDDL, both only
// on their own budget of states.
bool goals_reachable(const bb::PlanningTask& prepared, const std::set<bb::GroundAtom>& world,
                     const RandomRun& run) {
  // The actions that never end in this world need what never holds, and
  // what sensing reveals is the world's to say: an Ivar takes the object
  // the world answers, not one the search would like.
  bb::PlanningTask task = prepared;
  for (const auto& [action, settings] : run.settings.actions)
    for (const auto& [parameter, object] : settings.sensed)
      task.domain.actions[action].precondition.equalities.push_back(
          bb::Equality{bb::Term::parameter(parameter), bb::Term::constant(object), true});
  const std::vector<bb::ActionId>& never_completes = run.never_completes;
  if (!never_completes.empty()) {
    const auto never = static_cast<bb::PredicateId>(task.domain.predicates.size());
    task.domain.predicates.push_back(bb::Predicate{task.domain.symbols.intern("never"), {}});
    for (const bb::ActionId action : never_completes)
      task.domain.actions[action].precondition.literals.push_back(
          bb::Literal{bb::Atom{never, {}}, true});
  }
  const std::vector<bb::GroundAtom> state(world.begin(), world.end());
  const bb::Problem& problem = task.problem;
  const auto limits = plugins::guides::ForwardSearchLimits::at_most(200000, 0);
  using Outcome = plugins::guides::ForwardSearchResult::Outcome;
  if (!problem.goal_parameters.empty()) {
    const plugins::guides::LiftedGoal goal{problem.goal_parameters, &problem.goal};
    return plugins::guides::forward_search(task, state, goal, limits).outcome == Outcome::kFound;
  }
  std::vector<plugins::guides::GroundGoal> goals;
  for (const bb::Literal& literal : problem.goal.literals) {
    plugins::guides::GroundGoal goal{{literal.atom.predicate, {}}, literal.positive};
    for (const bb::Term& term : literal.atom.args) goal.atom.args.push_back(term.index);
    goals.push_back(std::move(goal));
  }
  if (problem.has_htn)
    return plugins::guides::htn_search(task, state, goals, limits).outcome == Outcome::kFound;
  return plugins::guides::forward_search(task, state, goals, limits).outcome == Outcome::kFound;
}

// What a run did, as far as determinism is concerned.
struct RunRecord {
  ExecutionResult result;
  std::vector<std::string> events;    // kind, time, cycle and text of each
  std::vector<std::uint64_t> cycles;  // the cycle of each event
  bool invariants_held = true;
  // A run that did not reach its goals: whether they were still reachable
  // from the world it left.
  bool goals_reachable_at_end = false;
};

// Runs the executive with `strategy_name` in the world `run` describes,
// checking the invariants after every cycle. A broken invariant fails the
// test once per run (the first one), with the run's description.
RunRecord run_and_check(const RandomRun& run, const std::string& strategy_name) {
  const bb::PlanningTask& original = *run.problem->task;
  bb::PlanningTask task = original;  // the executive's, prepared; the world keeps the original
  blackboard::prepare_hierarchical_task(task);

  ks::Registry registry;
  plugins::register_builtin_plugins(registry);
  const std::optional<std::uint32_t> strategy_index = registry.find_strategy(strategy_name);
  if (!strategy_index) throw std::runtime_error("no strategy " + strategy_name);
  const std::shared_ptr<ks::Strategy> strategy = registry.create_strategy(*strategy_index, {});
  const ks::SearchSettings search = strategy->search_settings();
  // Every knowledge source, with the settings the strategy asks of it, as
  // `ipem run` assembles them.
  std::vector<ks::GuardedKnowledgeSource> sources =
      ks::make_guarded_knowledge_sources(registry, search.knowledge_source_settings);
  const StrategyHandle handle{strategy, strategy_name,
                              registry.plugin_of(registry.strategies()[*strategy_index]).name};

  sim::Simulator simulator(original, run.settings);
  RecordingEffector effector(simulator);

  RunRecord record;
  const std::string context = run.description + ", strategy " + strategy_name;
  const auto broken = [&](const std::string& what) {
    if (record.invariants_held) ADD_FAILURE() << context << ": " << what;
    record.invariants_held = false;
  };
  std::vector<sim::Observation> observed;  // the trace's kObserved, in order
  std::set<bb::GroundAtom> believed(original.problem.init.begin(), original.problem.init.end());

  ExecutiveOptions options;
  options.scheduler.threads = 1;
  options.policy = run.policy;
  options.cycle_time = run.cycle_time;
  options.horizon = run.horizon;
  // A step limit, so that a run is the same every time (the successful
  // runs of these worlds take at most about 150 cycles), and a time limit
  // only as a safety net, far above what a run takes even on a loaded
  // machine. A run that hits it is compared for determinism only over the
  // cycles both runs completed.
  options.budget.cycles = 600;
  options.budget.time = std::chrono::duration<double>(IPEM_TEST_SANITIZED ? 120.0 : 30.0);
  options.on_event = [&](const TraceEvent& event) {
    std::ostringstream line;
    line << to_string(event.kind) << " " << event.time << " #" << event.cycle << " " << event.text;
    record.events.push_back(line.str());
    record.cycles.push_back(event.cycle);
    if (event.kind != TraceEvent::Kind::kObserved) return;
    if (!event.observation) return broken("an observed event without its observation");
    observed.push_back(*event.observation);
    if (event.observation->kind == sim::Observation::Kind::kFactAdded)
      believed.insert(event.observation->fact);
    else
      believed.erase(event.observation->fact);
  };
  options.after_cycle = [&](const bb::Plan& plan, std::uint64_t cycle, sim::Time now) {
    const std::string when =
        "after cycle " + std::to_string(cycle) + " at t=" + std::to_string(now) + ": ";
    const std::vector<std::string> defects = bb::check_well_formed(plan);
    if (!defects.empty()) broken(when + "the plan is ill-formed: " + defects.front());
    if (observed != effector.fact_changes())
      broken(when + std::to_string(effector.fact_changes().size()) +
             " fact changes reported by the world, " + std::to_string(observed.size()) +
             " observed events, or not the same ones");
    std::set<bb::GroundAtom> cwd;
    for (bb::CwdFactId fact = 0; fact < plan.cwd_slot_count(); ++fact)
      if (plan.cwd_fact_alive(fact)) cwd.insert(plan.cwd_fact(fact));
    if (cwd != believed)
      broken(when + "the CWD is" + describe_atoms(original, cwd) + "\nbut the observations say" +
             describe_atoms(original, believed));
    if (believed != simulator.world().atoms())
      broken(when + "the observations say" + describe_atoms(original, believed) +
             "\nbut the world is" + describe_atoms(original, simulator.world().atoms()));
  };

  Executive executive(task, std::move(sources), handle, effector, std::move(options));
  record.result = executive.run();
  const ExecutionResult& result = record.result;
  if (const char* dump = std::getenv("IPEM_PROPERTY_DUMP");
      dump && run.description.starts_with("seed " + std::string(dump) + " "))
    for (const std::string& line : record.events) std::cout << line << "\n";
  std::ostringstream end;
  end << "done " << to_string(result.outcome) << " " << result.time << " " << result.cycles << " "
      << result.executions << " " << result.observations << " " << result.restarts << " "
      << result.commitments;
  record.events.push_back(end.str());

  if (result.outcome == ExecutionOutcome::kStopped)
    broken("the run stopped (a plugin or the effector failed): " + result.message);
  if (result.observations != observed.size())
    broken("the result counts " + std::to_string(result.observations) +
           " observations, the trace " + std::to_string(observed.size()));
  if (result.outcome != ExecutionOutcome::kGoalsAchieved)
    record.goals_reachable_at_end = goals_reachable(task, simulator.world().atoms(), run);
  if (result.outcome == ExecutionOutcome::kGoalsAchieved &&
      !goal_holds(original, simulator.world()))
    broken("the goals were reported achieved but do not hold in the world:" +
           describe_atoms(original, simulator.world().atoms()));
  return record;
}

// Whether the wall-clock safety net, not the run, decided the end.
bool ended_by_the_clock(const RunRecord& record) {
  return record.result.outcome == ExecutionOutcome::kBudget &&
         record.result.message.starts_with("the time limit");
}

class ExecutiveProperty : public ::testing::TestWithParam<std::string> {};

TEST_P(ExecutiveProperty, InvariantsHoldInRandomWorlds) {
  const std::string strategy = GetParam();
  const int seeds = seed_count();
  int achieved = 0;
  std::vector<int> missed;
  std::string missed_text;
  std::map<ExecutionOutcome, int> outcomes;
  for (int seed = 0; seed < seeds; ++seed) {
    const RandomRun run = make_random_run(static_cast<std::uint64_t>(seed));
    const auto started = std::chrono::steady_clock::now();
    const RunRecord first = run_and_check(run, strategy);
    const std::chrono::duration<double> took = std::chrono::steady_clock::now() - started;
    ++outcomes[first.result.outcome];
    if (first.result.outcome == ExecutionOutcome::kGoalsAchieved) ++achieved;
    if (first.goals_reachable_at_end) {
      missed.push_back(seed);
      missed_text += "\n  " + run.description + ": " +
                     std::string(to_string(first.result.outcome)) + ", " + first.result.message;
    }
    // Determinism: the same seed again gives the same events.
    const RunRecord second = run_and_check(run, strategy);
    if (!ended_by_the_clock(first) && !ended_by_the_clock(second)) {
      EXPECT_EQ(first.events, second.events) << run.description << ", strategy " << strategy
                                             << ": the same seed gave different events";
    } else {
      // Equal in the cycles both completed: the stop itself reports the
      // path to the plan it stopped at, which depends on when.
      const std::uint64_t stopped = std::min(first.result.cycles, second.result.cycles);
      const auto before_stop = [&](const RunRecord& record) {
        std::vector<std::string> events;
        for (std::size_t i = 0; i < record.cycles.size(); ++i)
          if (record.cycles[i] < stopped) events.push_back(record.events[i]);
        return events;
      };
      EXPECT_EQ(before_stop(first), before_stop(second))
          << run.description << ", strategy " << strategy
          << ": the same seed gave different events before the time limit";
    }
    if (std::getenv("IPEM_PROPERTY_VERBOSE"))
      std::cout << run.description << ": " << to_string(first.result.outcome) << " after "
                << first.result.cycles << " cycles in " << took.count() << " s ("
                << first.result.message << ")\n";
  }
  std::ostringstream summary;
  for (const auto& [outcome, count] : outcomes)
    summary << " " << to_string(outcome) << ": " << count;
  std::cout << "[ " << strategy << " ] " << seeds << " seeds;" << summary.str() << "\n";
  // Every seed whose goals stay reachable reaches them with the default
  // strategy; the paper's depth-first one must reach a fair share.
  if (strategy == "best-first")
    EXPECT_EQ(missed.size(), 0u) << "goals still reachable but not reached:" << missed_text;
  else
    EXPECT_GE(achieved, std::max(1, seeds / 4)) << summary.str();
}

// After `ask` has run, the executive settles its Ivar and the range from
// the sensed (likes sandy fondue) binds it to fondue (docs/running.md,
// Ivars): the plan stays well-formed, since an answered Ivar may be bound.
// (Found by this test: the check used to test the schema's Ivar positions.)
TEST_P(ExecutiveProperty, SensedIvarBoundToItsAnswerIsWellFormed) {
  RandomRun dinner;
  for (const BaseProblem& problem : base_problems())
    if (problem.name == "dinner") dinner.problem = &problem;
  ASSERT_NE(dinner.problem, nullptr);
  dinner.settings = dinner.problem->settings;  // Sandy likes fondue; defaults otherwise
  dinner.horizon = 100;
  dinner.description = "the dinner with default settings";
  const RunRecord record = run_and_check(dinner, GetParam());
  EXPECT_EQ(record.result.outcome, ExecutionOutcome::kGoalsAchieved) << record.result.message;
}

INSTANTIATE_TEST_SUITE_P(Strategies, ExecutiveProperty, ::testing::Values("best-first", "ipem"),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = info.param;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

}  // namespace
}  // namespace ipem::scheduler

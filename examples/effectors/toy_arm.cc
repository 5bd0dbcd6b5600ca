// A user-written effector: how to put ipem in charge of a real system.
//
// `ToyArmDriver` stands in for a vendor's robot-arm SDK, the kind of API a
// real system offers: it knows nothing of PDDL, takes asynchronous commands
// by name ("put block a onto c"), calls back when a command ends, and has a
// camera that reports what stands on what. `ToyArmEffector` implements
// sim::Effector (sim/effector.h) on top of it: it translates the planner's
// ground actions into commands, the callbacks into kFinished/kFailed, and
// every change the camera sees into kFactAdded/kFactDeleted observations,
// blamed on the running command or, when none runs, on nobody (an exogenous
// change). The executive (scheduler/executive.h) never reads the world: it
// only starts actions and learns from observations, exactly as here.
//
// The driver's first attempt to move block `a` slips (the gripper opens too
// early and the block stays where it was), so the run shows the monitoring
// loop: the failed step times out, is excised, and the plan is repaired.
//
// Usage: ipem-example-toy-arm [DOMAIN PROBLEM]   (default: the Sussman
// anomaly of examples/domains/blocks). Exit 0 when the goals hold.

#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "blackboard/method_preconditions.h"
#include "knowledge_sources/guard.h"
#include "knowledge_sources/registry.h"
#include "pddl/reader.h"
#include "plugins/builtin/builtin_plugins.h"
#include "scheduler/executive.h"
#include "sim/effector.h"

namespace {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;
namespace sch = ipem::scheduler;
namespace sim = ipem::sim;

// ---- the "vendor SDK": no ipem types in here ----

class ToyArmDriver {
 public:
  using Done = std::function<void(bool ok, const std::string& why)>;

  // `below` says what each block stands on (a block or a table place).
  explicit ToyArmDriver(std::map<std::string, std::string> below) : below_(std::move(below)) {}

  // Starts moving `block` onto `target`; the arm is busy for kMoveSeconds.
  bool send_move(const std::string& block, const std::string& target, Done done) {
    if (busy_) return false;
    busy_ = true;
    command_ = {block, target, clock_ + kMoveSeconds, std::move(done)};
    return true;
  }
  // Lets `seconds` of the arm's time pass; callbacks run from here.
  void tick_until(double until) {
    clock_ = until;
    if (!busy_ || clock_ < command_.ends) return;
    busy_ = false;
    const bool slips = command_.block == "a" && !slipped_once_;
    if (slips) {
      slipped_once_ = true;
      command_.done(false, "the gripper opened too early; " + command_.block + " did not move");
      return;
    }
    below_[command_.block] = command_.target;
    command_.done(true, "");
  }
  // Stops the command where it is; no callback comes. (This toy arm stops
  // before it lets go, so the block stays put.)
  void abort() { busy_ = false; }
  bool busy() const { return busy_; }
  std::optional<double> next_change() const {
    return busy_ ? std::optional<double>(command_.ends) : std::nullopt;
  }
  double clock() const { return clock_; }
  // The camera: what stands on what, as the arm's vision system reports it.
  const std::map<std::string, std::string>& scan() const { return below_; }

  static constexpr double kMoveSeconds = 2.0;

 private:
  struct Command {
    std::string block, target;
    double ends = 0;
    Done done;
  };
  std::map<std::string, std::string> below_;
  double clock_ = 0;
  bool busy_ = false;
  bool slipped_once_ = false;
  Command command_;
};

// ---- the user's effector: the only ipem-facing code of the integration ----

class ToyArmEffector final : public sim::Effector {
 public:
  ToyArmEffector(const bb::PlanningTask& task, ToyArmDriver& driver)
      : task_(task), driver_(driver) {
    for (bb::ObjectId o = 0; o < task.problem.objects.size(); ++o) object_ids_[name_of(o)] = o;
    for (bb::ActionId a = 0; a < task.domain.actions.size(); ++a)
      if (task.domain.symbols.name(task.domain.actions[a].name) == "move") move_ = a;
    for (bb::PredicateId p = 0; p < task.domain.predicates.size(); ++p) {
      const std::string_view name = task.domain.symbols.name(task.domain.predicates[p].name);
      if (name == "on") on_ = p;
      if (name == "clear") clear_ = p;
    }
    if (!move_ || !on_ || !clear_)
      throw std::invalid_argument("the toy arm needs a domain with move, on and clear");
    seen_ = facts_from(driver_.scan());
  }

  sim::Time now() const override { return driver_.clock(); }
  std::size_t effector_count() const override { return 1; }
  std::size_t free_effectors() const override { return driver_.busy() ? 0 : 1; }

  sim::StartResult start(const sim::GroundAction& action) override {
    if (driver_.busy()) return {sim::StartStatus::kNoFreeEffector, 0, 0, "the arm is busy"};
    if (action.action != *move_)
      return {sim::StartStatus::kUnknownAction, 0, 0, "the arm can only move blocks"};
    if (action.args.size() != 3 || !action.args[0] || !action.args[2])
      return {sim::StartStatus::kBadArguments, 0, 0, "move needs a block and a target"};
    const sim::ExecutionId id = ++last_execution_;
    const bool sent = driver_.send_move(name_of(*action.args[0]), name_of(*action.args[2]),
                                        [this, id](bool ok, const std::string& why) {
                                          sim::Observation done;
                                          done.kind = ok ? sim::Observation::Kind::kFinished
                                                         : sim::Observation::Kind::kFailed;
                                          done.time = driver_.clock();
                                          done.execution = id;
                                          done.reason = why;
                                          callbacks_.push_back(std::move(done));
                                        });
    if (!sent) return {sim::StartStatus::kNoFreeEffector, 0, 0, "the arm refused the command"};
    running_ = id;
    return {sim::StartStatus::kStarted, id, 0, ""};
  }

  // Twice the motion time: a move that has not reported by then is stuck.
  sim::Time timeout(bb::ActionId action) const override {
    if (action != *move_) throw std::invalid_argument("the arm can only move blocks");
    return 2 * ToyArmDriver::kMoveSeconds;
  }
  bool cancel(sim::ExecutionId execution) override {
    if (running_ != execution || !driver_.busy()) return false;
    driver_.abort();
    running_.reset();
    return true;
  }
  std::optional<sim::Time> next_event_time() const override { return driver_.next_change(); }

  // Runs the arm to `until`, then reports the camera's changes (caused by
  // the command that was running, if any) and the command's end.
  std::vector<sim::Observation> advance_until(sim::Time until) override {
    if (until < driver_.clock()) throw std::invalid_argument("time cannot go back");
    driver_.tick_until(until);
    std::vector<sim::Observation> out;
    const std::set<bb::GroundAtom> now_seen = facts_from(driver_.scan());
    const auto observe = [&](sim::Observation::Kind kind, const bb::GroundAtom& fact) {
      sim::Observation o;
      o.kind = kind;
      o.time = until;
      o.execution = running_;
      o.fact = fact;
      out.push_back(std::move(o));
    };
    for (const bb::GroundAtom& fact : seen_)
      if (!now_seen.contains(fact)) observe(sim::Observation::Kind::kFactDeleted, fact);
    for (const bb::GroundAtom& fact : now_seen)
      if (!seen_.contains(fact)) observe(sim::Observation::Kind::kFactAdded, fact);
    seen_ = now_seen;
    for (sim::Observation& done : callbacks_) out.push_back(std::move(done));
    if (!callbacks_.empty()) running_.reset();
    callbacks_.clear();
    return out;
  }

 private:
  std::string name_of(bb::ObjectId object) const {
    return std::string(task_.domain.symbols.name(task_.problem.objects[object].name));
  }
  // What the camera's report means in the domain's terms: on(b, p) for
  // every block, clear(x) for every block or place nothing stands on.
  std::set<bb::GroundAtom> facts_from(const std::map<std::string, std::string>& below) const {
    std::set<bb::GroundAtom> facts;
    std::set<std::string> covered;
    for (const auto& [block, support] : below) {
      facts.insert({*on_, {object_ids_.at(block), object_ids_.at(support)}});
      covered.insert(support);
    }
    for (const auto& [name, id] : object_ids_)
      if (!covered.contains(name)) facts.insert({*clear_, {id}});
    return facts;
  }

  const bb::PlanningTask& task_;
  ToyArmDriver& driver_;
  std::map<std::string, bb::ObjectId> object_ids_;
  std::optional<bb::ActionId> move_;
  std::optional<bb::PredicateId> on_, clear_;
  std::set<bb::GroundAtom> seen_;
  std::vector<sim::Observation> callbacks_;
  std::optional<sim::ExecutionId> running_;
  sim::ExecutionId last_execution_ = 0;
};

// The driver's world as the problem's init describes it.
std::map<std::string, std::string> arm_world(const bb::PlanningTask& task) {
  std::map<std::string, std::string> below;
  const auto name = [&](bb::ObjectId o) {
    return std::string(task.domain.symbols.name(task.problem.objects[o].name));
  };
  for (const bb::GroundAtom& fact : task.problem.init)
    if (task.domain.symbols.name(task.domain.predicates[fact.predicate].name) == "on")
      below[name(fact.args[0])] = name(fact.args[1]);
  return below;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string root = IPEM_SOURCE_DIR;
  const std::string domain = argc == 3 ? argv[1] : root + "/examples/domains/blocks/domain.pddl";
  const std::string problem = argc == 3 ? argv[2] : root + "/examples/domains/blocks/sussman.pddl";
  if (argc != 1 && argc != 3) {
    std::cerr << "usage: ipem-example-toy-arm [DOMAIN PROBLEM]\n";
    return 2;
  }
  try {
    bb::PlanningTask task = ipem::pddl::read_files(domain, problem);
    ipem::blackboard::prepare_hierarchical_task(task);

    // The planner: the built-in knowledge sources and the default strategy,
    // linked statically (the `ipem` command loads the same as plugins).
    ks::Registry registry;
    ipem::plugins::register_builtin_plugins(registry);
    const std::uint32_t strategy_index = *registry.find_strategy("best-first");
    const std::shared_ptr<ks::Strategy> strategy = registry.create_strategy(strategy_index, {});
    // Each knowledge source gets the settings the strategy asks for.
    std::vector<ks::GuardedKnowledgeSource> sources = ks::make_guarded_knowledge_sources(
        registry, strategy->search_settings().knowledge_source_settings);
    const ks::StrategyEntry& entry = registry.strategies()[strategy_index];

    ToyArmDriver driver(arm_world(task));
    ToyArmEffector effector(task, driver);
    sch::ExecutiveOptions options;
    options.horizon = 600;  // seconds of arm time
    options.on_event = [](const sch::TraceEvent& event) {
      std::cout << event.time << "  " << sch::to_string(event.kind) << ": " << event.text << "\n";
    };
    sch::Executive executive(task, std::move(sources),
                             {strategy, entry.info.name, registry.plugin_of(entry).name}, effector,
                             options);
    const sch::ExecutionResult result = executive.run();
    std::cout << result.message << "\n";
    return result.outcome == sch::ExecutionOutcome::kGoalsAchieved ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "ipem-example-toy-arm: " << e.what() << "\n";
    return 2;
  }
}

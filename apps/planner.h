#pragma once
// What `ipem plan` (and later `ipem run`) assemble before the control loop
// starts: the plugins found on the search path, the chosen strategy with its
// options, the knowledge sources with theirs (the strategy's required
// settings first, the user's over them), the prepared task and its plan,
// and the scheduler, whose flawless plans are accepted only once they are
// extracted as ground plans and validated independently.

#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "blackboard/plan.h"
#include "blackboard/schema.h"
#include "knowledge_sources/guard.h"
#include "knowledge_sources/loader.h"
#include "knowledge_sources/registry.h"
#include "scheduler/scheduler.h"
#include "solution/solution_plan.h"

namespace ipem::apps {

inline constexpr const char* kDefaultStrategy = "best-first";

struct PlannerConfig {
  std::vector<std::filesystem::path> plugin_dirs;  // --plugins
  std::string strategy = kDefaultStrategy;         // --strategy
  std::vector<std::string> strategy_settings;      // --strategy-option key=value
  std::vector<std::string> source_settings;        // --ks-option source.key=value
  // --knowledge-sources a,b: the knowledge sources to run; empty: all found.
  std::vector<std::string> knowledge_sources;
  int threads = 2;
  knowledge_sources::OnPluginFailure on_plugin_failure = knowledge_sources::OnPluginFailure::kStop;
};

// A configuration that cannot be set up: an unknown strategy or knowledge
// source, a bad option, a plugin that was refused. Bad input (exit 2).
class SetupError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Which knowledge sources a run takes when the user names none: planning
// leaves out those of the execution classes (knowledge_sources::is_execution_class:
// without a world they have nothing to do, and executing must not start),
// an executive takes them all.
enum class Purpose : std::uint8_t { kPlanning, kExecution };

// What `plan` and `run` both assemble: the registry with the plugins loaded
// (it must outlive everything made from it), the strategy and the configured
// knowledge sources. Prepares `task` (prepare_hierarchical_task). Throws
// SetupError.
struct Assembly {
  std::unique_ptr<knowledge_sources::Registry> registry;
  scheduler::StrategyHandle strategy;
  std::vector<knowledge_sources::GuardedKnowledgeSource> sources;
};
Assembly assemble(blackboard::PlanningTask& task, const PlannerConfig& config, Purpose purpose);

class Planner {
 public:
  // Loads the plugins and configures everything; `task` must not be read
  // by anyone else while the planner lives (prepare_hierarchical_task
  // changes it). Throws SetupError.
  Planner(blackboard::PlanningTask& task, const PlannerConfig& config);
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  scheduler::Scheduler& scheduler() { return *scheduler_; }
  const scheduler::Scheduler& scheduler() const { return *scheduler_; }
  const blackboard::Plan& plan() const { return *plan_; }
  // The ground plan accepted by the scheduler, once it solved the task.
  const std::optional<solution::SolutionPlan>& solution() const { return solution_; }
  // Why the last flawless plan was refused (extraction or validation).
  const std::string& last_rejection() const { return last_rejection_; }
  const std::string& strategy_name() const { return assembly_.strategy.name; }

 private:
  blackboard::PlanningTask* task_;
  Assembly assembly_;
  std::unique_ptr<blackboard::Plan> plan_;
  std::unique_ptr<scheduler::Scheduler> scheduler_;
  std::optional<solution::SolutionPlan> solution_;
  std::string last_rejection_;
};

}  // namespace ipem::apps

#pragma once
// The partial plans the checks run on, generated from planning tasks by the
// built-in planner (the built-in knowledge sources and the best-first
// strategy, linked statically): the plans it reaches cycle after cycle up to
// the point where a step is ready to execute, then from there the world's
// doings, as the executive would post them: a fact taken away, the step
// executed, timed out and its effects observed, an extra step nobody needs,
// one that clobbers a range.
// Together they hold every built-in flaw class on the project's domains.
//
// Plans cannot be copied, so a sample is a recipe: the fixes and world
// changes that lead to it from the task's initial plan. Fixes are
// deterministic and the plan hands ids back on undo (the scheduler relies on
// the same), so replaying a recipe rebuilds exactly the same plan.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "blackboard/plan.h"
#include "knowledge_sources/guard.h"
#include "knowledge_sources/registry.h"
#include "knowledge_sources/strategy.h"

namespace ipem::conformance {

// Bad input: a task that cannot be read, a file that is not a plugin. The
// message names the file and the reason.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TaskFiles {
  std::filesystem::path domain;
  std::filesystem::path problem;
};

// The project's own example tasks (examples/domains of the source tree),
// those of them that exist.
std::vector<TaskFiles> project_tasks();

// One step of a recipe.
struct RecipeStep {
  enum class Kind : std::uint8_t { kFix, kAddFact, kRemoveFact, kSetState, kAddStep };
  Kind kind = Kind::kFix;
  std::uint32_t source = 0;  // kFix: registry index of the built-in knowledge source
  knowledge_sources::Flaw flaw;
  knowledge_sources::Fix fix;
  blackboard::GroundAtom atom;  // kAddFact, kRemoveFact
  blackboard::StepId step = 0;  // kSetState
  blackboard::StepState state = blackboard::StepState::kUnexecuted;
  blackboard::ActionId action = 0;  // kAddStep, its arguments bound to these nodes
  std::vector<blackboard::VarId> bind_to;
  std::size_t end_mark = 0;  // while recording: the plan's mark after it
};

struct Sample {
  std::size_t task = 0;  // index into SampleSet's tasks
  std::string label;     // "blocks/sussman.pddl, cycle 3", "..., world removed (clear a)"
  std::vector<RecipeStep> recipe;
  std::vector<std::string> classes;  // the built-in flaw classes its plan holds
};

struct GenerateOptions {
  std::size_t max_cycles = 150;  // planner cycles per task
  double seconds_per_task = 3;   // and its time
};

class SampleSet {
 public:
  // Reads, prepares and plans every task. Throws InputError for a task
  // that cannot be read.
  SampleSet(const std::vector<TaskFiles>& tasks, const GenerateOptions& options = {});
  SampleSet(const SampleSet&) = delete;
  SampleSet& operator=(const SampleSet&) = delete;
  ~SampleSet();

  const std::vector<Sample>& samples() const { return samples_; }
  const std::vector<std::string>& task_labels() const { return labels_; }
  // The tasks, read and prepared (prepare_hierarchical_task), in the order
  // of task_labels(); and the registry of the built-in plugins, linked
  // statically, that made the samples (the strategy checks plan with its
  // knowledge sources).
  std::size_t task_count() const { return tasks_.size(); }
  const blackboard::PlanningTask& task(std::size_t index) const { return *tasks_.at(index); }
  const knowledge_sources::Registry& builtin_registry() const { return *registry_; }
  // Its knowledge sources, guarded, in registry order (the trigger checks
  // apply their fixes as changes to a plan).
  const std::vector<knowledge_sources::GuardedKnowledgeSource>& builtin_sources() const {
    return sources_;
  }
  // Sample `index`'s plan, rebuilt from its recipe.
  blackboard::Plan build(std::size_t index) const;
  // A plan of about `steps` steps over sample `index`'s task, by a
  // deterministic recipe of its own (chains of unbound steps with what
  // ranges can be posted), for the detect budget.
  blackboard::Plan large_plan(std::size_t index, std::size_t steps) const;
  // The flaws of `plan` by the built-in knowledge sources, as agenda
  // entries with their fixes (for checking strategies); at most `limit`,
  // spread over the list.
  std::vector<knowledge_sources::FixedAgendaEntry> agenda(const blackboard::Plan& plan,
                                                          std::size_t limit) const;
  // "unsupported-precondition (12 plans)", ...; and the built-in classes
  // no sample holds.
  std::vector<std::string> covered_classes() const;
  std::vector<std::string> missing_classes() const;

 private:
  void generate(std::size_t task, const GenerateOptions& options);
  bool replay(blackboard::Plan& plan, const RecipeStep& step) const;
  void add_sample(std::size_t task, std::string label, std::vector<RecipeStep> recipe);
  // A step added to `plan` (the last plan of `base`) that clobbers one of
  // its ranges, as a sample; false when none can be made.
  bool add_clobbering_step(std::size_t task, const blackboard::Plan& plan,
                           const std::vector<RecipeStep>& base);
  std::vector<std::string> classes_of(const blackboard::Plan& plan) const;

  std::vector<std::unique_ptr<blackboard::PlanningTask>> tasks_;  // plans point into them
  std::vector<std::string> labels_;
  std::unique_ptr<knowledge_sources::Registry> registry_;
  std::vector<knowledge_sources::GuardedKnowledgeSource> sources_;  // registry order
  std::vector<Sample> samples_;
};

}  // namespace ipem::conformance

#include "conformance/samples.h"

#include <algorithm>
#include <chrono>
#include <map>
#include <set>
#include <utility>

#include "blackboard/ground_literal.h"
#include "blackboard/method_preconditions.h"
#include "conformance/conformance.h"  // set_project_domains_dir
#include "knowledge_sources/flaw_classes.h"
#include "pddl/reader.h"
#include "plugins/builtin/builtin_plugins.h"
#include "scheduler/scheduler.h"

namespace ipem::conformance {
namespace {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;
namespace sch = ipem::scheduler;
namespace fs = std::filesystem;

// Every fix the planner applies, as a recipe of the plan it is on. The
// scheduler only ever undoes to the mark of a decision, so the fixes still
// applied are those whose end mark the plan has not gone back below.
struct Recorder {
  std::vector<RecipeStep> steps;
  void trim(std::size_t mark) {
    while (!steps.empty() && steps.back().end_mark > mark) steps.pop_back();
  }
  void push(RecipeStep step, std::size_t begin, std::size_t end) {
    trim(begin);
    step.end_mark = end;
    steps.push_back(std::move(step));
  }
};

// A built-in knowledge source that tells the recorder of each fix it applied.
class RecordingSource final : public ks::KnowledgeSource {
 public:
  RecordingSource(std::shared_ptr<const ks::KnowledgeSource> inner, std::uint32_t index,
                  Recorder& recorder)
      : inner_(std::move(inner)), index_(index), recorder_(recorder) {}
  const ks::KnowledgeSourceInfo& info() const override { return inner_->info(); }
  void detect(const bb::Plan& plan, ks::StepRange steps,
              std::vector<ks::Flaw>& out) const override {
    inner_->detect(plan, steps, out);
  }
  std::vector<ks::Fix> fixes(const bb::Plan& plan, const ks::Flaw& flaw) const override {
    return inner_->fixes(plan, flaw);
  }
  bool apply(bb::Plan& plan, const ks::Flaw& flaw, const ks::Fix& fix) const override {
    const std::size_t begin = plan.mark();
    if (!inner_->apply(plan, flaw, fix)) return false;
    RecipeStep step;
    step.source = index_;
    step.flaw = flaw;
    step.fix = fix;
    recorder_.push(step, begin, plan.mark());
    return true;
  }
  std::string describe(const bb::Plan& plan, const ks::Flaw& flaw) const override {
    return inner_->describe(plan, flaw);
  }

 private:
  std::shared_ptr<const ks::KnowledgeSource> inner_;
  std::uint32_t index_;
  Recorder& recorder_;
};

std::string task_label(const TaskFiles& files) {
  return files.domain.parent_path().filename().string() + "/" + files.problem.filename().string();
}

// Set by an installed kit's users (conformance.h); a function's static, since
// they set it during static initialization.
fs::path& project_domains_dir() {
  static fs::path dir;
  return dir;
}

}  // namespace

void set_project_domains_dir(const fs::path& dir) { project_domains_dir() = dir; }

std::vector<TaskFiles> project_tasks() {
  const fs::path root = project_domains_dir().empty()
                            ? fs::path(IPEM_SOURCE_DIR) / "examples" / "domains"
                            : project_domains_dir();
  const std::vector<std::pair<std::string, std::string>> wanted = {
      {"blocks/domain.pddl", "blocks/sussman.pddl"},
      {"blocks/domain.pddl", "blocks/figure1.pddl"},
      {"figure1/domain.pddl", "figure1/problem.pddl"},
      {"dinner/domain.hddl", "dinner/sandy.hddl"},
      {"transport/domain.hddl", "transport/two-packages.hddl"},
  };
  std::vector<TaskFiles> tasks;
  std::error_code error;
  for (const auto& [domain, problem] : wanted)
    if (fs::exists(root / domain, error) && fs::exists(root / problem, error))
      tasks.push_back({root / domain, root / problem});
  return tasks;
}

SampleSet::SampleSet(const std::vector<TaskFiles>& tasks, const GenerateOptions& options)
    : registry_(std::make_unique<ks::Registry>()) {
  plugins::register_builtin_plugins(*registry_);
  // With their defaults, as the plugins under test are checked: the
  // classes a sample is said to hold are those these find.
  sources_ = ks::make_guarded_knowledge_sources(*registry_);

  for (const TaskFiles& files : tasks) {
    std::unique_ptr<bb::PlanningTask> task;
    try {
      task = std::make_unique<bb::PlanningTask>(pddl::read_files(files.domain, files.problem));
      blackboard::prepare_hierarchical_task(*task);
      // The plan's constructor refuses what it cannot represent.
      const bb::Plan probe(*task);
    } catch (const std::exception& e) {
      throw InputError(e.what());
    }
    tasks_.push_back(std::move(task));
    labels_.push_back(task_label(files));
    generate(tasks_.size() - 1, options);
  }
}

SampleSet::~SampleSet() = default;

bool SampleSet::replay(bb::Plan& plan, const RecipeStep& step) const {
  switch (step.kind) {
    case RecipeStep::Kind::kFix:
      return sources_[step.source].apply(plan, step.flaw, step.fix).status ==
             ks::ApplyStatus::kApplied;
    case RecipeStep::Kind::kAddFact:
      return plan.add_cwd_fact(step.atom).has_value();
    case RecipeStep::Kind::kRemoveFact:
      return plan.remove_cwd_fact(step.atom);
    case RecipeStep::Kind::kSetState:
      return plan.set_step_state(step.step, step.state);
    case RecipeStep::Kind::kAddStep:
      return plan.add_primitive_step(step.action, step.bind_to).has_value();
  }
  return false;
}

bb::Plan SampleSet::build(std::size_t index) const {
  const Sample& sample = samples_.at(index);
  bb::Plan plan(*tasks_[sample.task]);
  for (const RecipeStep& step : sample.recipe)
    if (!replay(plan, step))
      throw std::logic_error("conformance kit: sample '" + sample.label + "' does not rebuild");
  return plan;
}

std::vector<std::string> SampleSet::classes_of(const bb::Plan& plan) const {
  std::set<std::string> classes;
  for (const ks::GuardedKnowledgeSource& source : sources_) {
    std::vector<ks::Flaw> flaws;
    if (!source.detect(plan, {0, static_cast<bb::StepId>(plan.step_count())}, flaws) &&
        !flaws.empty())
      classes.insert(source.info().flaw_class);
  }
  return {classes.begin(), classes.end()};
}

void SampleSet::add_sample(std::size_t task, std::string label, std::vector<RecipeStep> recipe) {
  samples_.push_back(Sample{task, labels_[task] + ", " + std::move(label), std::move(recipe), {}});
  // Rebuilding now proves the recipe replays; a kit bug shows here, not in
  // a plugin's report.
  const bb::Plan plan = build(samples_.size() - 1);
  samples_.back().classes = classes_of(plan);
}

void SampleSet::generate(std::size_t task_index, const GenerateOptions& options) {
  const bb::PlanningTask& task = *tasks_[task_index];
  Recorder recorder;
  const std::shared_ptr<ks::Strategy> strategy = registry_->create_strategy(0);
  std::vector<ks::GuardedKnowledgeSource> recording;
  for (std::uint32_t i = 0; i < sources_.size(); ++i) {
    const ks::KnowledgeSourceEntry& entry = registry_->knowledge_sources()[i];
    std::shared_ptr<const ks::KnowledgeSource> inner = registry_->create_knowledge_source(i);
    recording.emplace_back(std::make_shared<RecordingSource>(std::move(inner), i, recorder),
                           registry_->plugin_of(entry).name, i);
  }
  bb::Plan plan(task);
  sch::SchedulerOptions scheduler_options;
  scheduler_options.threads = 1;
  scheduler_options.pause_at_commitments = true;
  scheduler_options.wait_when_only_held = true;
  const ks::StrategyEntry& strategy_entry =
      registry_->strategies()[*registry_->find_strategy("best-first")];
  sch::Scheduler scheduler(
      plan, std::move(recording),
      {strategy, strategy_entry.info.name, registry_->plugin_of(strategy_entry).name},
      scheduler_options);
  strategy->begin_run(std::chrono::steady_clock::now() +
                      std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                          std::chrono::duration<double>(options.seconds_per_task)));

  const auto snapshot = [&](std::string label) {
    recorder.trim(plan.mark());
    add_sample(task_index, std::move(label), recorder.steps);
  };
  // Cycles after which a plan is kept: early ones often, later ones rarely.
  const std::set<std::size_t> kept = {1, 2, 4, 8, 16, 32, 64, 128};
  const auto started = std::chrono::steady_clock::now();
  snapshot("initial plan");
  bool ready = false;
  for (std::size_t cycle = 1; cycle <= options.max_cycles; ++cycle) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() >
        options.seconds_per_task)
      break;
    sch::RunStatus status = scheduler.step();
    if (status == sch::RunStatus::kCommitment) {
      if (scheduler.pending_commitment()->record.flaw_class ==
          knowledge_sources::kUnexecutedAction) {
        ready = true;
        break;
      }
      status = scheduler.commit();  // an excision the world caused
    }
    if (status != sch::RunStatus::kRunning) break;
    if (kept.contains(cycle)) snapshot("cycle " + std::to_string(cycle));
  }
  recorder.trim(plan.mark());
  snapshot(ready ? "a step ready to execute" : "last plan reached");
  const std::vector<RecipeStep> base = recorder.steps;

  // The world takes away a fact a range from BEGIN relies on.
  for (bb::RangeId r = 0; r < plan.range_count(); ++r) {
    if (!plan.range_alive(r) || plan.closed_world(r) || plan.range(r).producer != bb::kBeginStep)
      continue;
    RecipeStep removal;
    removal.kind = RecipeStep::Kind::kRemoveFact;
    removal.atom = plan.cwd_fact(plan.range(r).effect);
    std::vector<RecipeStep> recipe = base;
    recipe.push_back(removal);
    add_sample(task_index, "world removed a fact", std::move(recipe));
    break;
  }
  // A step nobody needs (the first action that can be added).
  for (bb::ActionId action = 0; action < task.domain.actions.size(); ++action) {
    if (task.domain.symbols.name(task.domain.actions[action].name).starts_with("__")) continue;
    const std::size_t mark = plan.mark();
    const bool added = plan.add_primitive_step(action).has_value();
    plan.undo_to(mark);
    if (!added) continue;
    RecipeStep extra;
    extra.kind = RecipeStep::Kind::kAddStep;
    extra.action = action;
    std::vector<RecipeStep> recipe = base;
    recipe.push_back(extra);
    add_sample(task_index, "an extra step", std::move(recipe));
    break;
  }
  add_clobbering_step(task_index, plan, base);
  if (!ready) return;

  // The ready step executes, times out, and the world shows its effects.
  const sch::PendingCommitment pending = *scheduler.pending_commitment();
  std::vector<RecipeStep> recipe = base;
  RecipeStep execution;
  execution.source = scheduler.source(pending.source).source_index();
  execution.flaw = pending.flaw;
  execution.fix = pending.fix;
  recipe.push_back(execution);
  add_sample(task_index, "executing " + pending.record.flaw, recipe);
  const bb::StepId step = pending.flaw.key[0];
  RecipeStep timeout;
  timeout.kind = RecipeStep::Kind::kSetState;
  timeout.step = step;
  timeout.state = bb::StepState::kTimedOut;
  recipe.push_back(timeout);
  add_sample(task_index, "timed out", recipe);
  const bb::Plan timed_out = build(samples_.size() - 1);
  std::vector<RecipeStep> observed = recipe;
  if (timed_out.alive(step)) {
    for (const bb::PlanLiteral& effect : timed_out.effects(step)) {
      const std::optional<bb::GroundAtom> atom = bb::ground_literal(timed_out, effect);
      if (!atom || effect.positive == timed_out.in_cwd(*atom)) continue;
      RecipeStep change;
      change.kind = effect.positive ? RecipeStep::Kind::kAddFact : RecipeStep::Kind::kRemoveFact;
      change.atom = *atom;
      observed.push_back(change);
    }
  }
  if (observed.size() > recipe.size())
    add_sample(task_index, "its effects observed", std::move(observed));
}

bb::Plan SampleSet::large_plan(std::size_t index, std::size_t steps) const {
  const bb::PlanningTask& task = *tasks_[samples_.at(index).task];
  bb::Plan plan(task);
  std::vector<bb::ActionId> actions;
  for (bb::ActionId a = 0; a < task.domain.actions.size(); ++a)
    if (!task.domain.symbols.name(task.domain.actions[a].name).starts_with("__"))
      actions.push_back(a);
  if (actions.empty()) return plan;
  // Chains of ten unbound steps, each step's first precondition supported
  // by the previous step of its chain where an effect matches: orders,
  // ranges, threats and open preconditions in plenty, deterministically.
  constexpr std::size_t kChain = 10;
  std::optional<bb::StepId> previous;
  for (std::size_t i = 0, failures = 0; plan.live_steps().size() < steps && failures < 64; ++i) {
    const std::optional<bb::StepId> step = plan.add_primitive_step(actions[i % actions.size()]);
    if (!step) {
      ++failures;
      continue;
    }
    if (previous && i % kChain != 0 && plan.add_order(*previous, *step) &&
        !plan.preconditions(*step).empty()) {
      const bb::PlanLiteral wanted = plan.preconditions(*step)[0];
      const std::span<const bb::PlanLiteral> effects = plan.effects(*previous);
      for (std::uint32_t e = 0; e < effects.size(); ++e)
        if (effects[e].predicate == wanted.predicate && effects[e].positive == wanted.positive &&
            plan.add_range(*previous, e, *step, 0))
          break;
    }
    previous = step;
  }
  return plan;
}

bool SampleSet::add_clobbering_step(std::size_t task_index, const bb::Plan& plan,
                                    const std::vector<RecipeStep>& base) {
  const bb::Domain& domain = plan.domain();
  for (bb::RangeId r = 0; r < plan.range_count(); ++r) {
    if (!plan.range_alive(r) || plan.closed_world(r)) continue;
    const bb::PlanLiteral protected_literal = plan.consumed_literal(r);
    if (!protected_literal.positive) continue;
    for (bb::ActionId action = 0; action < domain.actions.size(); ++action) {
      const bb::ActionSchema& schema = domain.actions[action];
      if (domain.symbols.name(schema.name).starts_with("__")) continue;
      for (const bb::Literal& effect : schema.effects) {
        if (effect.positive || effect.atom.predicate != protected_literal.predicate) continue;
        // The deleting effect's parameters bound to the protected literal's
        // arguments, so that it necessarily codesignates with it.
        std::vector<bb::VarId> bind(schema.parameters.size(), bb::kFreshVariable);
        bool bindable = effect.atom.args.size() == protected_literal.args.size();
        for (std::size_t k = 0; bindable && k < effect.atom.args.size(); ++k) {
          const bb::Term& term = effect.atom.args[k];
          const bb::VarId node = protected_literal.args[k];
          bindable = term.is_parameter() &&
                     (bind[term.index] == bb::kFreshVariable || bind[term.index] == node);
          if (bindable) bind[term.index] = node;
        }
        if (!bindable) continue;
        RecipeStep clobber;
        clobber.kind = RecipeStep::Kind::kAddStep;
        clobber.action = action;
        clobber.bind_to = bind;
        std::vector<RecipeStep> recipe = base;
        recipe.push_back(clobber);
        samples_.push_back(Sample{task_index, "", std::move(recipe), {}});
        bool made = false;
        {
          bb::Plan probe(*tasks_[task_index]);
          made = std::all_of(samples_.back().recipe.begin(), samples_.back().recipe.end(),
                             [&](const RecipeStep& step) { return replay(probe, step); });
          if (made) {
            const std::vector<std::string> classes = classes_of(probe);
            made = std::find(classes.begin(), classes.end(),
                             std::string(knowledge_sources::kUnresolvedConflict)) != classes.end();
          }
        }
        std::vector<RecipeStep> kept = std::move(samples_.back().recipe);
        samples_.pop_back();
        if (!made) continue;
        add_sample(task_index, "a step clobbering a range", std::move(kept));
        return true;
      }
    }
  }
  return false;
}

std::vector<ks::FixedAgendaEntry> SampleSet::agenda(const bb::Plan& plan, std::size_t limit) const {
  std::vector<std::pair<std::size_t, ks::Flaw>> all;
  for (std::size_t i = 0; i < sources_.size(); ++i) {
    std::vector<ks::Flaw> flaws;
    if (sources_[i].detect(plan, {0, static_cast<bb::StepId>(plan.step_count())}, flaws)) continue;
    for (const ks::Flaw& flaw : flaws) all.emplace_back(i, flaw);
  }
  std::vector<ks::FixedAgendaEntry> entries;
  const std::size_t n = std::min(limit, all.size());
  for (std::size_t k = 0; k < n; ++k) {
    const auto& [source, flaw] = all[k * all.size() / n];
    entries.emplace_back(flaw, sources_[source].info().flaw_class,
                         sources_[source].fixes(plan, flaw).fixes);
  }
  return entries;
}

std::vector<std::string> SampleSet::covered_classes() const {
  std::map<std::string, std::size_t> counts;
  for (const Sample& sample : samples_)
    for (const std::string& c : sample.classes) ++counts[c];
  std::vector<std::string> out;
  for (const auto& [name, count] : counts)
    out.push_back(name + " (" + std::to_string(count) + (count == 1 ? " plan)" : " plans)"));
  return out;
}

std::vector<std::string> SampleSet::missing_classes() const {
  std::vector<std::string> out;
  for (std::string_view c : knowledge_sources::kPaperClassOrder) {
    const bool seen = std::any_of(samples_.begin(), samples_.end(), [&](const Sample& s) {
      return std::find(s.classes.begin(), s.classes.end(), c) != s.classes.end();
    });
    if (!seen) out.emplace_back(c);
  }
  return out;
}

}  // namespace ipem::conformance

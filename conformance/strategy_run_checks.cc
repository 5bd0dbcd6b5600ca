// The strategy checks that plan (checks.h): plans-tasks and
// run-deterministic. The strategy plans each of the kit's tasks as `ipem
// plan` would, with the built-in knowledge sources of the planning classes;
// its plans must validate, a "no plan" must not be contradicted by the
// reference strategy, and the decisions must be the same run after run and
// for every thread count.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <exception>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "blackboard/well_formed.h"
#include "conformance/checks.h"
#include "knowledge_sources/flaw_classes.h"
#include "scheduler/scheduler.h"
#include "solution/extract.h"
#include "solution/validator.h"

namespace ipem::conformance {
namespace {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;
namespace sch = ipem::scheduler;

// One planning run of the strategy on a task, as `ipem plan` makes it: the
// built-in knowledge sources of the planning classes, linked statically,
// with the strategy's knowledge_source_settings; flawless plans accepted
// once extracted and validated.
struct Run {
  int threads = 1;
  sch::RunStatus status = sch::RunStatus::kRunning;
  std::string message;                 // the scheduler's status message
  std::optional<std::string> failure;  // why the run could not be made or failed
  std::vector<std::string> problems;   // what is wrong with the plan it reported solved
  std::uint64_t cycles = 0;
  std::uint64_t refused = 0;  // flawless plans the validator refused
  std::size_t plan_length = 0;
  std::vector<std::string> decisions;  // one line per fix applied
  std::string dump;                    // the final plan
  std::chrono::duration<double> took{0};
  std::vector<std::string> ignored;  // settings for sources that are not built in
};

Run plan_task(const ks::Registry& registry, std::uint32_t index, const SampleSet& samples,
              std::size_t task_index, int threads, const sch::Budget& budget) {
  Run run;
  run.threads = threads;
  const ks::StrategyEntry& entry = registry.strategies()[index];
  const bb::PlanningTask& task = samples.task(task_index);
  std::shared_ptr<const ks::Strategy> strategy;
  ks::SearchSettings settings;
  try {
    strategy = registry.create_strategy(index);
    settings = strategy->search_settings();
  } catch (const std::exception& e) {
    run.failure = std::string("the strategy cannot be made: ") + e.what();
    return run;
  } catch (...) {
    run.failure = "search_settings threw an exception not derived from std::exception";
    return run;
  }
  const ks::Registry& builtin = samples.builtin_registry();
  for (const std::string& setting : settings.knowledge_source_settings)
    if (!builtin.find_knowledge_source(setting.substr(0, setting.find('.'))))
      run.ignored.push_back(setting);
  std::vector<ks::GuardedKnowledgeSource> sources;
  try {
    for (ks::GuardedKnowledgeSource& source :
         ks::make_guarded_knowledge_sources(builtin, settings.knowledge_source_settings))
      if (!knowledge_sources::is_execution_class(source.info().flaw_class))
        sources.push_back(std::move(source));
  } catch (const std::exception& e) {
    run.failure =
        std::string("its knowledge_source_settings cannot be applied to the built-in sources: ") +
        e.what();
    return run;
  }
  const std::vector<ks::GuardedKnowledgeSource> checking = sources;
  bb::Plan plan(task);
  sch::SchedulerOptions options;
  options.threads = threads;
  options.accept_solution = [&](const bb::Plan& flawless, std::string& reason) {
    try {
      const solution::Verdict verdict =
          solution::validate(task, solution::extract_solution(flawless));
      if (!verdict.valid) reason = verdict.str();
      return verdict.valid;
    } catch (const std::exception& e) {
      reason = e.what();
      return false;
    }
  };
  options.on_decision = [&](const sch::DecisionRecord& record) {
    run.decisions.push_back("cycle " + std::to_string(record.cycle) + ": " +
                            record.knowledge_source + " on '" + record.flaw + "' by " +
                            record.fix_kind);
  };
  const auto started = std::chrono::steady_clock::now();
  try {
    sch::Scheduler scheduler(plan, std::move(sources),
                             {strategy, entry.info.name, registry.plugin_of(entry).name},
                             std::move(options));
    run.status = scheduler.run(budget);
    run.took = std::chrono::steady_clock::now() - started;
    run.message = scheduler.status_message();
    run.cycles = scheduler.statistics().cycles;
    run.refused = scheduler.statistics().rejected_solutions;
    run.dump = scheduler.plan().dump();
  } catch (const std::exception& e) {
    run.failure = std::string("the run threw: ") + e.what();
    return run;
  } catch (...) {
    run.failure = "the run threw an exception not derived from std::exception";
    return run;
  }
  if (run.status == sch::RunStatus::kStopped) {
    run.failure = "the run stopped: " + run.message;
  } else if (run.status == sch::RunStatus::kCommitment || run.status == sch::RunStatus::kWaiting) {
    run.failure = "the run ended in '" + std::string(sch::to_string(run.status)) +
                  "', which planning alone never asks for";
  } else if (run.status == sch::RunStatus::kSolved) {
    // The scheduler's word is not taken: the plan is checked again here.
    for (const std::string& defect : bb::check_well_formed(plan))
      run.problems.push_back("the plan is ill-formed: " + defect);
    for (const ks::GuardedKnowledgeSource& source : checking) {
      std::vector<ks::Flaw> flaws;
      if (!source.detect(plan, {0, static_cast<bb::StepId>(plan.step_count())}, flaws) &&
          !flaws.empty())
        run.problems.push_back("the plan still has " + std::to_string(flaws.size()) + " " +
                               source.info().flaw_class + " flaws");
    }
    try {
      const solution::SolutionPlan extracted = solution::extract_solution(plan);
      run.plan_length = extracted.steps.size();
      const solution::Verdict verdict = solution::validate(task, extracted);
      if (!verdict.valid) run.problems.push_back("the validator says: " + verdict.str());
    } catch (const std::exception& e) {
      run.problems.push_back(std::string("no ground plan can be extracted: ") + e.what());
    }
  }
  return run;
}

std::string ms(std::chrono::duration<double> d) {
  return std::to_string(static_cast<long long>(d.count() * 1000)) + " ms";
}

// The first difference between two runs, or nullopt when they decided the
// same. Runs cut by the time limit are compared over the decisions both made.
std::optional<std::string> difference(const Run& a, const Run& b) {
  const bool cut = a.status == sch::RunStatus::kTimeLimit || b.status == sch::RunStatus::kTimeLimit;
  const std::size_t n = std::min(a.decisions.size(), b.decisions.size());
  for (std::size_t i = 0; i < n; ++i)
    if (a.decisions[i] != b.decisions[i])
      return "decision " + std::to_string(i + 1) + " was \"" + a.decisions[i] + "\", then \"" +
             b.decisions[i] + "\"";
  if (cut) return std::nullopt;
  if (a.decisions.size() != b.decisions.size())
    return std::to_string(a.decisions.size()) + " and " + std::to_string(b.decisions.size()) +
           " decisions";
  if (a.cycles != b.cycles)
    return std::to_string(a.cycles) + " and " + std::to_string(b.cycles) + " cycles";
  if (a.status != b.status)
    return "the outcomes '" + std::string(sch::to_string(a.status)) + "' and '" +
           std::string(sch::to_string(b.status)) + "'";
  if (a.dump != b.dump) return std::string("the same decisions but different final plans");
  return std::nullopt;
}

// The built-in strategy a "no plan" answer is checked against.
constexpr const char* kReferenceStrategy = "best-first";

}  // namespace

void check_strategy_runs(const ks::Registry& registry, std::uint32_t index,
                         const SampleSet& samples, const CheckOptions& options,
                         ComponentReport& report) {
  CheckBuilder plans("plans-tasks");
  CheckBuilder same("run-deterministic");
  const sch::Budget budget{options.run_time, options.run_cycles, std::nullopt};
  const std::vector<int> counts = options.threads.empty() ? std::vector<int>{1} : options.threads;
  std::string outcomes;
  std::size_t solved = 0;
  std::set<std::string> ignored;
  std::size_t cut = 0;
  std::size_t compared = 0;
  for (std::size_t t = 0; t < samples.task_count(); ++t) {
    const std::string on = "on '" + samples.task_labels()[t] + "': ";
    const Run first = plan_task(registry, index, samples, t, counts.front(), budget);
    ignored.insert(first.ignored.begin(), first.ignored.end());
    std::string outcome = samples.task_labels()[t] + " ";
    if (first.failure) {
      plans.fail(on + *first.failure);
      outcomes += (outcomes.empty() ? "" : ", ") + outcome + "failed";
      continue;  // the other runs would fail the same way
    }
    for (const std::string& problem : first.problems)
      plans.fail(on + "the run reported a solution after " + std::to_string(first.cycles) +
                 " cycles, but " + problem);
    if (options.check_run_time &&
        first.took > 2 * options.run_time + std::chrono::milliseconds(250))
      plans.fail(on + "the run took " + ms(first.took) + ", over its budget of " +
                 ms(options.run_time) + ": a call ignores the deadline begin_run gives");
    // "No plan" is a claim about the problem, not about the strategy's
    // patience: when the reference strategy solves the task within the same
    // budget, the strategy's search lost plans (an estimate that drops plans
    // leading to solutions as dead ends, say).
    if (first.status == sch::RunStatus::kNoSolution)
      if (const auto reference = samples.builtin_registry().find_strategy(kReferenceStrategy)) {
        const Run ref =
            plan_task(samples.builtin_registry(), *reference, samples, t, counts.front(), budget);
        if (!ref.failure && ref.status == sch::RunStatus::kSolved)
          plans.fail(on + "the run ends with '" + first.message + "' after " +
                     std::to_string(first.cycles) + " cycles, but " + kReferenceStrategy +
                     " solves it in " + std::to_string(ref.cycles) +
                     " cycles: its search drops plans that lead to solutions "
                     "(docs/strategies.md, \"The rules a ranking must keep\")");
      }
    if (first.status == sch::RunStatus::kSolved) {
      ++solved;
      outcome += "solved (" + std::to_string(first.plan_length) + " steps, ";
    } else {
      outcome += std::string(sch::to_string(first.status)) + " (";
    }
    outcome += std::to_string(first.cycles) + (first.cycles == 1 ? " cycle" : " cycles") +
               (first.refused ? ", " + std::to_string(first.refused) +
                                    " flawless plans refused by the validator"
                              : "") +
               ")";
    outcomes += (outcomes.empty() ? "" : ", ") + outcome;

    // Again with the first count (its own budget of cycles, so that a run
    // the clock cut short is repeated as far as it got), then each other.
    sch::Budget again = budget;
    if (first.status == sch::RunStatus::kTimeLimit) again.cycles = first.cycles;
    cut += first.status == sch::RunStatus::kTimeLimit ? 1 : 0;
    ++compared;
    std::vector<int> later = {counts.front()};
    later.insert(later.end(), counts.begin() + 1, counts.end());
    for (std::size_t k = 0; k < later.size(); ++k) {
      const Run other = plan_task(registry, index, samples, t, later[k], again);
      const std::string which = k == 0 ? "a second run with " + std::to_string(later[k]) +
                                             " thread" + (later[k] == 1 ? "" : "s")
                                       : "the run with " + std::to_string(later[k]) + " threads";
      if (other.failure) {
        same.fail(on + which + " failed where the first did not: " + *other.failure);
      } else if (const std::optional<std::string> diff = difference(first, other)) {
        same.fail(on + which + " decided otherwise than the first (" +
                  std::to_string(counts.front()) + " thread" + (counts.front() == 1 ? "" : "s") +
                  "): " + *diff);
      }
    }
  }
  std::string ignored_text;
  for (const std::string& setting : ignored)
    ignored_text += (ignored_text.empty() ? "" : ", ") + setting;
  plans.set_detail(
      "solved " + std::to_string(solved) + " of " + std::to_string(samples.task_count()) +
      (samples.task_count() == 1 ? " task" : " tasks") + " within " +
      std::to_string(options.run_cycles) + " cycles or " + ms(options.run_time) +
      " each: " + outcomes +
      (ignored_text.empty() ? ""
                            : "; settings for sources not built in, ignored: " + ignored_text) +
      (options.check_run_time ? "" : "; run time not checked (sanitizer build)"));
  std::string thread_text;
  for (int c : counts) thread_text += ", " + std::to_string(c);
  if (compared == 0) {
    same.set_detail("nothing to compare: no run could be made (plans-tasks says why)");
  } else {
    same.set_detail(std::to_string(counts.size() + 1) + " runs on each of " +
                    std::to_string(compared) + (compared == 1 ? " task" : " tasks") + " (threads " +
                    std::to_string(counts.front()) + thread_text +
                    "): same decisions, cycles, outcome and final plan" +
                    (compared < samples.task_count() ? "; tasks whose run failed skipped" : "") +
                    (cut ? "; " + std::to_string(cut) +
                               " cut by the time limit, compared over the decisions both made"
                         : ""));
  }
  report.checks.push_back(plans.take());
  report.checks.push_back(same.take());
}

}  // namespace ipem::conformance

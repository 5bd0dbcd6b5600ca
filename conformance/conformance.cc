#include "conformance/conformance.h"

#include <algorithm>
#include <system_error>
#include <variant>

#include "knowledge_sources/loader.h"
#include "knowledge_sources/registry.h"

namespace ipem::conformance {

namespace ks = ipem::knowledge_sources;
namespace fs = std::filesystem;

bool sanitized_build() {
#if defined(IPEM_CONFORMANCE_SANITIZED)
  return true;
#else
  return false;
#endif
}

Kit::Kit(const Options& options) {
  std::vector<TaskFiles> tasks = options.project_tasks ? project_tasks() : std::vector<TaskFiles>{};
  for (const TaskFiles& task : options.tasks) {
    std::error_code error;
    for (const fs::path& file : {task.domain, task.problem})
      if (!fs::is_regular_file(file, error)) throw InputError(file.string() + ": no such file");
    tasks.push_back(task);
  }
  if (tasks.empty()) throw InputError("no task to generate sample plans from");
  samples_ = std::make_unique<SampleSet>(tasks, options.generate);
  check_options_.threads = options.threads;
  check_options_.max_flaws_per_sample = options.max_flaws_per_sample;
  check_options_.large_plan_steps = options.large_plan_steps;
  check_options_.max_flaws_per_variant = options.max_flaws_per_variant;
  check_options_.max_changes_per_sample = options.max_changes_per_sample;
  check_options_.max_changes_per_variant =
      std::min(options.max_changes_per_sample, check_options_.max_changes_per_variant);
  check_options_.run_cycles = options.run_cycles;
  if (options.run_time) {
    check_options_.run_time = *options.run_time;
  } else if (sanitized_build()) {
    check_options_.run_time = 10 * std::chrono::duration<double>(kDefaultRunTime);
    check_options_.check_run_time = false;
  } else {
    check_options_.run_time = kDefaultRunTime;
  }
  if (options.detect_budget) {
    check_options_.detect_budget = options.detect_budget;
  } else if (sanitized_build()) {
    check_options_.budget_skipped =
        "sanitizer build (IPEM_SANITIZE): timings there say nothing about the plugin";
  } else {
    check_options_.detect_budget = kDefaultDetectBudget;
  }
}

Kit::~Kit() = default;

Report Kit::check(const fs::path& plugin_file) const {
  std::error_code error;
  if (!fs::exists(plugin_file, error)) throw InputError(plugin_file.string() + ": no such file");
  if (fs::is_directory(plugin_file, error))
    throw InputError(plugin_file.string() + ": is a folder, not a plugin file");
  ks::Registry registry;
  ks::PluginLoader loader(registry);
  const ks::LoadResult result = loader.load_file(plugin_file);
  if (const auto* failure = std::get_if<ks::LoadError>(&result))
    throw InputError(failure->message());
  const auto& loaded = std::get<ks::LoadedPlugin>(result);

  Report report;
  report.file = plugin_file.string();
  report.plugin = loaded.name;
  report.version = loaded.version;
  report.tasks = samples_->task_labels();
  report.sample_count = samples_->samples().size();
  report.covered_classes = samples_->covered_classes();
  report.missing_classes = samples_->missing_classes();
  if (check_options_.detect_budget) {
    report.budget =
        std::to_string(static_cast<long long>(check_options_.detect_budget->count() * 1000)) +
        " ms per detect call on a plan of " + std::to_string(check_options_.large_plan_steps) +
        " steps";
  } else {
    report.budget = "skipped: " + check_options_.budget_skipped;
  }
  for (std::uint32_t i = 0; i < registry.knowledge_sources().size(); ++i)
    report.components.push_back(check_knowledge_source(registry, i, *samples_, check_options_));
  for (std::uint32_t i = 0; i < registry.strategies().size(); ++i)
    report.components.push_back(check_strategy(registry, i, *samples_, check_options_));
  return report;
}

Report run_checks(const fs::path& plugin_file, const Options& options) {
  return Kit(options).check(plugin_file);
}

}  // namespace ipem::conformance

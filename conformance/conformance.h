#pragma once
// The conformance kit (docs/conformance.md): the standard checks every
// knowledge source and strategy plugin must pass, run on partial plans the
// kit generates from the project's domains and the user's. Used by `ipem
// conformance` and, through conformance/gtest.h, by a plugin's own tests.
//
//   ipem::conformance::Kit kit;               // generates the sample plans once
//   Report report = kit.check("my_plugin.so");
//   report.print(std::cout);                  // report.passed()

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "conformance/checks.h"
#include "conformance/report.h"
#include "conformance/samples.h"

namespace ipem::conformance {

struct Options {
  // The user's tasks, sampled besides the project's (or instead, below).
  std::vector<TaskFiles> tasks;
  bool project_tasks = true;
  std::vector<int> threads = {1, 2};
  // The detect budget on a plan of large_plan_steps steps. Unset: the
  // default (kDefaultDetectBudget), which sanitizer builds skip, since their
  // timings say nothing about the plugin.
  std::optional<std::chrono::duration<double>> detect_budget;
  std::size_t large_plan_steps = 1000;
  std::size_t max_flaws_per_sample = 32;
  // Knowledge sources are also checked with each other legal setting of
  // each option (one at a time), on up to this many flaws per sample plan.
  std::size_t max_flaws_per_variant = 4;
  // The trigger checks make up to this many changes to each sample plan
  // (fewer with the other option settings).
  std::size_t max_changes_per_sample = 48;
  // Each strategy plans every task (plans-tasks, run-deterministic), each
  // run ending after run_cycles cycles or run_time, whichever comes first.
  // Unset run_time: kDefaultRunTime, ten times that in sanitizer builds,
  // which do not fail a run for overrunning it.
  std::uint64_t run_cycles = 1000;
  std::optional<std::chrono::duration<double>> run_time;
  GenerateOptions generate;
};

inline constexpr std::chrono::milliseconds kDefaultDetectBudget{1000};
inline constexpr std::chrono::milliseconds kDefaultRunTime{1000};

// True in builds with IPEM_SANITIZE.
bool sanitized_build();

// Where project_tasks() finds the project's tasks (the folder that holds
// blocks/, figure1/, ...); unset, examples/domains of the source tree the
// kit was built from. Call it before making a Kit.
void set_project_domains_dir(const std::filesystem::path& dir);

// An installed kit reads them from share/ipem/examples/domains of its
// prefix, which it cannot know: it was compiled before `cmake --install
// --prefix P` put it in some P, perhaps not the one configured.
// ipemConfig.cmake knows (it is in P) and compiles every target linking
// ipem::conformance with IPEM_CONFORMANCE_DOMAINS_DIR, which this hands to
// the library during static initialization: before main, and before any
// later global of the including file. A variable of internal linkage, not
// an inline function or a default member of Options: those would be one
// entity defined one way in the library (built without the macro) and
// another in its users.
#ifdef IPEM_CONFORMANCE_DOMAINS_DIR
namespace detail {
[[maybe_unused]] static const bool installed_domains_dir =
    (set_project_domains_dir(IPEM_CONFORMANCE_DOMAINS_DIR), true);
}  // namespace detail
#endif

class Kit {
 public:
  // Generates the sample plans. Throws InputError for a task that cannot
  // be read, or when there is no task at all.
  explicit Kit(const Options& options = {});
  ~Kit();

  // Loads `plugin_file` into a registry of its own and checks each of its
  // knowledge sources and strategies. Throws InputError when the file is
  // missing or is not a plugin (the message names the file and the reason).
  Report check(const std::filesystem::path& plugin_file) const;

  const SampleSet& samples() const { return *samples_; }

 private:
  std::unique_ptr<SampleSet> samples_;
  CheckOptions check_options_;
};

// Kit(options).check(plugin_file).
Report run_checks(const std::filesystem::path& plugin_file, const Options& options = {});

}  // namespace ipem::conformance

#pragma once
// The standard checks of one knowledge source or strategy of a loaded
// plugin, run on the kit's sample plans (samples.h). Each check is a pure
// function of the component and the samples, so the same plugin always
// gets the same report (timings aside).

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "conformance/report.h"
#include "conformance/samples.h"
#include "knowledge_sources/registry.h"

namespace ipem::conformance {

struct CheckOptions {
  // Thread counts the detect-threads check runs FlawDetector with; all must
  // give the same flaws.
  std::vector<int> threads = {1, 2};
  // Flaws per sample plan whose fixes are applied and undone (spread over
  // the list); every fix of such a flaw is tried, up to max_fixes_per_flaw.
  std::size_t max_flaws_per_sample = 32;
  std::size_t max_fixes_per_flaw = 16;
  // The detect budget on a plan of large_plan_steps steps; nullopt skips it.
  std::optional<std::chrono::duration<double>> detect_budget;
  std::size_t large_plan_steps = 1000;
  // Why the budget is skipped, when it is (e.g. a sanitizer build).
  std::string budget_skipped;
};

// Checks metadata, detect, fixes, apply and undo of knowledge source
// `index` of `registry`.
ComponentReport check_knowledge_source(const knowledge_sources::Registry& registry,
                                       std::uint32_t index, const SampleSet& samples,
                                       const CheckOptions& options);

// Checks metadata, prefer (a deterministic strict weak ordering), and that
// every call accepts every flaw class, unknown ones included.
ComponentReport check_strategy(const knowledge_sources::Registry& registry, std::uint32_t index,
                               const SampleSet& samples, const CheckOptions& options);

// The flaw class the strategy checks fabricate tasks of: no plugin has it.
inline constexpr const char* kUnknownFlawClass = "conformance-unknown-class";

}  // namespace ipem::conformance

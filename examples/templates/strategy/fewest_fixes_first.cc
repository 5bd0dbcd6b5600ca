#include "fewest_fixes_first.h"

#include <cstddef>
#include <memory>
#include <string_view>

namespace fewest_fixes_first {
namespace {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;

class FewestFixesFirst final : public ks::Strategy {
 public:
  explicit FewestFixesFirst(const ks::OptionValues& options)
      : initial_bound_(static_cast<std::size_t>(options.get_int("initial-step-bound"))),
        increment_(static_cast<std::size_t>(options.get_int("step-bound-increment"))) {}

  ks::SearchSettings search_settings() const override {
    return {ks::SearchRegime::kDepthFirst, initial_bound_, increment_, {}};
  }

  // A strict weak ordering, and total: equal fix counts and classes fall
  // back on Flaw's own order (source, then key), so two distinct tasks are
  // never equivalent. Class names are compared as text, so a class this
  // strategy has never heard of ranks like any other.
  bool prefer(const bb::Plan& /*plan*/, const ks::AgendaEntry& a,
              const ks::AgendaEntry& b) const override {
    const std::size_t a_fixes = a.fix_count(), b_fixes = b.fix_count();
    if (a_fixes != b_fixes) return a_fixes < b_fixes;
    const std::string_view a_class = a.flaw_class(), b_class = b.flaw_class();
    if (a_class != b_class) return a_class < b_class;
    return a.flaw() < b.flaw();
  }

 private:
  std::size_t initial_bound_;
  std::size_t increment_;
};

}  // namespace

ks::StrategyInfo fewest_fixes_first_info() {
  return ks::StrategyInfo{
      "fewest-fixes-first",
      "1.0",
      "Works on the task with the fewest fixes first, then by flaw class name, then by flaw; "
      "fixes cheapest first; depth-first search with chronological backtracking and "
      "iterative deepening on the plan's size. A template strategy "
      "(examples/templates/strategy).",
      {ks::int_option("initial-step-bound", 4,
                      "Steps (besides BEGIN and END) the first iteration may have; 0 searches "
                      "without a bound, which may not terminate.",
                      0, 1'000'000),
       ks::int_option("step-bound-increment", 2,
                      "How much the bound grows after an iteration it cut short; 0 stops after "
                      "the first iteration.",
                      0, 1'000'000)}};
}

ks::StrategyFactory fewest_fixes_first_factory() {
  return
      [](const ks::OptionValues& options) { return std::make_unique<FewestFixesFirst>(options); };
}

}  // namespace fewest_fixes_first

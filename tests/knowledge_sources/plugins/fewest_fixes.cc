#include "fewest_fixes.h"

#include <string_view>
#include <tuple>

namespace ipem::knowledge_sources::test_plugins {
namespace {

class FewestFixes final : public Strategy {
 public:
  explicit FewestFixes(const OptionValues& options)
      : most_first_(options.get_string("order") == "most") {}

  SearchSettings search_settings() const override { return {SearchRegime::kDepthFirst, 0, 0, {}}; }

  bool prefer(const blackboard::Plan& /*plan*/, const AgendaEntry& a,
              const AgendaEntry& b) const override {
    if (a.fix_count() != b.fix_count())
      return most_first_ ? a.fix_count() > b.fix_count() : a.fix_count() < b.fix_count();
    const std::string_view a_class = a.flaw_class(), b_class = b.flaw_class();
    return std::tie(a_class, a.flaw()) < std::tie(b_class, b.flaw());
  }

 private:
  bool most_first_;
};

}  // namespace

StrategyInfo fewest_fixes_info() {
  return StrategyInfo{"fewest-fixes",
                      "1.0",
                      "Fixes the flaw with the fewest fixes first, breaking ties by flaw class "
                      "and then by flaw. Fixes are tried cheapest first. A test strategy.",
                      {enum_option("order", {"fewest", "most"}, "fewest",
                                   "Whether the fewest or the most fixes come first.")}};
}

StrategyFactory fewest_fixes_factory() {
  return [](const OptionValues& options) { return std::make_unique<FewestFixes>(options); };
}

}  // namespace ipem::knowledge_sources::test_plugins

#include "plugins/ipem_strategy/ipem_strategy.h"

#include <tuple>

#include "plugins/common/builtin_flaws.h"

namespace ipem::plugins::ipem_strategy {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;

namespace {

class IpemStrategy final : public ks::Strategy {
 public:
  explicit IpemStrategy(const ks::OptionValues& options)
      : initial_bound_(static_cast<std::size_t>(options.get_int("initial-step-bound"))),
        increment_(static_cast<std::size_t>(options.get_int("step-bound-increment"))),
        serendipity_(options.get_bool("serendipity")) {}

  ks::SearchSettings search_settings() const override {
    std::vector<std::string> sources;
    if (serendipity_) sources.push_back("extend-range.serendipitous=true");
    return {ks::SearchRegime::kDepthFirst, initial_bound_, increment_, std::move(sources)};
  }

  bool ready(const bb::Plan& plan, const ks::AgendaEntry& task) const override {
    if (common::awaits_sensing(plan, task)) return false;
    return task.flaw_class() != knowledge_sources::kUnsupportedPrecondition ||
           !common::awaits_expansion(plan, task.flaw());
  }

  bool prefer(const bb::Plan& /*plan*/, const ks::AgendaEntry& a,
              const ks::AgendaEntry& b) const override {
    const std::size_t a_rank = class_rank(a.flaw_class()), b_rank = class_rank(b.flaw_class());
    if (a_rank != b_rank) return a_rank < b_rank;
    if (a.flaw_class() != b.flaw_class()) return a.flaw_class() < b.flaw_class();  // unknown ones
    const std::size_t a_fixes = a.fix_count(), b_fixes = b.fix_count();
    if (a_fixes != b_fixes) return a_fixes < b_fixes;
    return a.flaw() < b.flaw();
  }

 private:
  static std::size_t class_rank(std::string_view flaw_class) {
    return knowledge_sources::paper_class_rank(flaw_class)
        .value_or(knowledge_sources::kPaperClassOrder.size());
  }

  std::size_t initial_bound_;
  std::size_t increment_;
  bool serendipity_;
};

}  // namespace

ks::StrategyInfo ipem_strategy_info() {
  return ks::StrategyInfo{
      "ipem",
      "1.0",
      "The paper's regime (section 3.4): flaw classes in the order unsupported range, "
      "unextended range, timed-out action, unresolved conflict, unsupported precondition, "
      "unexpanded action, redundant action, unexecuted action; within a class the flaw with the "
      "fewest fixes "
      "first; fixes cheapest first (reduce: prior, parallel, new); depth-first search with "
      "chronological backtracking, made complete by iterative deepening on the plan's size. "
      "Tasks that would bind an Ivar before it is sensed are held (paper section 5).",
      {ks::int_option("initial-step-bound", 4,
                      "Steps (besides BEGIN and END) the first depth-first iteration may have; "
                      "0 searches without a bound, which may not terminate.",
                      0, 1'000'000),
       ks::int_option("step-bound-increment", 2,
                      "How much the step bound grows after an iteration it cut short; 0 stops "
                      "after the first iteration.",
                      0, 1'000'000),
       ks::bool_option("serendipity", false,
                       "Extend ranges from unexecuted steps to the CWD when the world made "
                       "their proposition true (extend-range.serendipitous); off, as the paper "
                       "advises (3.3.4), extension only follows an execution.")}};
}

ks::StrategyFactory ipem_strategy_factory() {
  return [](const ks::OptionValues& options) { return std::make_unique<IpemStrategy>(options); };
}

}  // namespace ipem::plugins::ipem_strategy

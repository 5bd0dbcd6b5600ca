#pragma once
// The strategy interface of plugin API v5: the scheduler's conflict
// resolution (paper section 3.4). A strategy chooses the search regime
// (depth-first with chronological backtracking, or best-first over partial
// plans), which task of the agenda to work on next, the order in which to
// try its fixes, and, for best-first, how promising a partial plan is. The
// scheduler owns the control loop, the budgets and the decision list; a
// strategy only ranks (after EUROPA's flaw manager / decision point split).

#include <boost/config.hpp>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "blackboard/plan.h"
#include "knowledge_sources/knowledge_source.h"
#include "knowledge_sources/options.h"

namespace ipem::knowledge_sources {

struct StrategyInfo {
  std::string name;  // unique among strategies, e.g. "ipem" or "best-first"
  std::string version;
  std::string description;  // one paragraph
  std::vector<OptionSpec> options;

  friend bool operator==(const StrategyInfo&, const StrategyInfo&) = default;
};

// One task of the agenda as a strategy sees it: a flaw, the class of the
// knowledge source that found it, and its fixes. The scheduler builds the
// fixes only when a strategy first asks for them (fixes() or fix_count()),
// so a strategy that ranks by class alone never pays for them.
class BOOST_SYMBOL_VISIBLE AgendaEntry {
 public:
  virtual ~AgendaEntry();
  virtual const Flaw& flaw() const = 0;
  virtual std::string_view flaw_class() const = 0;
  virtual std::span<const Fix> fixes() const = 0;
  std::size_t fix_count() const { return fixes().size(); }
};

// An AgendaEntry with everything given up front: for tests, the conformance
// kit, and strategies that rank hypothetical tasks.
class BOOST_SYMBOL_VISIBLE FixedAgendaEntry final : public AgendaEntry {
 public:
  FixedAgendaEntry(Flaw flaw, std::string flaw_class, std::vector<Fix> fixes)
      : flaw_(flaw), flaw_class_(std::move(flaw_class)), fixes_(std::move(fixes)) {}
  const Flaw& flaw() const override { return flaw_; }
  std::string_view flaw_class() const override { return flaw_class_; }
  std::span<const Fix> fixes() const override { return fixes_; }

 private:
  Flaw flaw_;
  std::string flaw_class_;
  std::vector<Fix> fixes_;
};

enum class SearchRegime : std::uint8_t {
  // One partial plan, refined in place; on a dead end the scheduler undoes
  // to the newest decision with an untried fix (chronological
  // backtracking, the paper's regime). With a step bound it is iterative
  // deepening: when the space under the bound is exhausted and the bound
  // cut something off, the search restarts with a larger bound.
  kDepthFirst,
  // Every fix of the chosen task makes a child partial plan, evaluated at
  // once; the open plan with the lowest evaluation is refined next (ties:
  // the newest first). Complete when evaluations grow with plan size.
  kBestFirst,
};

struct SearchSettings {
  SearchRegime regime = SearchRegime::kBestFirst;
  // Depth-first only: the bound on the plan's size (live steps other than
  // BEGIN and END) for the first iteration, and how much it grows after an
  // iteration that the bound cut short. 0 = unbounded.
  std::size_t initial_step_bound = 0;
  std::size_t step_bound_increment = 0;
  // Knowledge source options the strategy relies on, "source.option=value"
  // (e.g. "linearize.codesignation=possible"); the user's own settings
  // given to the host override them.
  std::vector<std::string> knowledge_source_settings;
  // Best-first only: evaluate a child when it is taken from the open list,
  // not when it is made (deferred evaluation, as Fast Downward's lazy
  // search). Children wait at their parent's value, the first fix of
  // order_fixes first; one whose own value then turns out worse than the
  // best open plan goes back to the open list with it. A partial plan has
  // dozens of children (every producer a precondition may have), and a
  // strategy whose first fix is usually right then pays for the one it
  // refines instead of all of them. Commitments are always evaluated at
  // once.
  bool deferred_evaluation = false;
};

// Why the search goes on from a new root plan (Strategy::new_root).
enum class RootChange : std::uint8_t {
  kStart,        // the scheduler was made on this plan
  kCommitment,   // a fix that cannot be taken back was applied (an execution, say)
  kWorldChange,  // the world changed the plan under the search (Scheduler::rebase)
};

// The value of an unpromising plan: best-first drops it without refining it.
inline constexpr double kDeadEnd = std::numeric_limits<double>::infinity();

class BOOST_SYMBOL_VISIBLE Strategy {
 public:
  virtual ~Strategy();

  // Read once, when the scheduler starts.
  virtual SearchSettings search_settings() const = 0;

  // Called at the start of every Scheduler::run with the time by which that
  // run must end (nullopt: no time limit). The loop checks its budgets only
  // between calls, so a strategy that does long work inside one call (a
  // guide search, say) stops it by then. Default: ignores it.
  virtual void begin_run(std::optional<std::chrono::steady_clock::time_point> deadline) const;

  // Called whenever the search goes on from a new root plan: when the
  // scheduler is made, after a commitment, and after the world changed the
  // plan (API v5). Every plan the strategy sees afterwards descends from
  // `plan`, so a strategy that keeps something derived from the plan (the
  // default strategy's guide) refreshes it here, from the root rather than
  // from whichever child it happens to rate first. Default: nothing.
  virtual void new_root(const blackboard::Plan& plan, RootChange change) const;

  // Whether the task may be worked on now. A task that is not ready is held
  // (e.g. a precondition that a compound step may still come to produce
  // once expanded, or a fix that would bind an unsensed Ivar) while any
  // ready task remains; when none is ready the scheduler takes the best
  // held one. Default: always ready.
  virtual bool ready(const blackboard::Plan& plan, const AgendaEntry& task) const;

  // A strict weak ordering over agenda tasks: true when a should be worked
  // on before b. Must be deterministic and break ties on the flaw itself
  // (Flaw's operator<=>), so that no two distinct tasks are equivalent; it
  // must accept tasks of flaw classes it does not know.
  virtual bool prefer(const blackboard::Plan& plan, const AgendaEntry& a,
                      const AgendaEntry& b) const = 0;

  // Puts the fixes of `task` in the order to try them (depth-first) or to
  // number the children (best-first). Default: by cost, keeping the
  // knowledge source's order among equal costs.
  virtual void order_fixes(const blackboard::Plan& plan, const AgendaEntry& task,
                           std::vector<Fix>& fixes) const;

  // Best-first only: the estimated cost of the cheapest solution through
  // this partial plan, lower first; kDeadEnd (or any infinity) drops it.
  // `agenda` holds every flaw of the plan. Default: the number of live
  // steps plus the number of flaws.
  virtual double evaluate(const blackboard::Plan& plan,
                          std::span<const AgendaEntry* const> agenda) const;
};

using StrategyFactory = std::function<std::unique_ptr<Strategy>(const OptionValues& options)>;

}  // namespace ipem::knowledge_sources

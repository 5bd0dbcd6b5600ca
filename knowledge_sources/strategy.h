#pragma once
// The strategy interface of plugin API v1: the scheduler's conflict
// resolution (paper section 3.4), i.e. which flaw of the agenda to fix next
// and in which order to try its fixes. It is deliberately minimal; the
// scheduler issue will extend it and bump kPluginApiVersion.

#include <boost/config.hpp>

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "blackboard/plan.h"
#include "knowledge_sources/knowledge_source.h"
#include "knowledge_sources/options.h"

namespace ipem::knowledge_sources {

struct StrategyInfo {
  std::string name;  // unique among strategies, e.g. "ipem" or "lcfr"
  std::string version;
  std::string description;  // one paragraph
  std::vector<OptionSpec> options;

  friend bool operator==(const StrategyInfo&, const StrategyInfo&) = default;
};

// What the scheduler knows of one agenda task when ranking it: the flaw, the
// class of the knowledge source that found it and how many fixes it has.
struct AgendaEntry {
  const Flaw& flaw;
  std::string_view flaw_class;
  std::size_t fix_count = 0;
};

class BOOST_SYMBOL_VISIBLE Strategy {
 public:
  virtual ~Strategy();

  // A strict weak ordering over agenda entries: true when a's flaw should be
  // fixed before b's. Must be deterministic; break ties on the flaw itself
  // (Flaw's operator<=>) so that no two distinct flaws are equivalent.
  virtual bool prefer(const blackboard::Plan& plan, const AgendaEntry& a,
                      const AgendaEntry& b) const = 0;

  // Puts the fixes of `flaw` in the order to try them. The default sorts by
  // cost, keeping the knowledge source's order among equal costs.
  virtual void order_fixes(const blackboard::Plan& plan, const Flaw& flaw,
                           std::vector<Fix>& fixes) const;
};

using StrategyFactory = std::function<std::unique_ptr<Strategy>(const OptionValues& options)>;

}  // namespace ipem::knowledge_sources

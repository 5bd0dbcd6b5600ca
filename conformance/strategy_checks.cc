// The checks of a strategy (checks.h): metadata; prefer a strict weak
// ordering and every call deterministic, on agenda entries sampled from the
// kit's plans; every call accepting tasks of a flaw class nobody registered;
// no escaping exception. The planning runs (plans-tasks, run-deterministic)
// are in strategy_run_checks.cc.

#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "conformance/checks.h"

namespace ipem::conformance {
namespace {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;

constexpr std::size_t kEntriesPerSample = 12;

class StrategyChecker {
 public:
  StrategyChecker(const ks::Strategy& strategy, const SampleSet& samples)
      : strategy_(strategy), samples_(samples) {}

  void run(ComponentReport& report) {
    guarded("begin_run", "", [&] { strategy_.begin_run(std::nullopt); });
    for (std::size_t s = 0; s < samples_.samples().size(); ++s) check_sample(s);
    order_.set_detail(std::to_string(entries_) + " tasks on " +
                      std::to_string(samples_.samples().size()) +
                      " plans: irreflexive, asymmetric, transitive, transitive incomparability");
    deterministic_.set_detail("prefer, ready, order_fixes and evaluate called twice");
    std::string classes;
    for (const std::string& c : classes_) classes += (classes.empty() ? "" : ", ") + c;
    unknown_.set_detail(std::string("tasks of class '") + kUnknownFlawClass +
                        "' on every plan, through every call; the known classes seen: " + classes);
    exceptions_.set_detail("begin_run, ready, prefer, order_fixes, evaluate");
    report.checks.push_back(order_.take());
    report.checks.push_back(deterministic_.take());
    report.checks.push_back(unknown_.take());
    report.checks.push_back(exceptions_.take());
  }

 private:
  // Runs `call`; an exception fails no-exceptions, or unknown-flaw-classes
  // when an unknown task was involved. False when it threw.
  bool guarded(const std::string& call, const std::string& context, const std::function<void()>& fn,
               bool unknown = false) {
    std::string what;
    try {
      fn();
      return true;
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
      what = "an exception not derived from std::exception";
    }
    (unknown ? unknown_ : exceptions_).fail(context + call + " threw: " + what);
    return false;
  }

  static bool is_unknown(const ks::AgendaEntry& entry) {
    return entry.flaw_class() == kUnknownFlawClass;
  }

  void check_sample(std::size_t s) {
    const std::string on = "on '" + samples_.samples()[s].label + "': ";
    const bb::Plan plan = samples_.build(s);
    std::vector<ks::FixedAgendaEntry> owned = samples_.agenda(plan, kEntriesPerSample);
    // Two tasks nobody registered, one with a fix and one without; their
    // source index is beyond any registry's.
    owned.emplace_back(ks::Flaw{0xfffffff0u, {static_cast<std::uint32_t>(s), 1, 0, 0}},
                       kUnknownFlawClass,
                       std::vector<ks::Fix>{ks::Fix{0, {7, 0, 0, 0, 0, 0}, true, 1}});
    owned.emplace_back(ks::Flaw{0xfffffff0u, {static_cast<std::uint32_t>(s), 2, 0, 0}},
                       kUnknownFlawClass, std::vector<ks::Fix>{});
    std::vector<const ks::AgendaEntry*> agenda;
    for (const ks::FixedAgendaEntry& e : owned) {
      agenda.push_back(&e);
      if (!is_unknown(e)) classes_.insert(std::string(e.flaw_class()));
    }
    entries_ += agenda.size();
    const std::size_t n = agenda.size();
    const auto name = [&](std::size_t i) {
      return "task " + std::to_string(i) + " (" + std::string(agenda[i]->flaw_class()) + ")";
    };

    for (std::size_t i = 0; i < n; ++i) {
      const bool unknown = is_unknown(*agenda[i]);
      bool a = false;
      bool b = false;
      if (guarded(
              "ready", on + name(i) + ": ", [&] { a = strategy_.ready(plan, *agenda[i]); },
              unknown) &&
          guarded(
              "ready", on + name(i) + ": ", [&] { b = strategy_.ready(plan, *agenda[i]); },
              unknown) &&
          a != b)
        deterministic_.fail(on + "ready on " + name(i) + " answered differently twice");
      std::vector<ks::Fix> fixes(agenda[i]->fixes().begin(), agenda[i]->fixes().end());
      std::vector<ks::Fix> first = fixes;
      std::vector<ks::Fix> second = fixes;
      if (guarded(
              "order_fixes", on + name(i) + ": ",
              [&] { strategy_.order_fixes(plan, *agenda[i], first); }, unknown) &&
          guarded(
              "order_fixes", on + name(i) + ": ",
              [&] { strategy_.order_fixes(plan, *agenda[i], second); }, unknown)) {
        if (first != second)
          deterministic_.fail(on + "order_fixes on " + name(i) + " ordered differently twice");
        if (!std::is_permutation(first.begin(), first.end(), fixes.begin(), fixes.end()))
          (unknown ? unknown_ : order_)
              .fail(on + "order_fixes on " + name(i) + " changed the fixes, not only their order");
      }
    }

    // prefer, twice over every ordered pair.
    std::vector<std::vector<char>> p(n, std::vector<char>(n, 0));
    std::vector<std::vector<char>> valid(n, std::vector<char>(n, 1));
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) {
        const bool unknown = is_unknown(*agenda[i]) || is_unknown(*agenda[j]);
        const std::string context = on + "prefer(" + name(i) + ", " + name(j) + "): ";
        bool x = false;
        bool y = false;
        if (!guarded(
                "prefer", context, [&] { x = strategy_.prefer(plan, *agenda[i], *agenda[j]); },
                unknown) ||
            !guarded(
                "prefer", context, [&] { y = strategy_.prefer(plan, *agenda[i], *agenda[j]); },
                unknown)) {
          valid[i][j] = 0;
          continue;
        }
        if (x != y) deterministic_.fail(context + "answered differently twice");
        p[i][j] = x ? 1 : 0;
      }
    const auto ok = [&](std::size_t i, std::size_t j) { return valid[i][j] && valid[j][i]; };
    for (std::size_t i = 0; i < n; ++i) {
      if (valid[i][i] && p[i][i])
        order_.fail(on + "prefer(" + name(i) + ", itself) is true: not irreflexive");
      for (std::size_t j = i + 1; j < n; ++j)
        if (ok(i, j) && p[i][j] && p[j][i])
          order_.fail(on + "prefer(" + name(i) + ", " + name(j) +
                      ") and the reverse are both "
                      "true: not asymmetric");
    }
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        for (std::size_t k = 0; k < n; ++k) {
          if (i == j || j == k || i == k || !ok(i, j) || !ok(j, k) || !ok(i, k)) continue;
          if (p[i][j] && p[j][k] && !p[i][k])
            order_.fail(on + name(i) + " before " + name(j) + " before " + name(k) + " but not " +
                        name(i) + " before " + name(k) + ": not transitive");
          const auto tie = [&](std::size_t a, std::size_t b) { return !p[a][b] && !p[b][a]; };
          if (tie(i, j) && tie(j, k) && !tie(i, k))
            order_.fail(on + name(i) + " ties with " + name(j) + " and " + name(j) + " with " +
                        name(k) + ", but " + name(i) + " and " + name(k) +
                        " do not tie: incomparability not transitive");
        }

    double first = 0;
    double second = 0;
    if (guarded(
            "evaluate", on, [&] { first = strategy_.evaluate(plan, agenda); }, true) &&
        guarded(
            "evaluate", on, [&] { second = strategy_.evaluate(plan, agenda); }, true)) {
      if (std::isnan(first))
        unknown_.fail(on + "evaluate returned NaN");
      else if (first != second)
        deterministic_.fail(on + "evaluate gave two values for one plan");
    }
  }

  const ks::Strategy& strategy_;
  const SampleSet& samples_;
  std::size_t entries_ = 0;
  std::set<std::string> classes_;
  CheckBuilder order_{"prefer-strict-weak-order"};
  CheckBuilder deterministic_{"deterministic"};
  CheckBuilder unknown_{"unknown-flaw-classes"};
  CheckBuilder exceptions_{"no-exceptions"};
};

}  // namespace

ComponentReport check_strategy(const ks::Registry& registry, std::uint32_t index,
                               const SampleSet& samples, const CheckOptions& options) {
  const ks::StrategyEntry& entry = registry.strategies()[index];
  const ks::StrategyInfo& info = entry.info;
  ComponentReport report{"strategy", info.name, {}};
  CheckBuilder metadata("metadata");
  if (info.name.empty()) metadata.fail("the name is empty");
  if (info.version.empty()) metadata.fail("the version is empty");
  if (info.description.empty()) metadata.fail("the description is empty");
  for (const ks::OptionSpec& spec : info.options)
    if (const std::optional<std::string> problem = ks::check_option_spec(spec))
      metadata.fail("option '" + spec.name + "': " + *problem);
  try {
    ks::OptionValues::parse(info.name, info.options, {});
  } catch (const std::exception& e) {
    metadata.fail(std::string("the options do not parse with their defaults: ") + e.what());
  }
  std::shared_ptr<const ks::Strategy> strategy;
  try {
    strategy = registry.create_strategy(index);
  } catch (const std::exception& e) {
    metadata.fail(std::string("the factory fails with the default options: ") + e.what());
  }
  if (strategy) {
    try {
      for (const std::string& setting : strategy->search_settings().knowledge_source_settings) {
        const std::size_t dot = setting.find('.');
        const std::size_t equals = setting.find('=');
        if (dot == 0 || dot == std::string::npos || equals == std::string::npos || equals < dot)
          metadata.fail("knowledge source setting '" + setting +
                        "' is not of the form source.option=value");
      }
    } catch (const std::exception& e) {
      metadata.fail(std::string("search_settings threw: ") + e.what());
    } catch (...) {
      metadata.fail("search_settings threw an exception not derived from std::exception");
    }
  }
  metadata.set_detail("name, version, description, options and defaults, search settings");
  report.checks.push_back(metadata.take());
  if (!strategy) return report;
  StrategyChecker(*strategy, samples).run(report);
  check_strategy_runs(registry, index, samples, options, report);
  return report;
}

}  // namespace ipem::conformance

#include "bench/repair_report.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <ostream>
#include <sstream>
#include <tuple>

namespace ipem::bench {
namespace {

constexpr double kNotReady = std::numeric_limits<double>::infinity();

std::string fixed(double value, int digits) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(digits);
  out << value;
  return out.str();
}

// Milliseconds, with three significant digits down to 0.001 ms.
std::string ms(double seconds) {
  if (seconds == kNotReady) return "not ready";
  const double value = seconds * 1000;
  return fixed(value, value < 1 ? 3 : value < 10 ? 2 : value < 100 ? 1 : 0);
}

std::string ratio_text(double ratio) { return "**" + fixed(ratio, ratio < 10 ? 1 : 0) + "×**"; }

std::string phase_cells(const std::optional<Phase>& phase) {
  if (!phase) return "- | - | -";
  return phase->status + " | " + ms(phase->seconds) + " | " + std::to_string(phase->cycles);
}

// Nearest rank: the smallest value with at least `share` of the values at
// or below it.
double percentile(std::vector<double> values, double share) {
  std::sort(values.begin(), values.end());
  const auto rank = static_cast<std::size_t>(std::ceil(share * static_cast<double>(values.size())));
  return values[std::max<std::size_t>(rank, 1) - 1];
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : (values[n / 2 - 1] + values[n / 2]) / 2;
}

std::string median_cell(const std::vector<double>& values, int digits) {
  return values.empty() ? "-" : fixed(median(values), digits);
}

auto group_key(const Run& run) {
  const RunConfig& c = run.config;
  return std::make_tuple(c.family, c.strategy, c.size, c.effectors, c.event);
}

}  // namespace

void print_row_header(std::ostream& out) {
  out << "| family | strategy | size | effectors | seed | event | what happened | initial | "
         "initial (ms) | initial cycles | plan steps | started before | execution (ms) | repair | "
         "repair (ms) | repair cycles | "
         "steps kept | scratch | scratch (ms) | scratch cycles | scratch / repair |\n"
         "|---|---|--:|--:|--:|---|---|---|--:|--:|--:|--:|--:|---|--:|--:|--:|---|--:|--:|--:|\n";
}

void print_row(std::ostream& out, const Run& run) {
  const RunConfig& c = run.config;
  out << "| " << c.family->name() << " | " << c.strategy << " | " << c.size << " | " << c.effectors
      << " | " << c.seed << " | " << event_name(c.event) << " | " << run.event << " | "
      << phase_cells(run.initial) << " | " << run.initial.steps << " | ";
  if (run.initial.ready)
    out << run.started_before << " | " << ms(run.execution_seconds) << " | ";
  else
    out << "- | - | ";
  if (run.repair) {
    const RepairPhase& r = *run.repair;
    out << (r.afresh ? "afresh, " : "") << phase_cells(std::optional<Phase>(r)) << " | "
        << (r.ready ? std::to_string(r.kept) + "/" + std::to_string(r.unexecuted) : "-");
  } else {
    out << phase_cells(std::nullopt) << " | -";
  }
  out << " | " << phase_cells(run.scratch) << " | ";
  if (run.repair && run.scratch && run.repair->ready && run.scratch->ready)
    out << ratio_text(run.scratch->seconds / std::max(run.repair->seconds, 1e-9));
  else
    out << "-";
  out << " |" << std::endl;
}

void print_summary(std::ostream& out, const std::vector<Run>& runs) {
  out << "\n| family | strategy | size | effectors | event | runs | events | initial ready | "
         "repair ready | scratch ready | fresh starts | repair median (ms) | repair p95 (ms) | "
         "scratch median (ms) | scratch / repair | steps kept | repair cycles | scratch cycles "
         "|\n"
         "|---|---|--:|--:|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n";
  std::vector<bool> done(runs.size(), false);
  for (std::size_t first = 0; first < runs.size(); ++first) {
    if (done[first]) continue;
    std::vector<const Run*> group;
    for (std::size_t i = first; i < runs.size(); ++i)
      if (!done[i] && group_key(runs[i]) == group_key(runs[first])) {
        done[i] = true;
        group.push_back(&runs[i]);
      }
    int initial_ready = 0, events = 0, repair_ready = 0, scratch_ready = 0, afresh = 0;
    std::vector<double> repair_s, scratch_s, ratio, kept, repair_c, scratch_c;
    for (const Run* run : group) {
      initial_ready += run->initial.ready;
      if (!run->event_happened || !run->repair) continue;
      ++events;
      const RepairPhase& repair = *run->repair;
      const bool scratch_ok = run->scratch && run->scratch->ready;
      repair_ready += repair.ready;
      scratch_ready += scratch_ok;
      afresh += repair.afresh;
      repair_s.push_back(repair.ready ? repair.seconds : kNotReady);
      scratch_s.push_back(scratch_ok ? run->scratch->seconds : kNotReady);
      if (repair.ready) {
        repair_c.push_back(static_cast<double>(repair.cycles));
        if (repair.unexecuted > 0)
          kept.push_back(static_cast<double>(repair.kept) / static_cast<double>(repair.unexecuted));
      }
      if (scratch_ok) scratch_c.push_back(static_cast<double>(run->scratch->cycles));
      if (repair.ready && scratch_ok)
        ratio.push_back(run->scratch->seconds / std::max(repair.seconds, 1e-9));
    }
    const RunConfig& c = group.front()->config;
    const std::string n = "/" + std::to_string(group.size());
    const std::string e = "/" + std::to_string(events);
    out << "| " << c.family->name() << " | " << c.strategy << " | " << c.size << " | "
        << c.effectors << " | " << event_name(c.event) << " | " << group.size() << " | " << events
        << " | " << initial_ready << n << " | " << repair_ready << e << " | " << scratch_ready << e
        << " | " << afresh << e << " | ";
    if (events == 0) {
      out << "- | - | - | - | - | - | - |\n";
      continue;
    }
    out << ms(median(repair_s)) << " | " << ms(percentile(repair_s, 0.95)) << " | "
        << ms(median(scratch_s)) << " | " << (ratio.empty() ? "-" : ratio_text(median(ratio)))
        << " | " << (kept.empty() ? "-" : fixed(100 * median(kept), 0) + "%") << " | "
        << median_cell(repair_c, 0) << " | " << median_cell(scratch_c, 0) << " |\n";
  }
}

}  // namespace ipem::bench

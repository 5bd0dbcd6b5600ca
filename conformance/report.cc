#include "conformance/report.h"

#include <algorithm>

namespace ipem::conformance {

bool ComponentReport::passed() const {
  return std::all_of(checks.begin(), checks.end(), [](const CheckResult& c) { return c.passed; });
}

const CheckResult* ComponentReport::find(std::string_view check) const {
  for (const CheckResult& c : checks)
    if (c.name == check) return &c;
  return nullptr;
}

bool Report::passed() const {
  return std::all_of(components.begin(), components.end(),
                     [](const ComponentReport& c) { return c.passed(); });
}

const ComponentReport* Report::find(std::string_view component) const {
  for (const ComponentReport& c : components)
    if (c.name == component) return &c;
  return nullptr;
}

std::size_t Report::check_count() const {
  std::size_t n = 0;
  for (const ComponentReport& c : components) n += c.checks.size();
  return n;
}

std::size_t Report::failed_count() const {
  std::size_t n = 0;
  for (const ComponentReport& c : components)
    n += static_cast<std::size_t>(std::count_if(c.checks.begin(), c.checks.end(),
                                                [](const CheckResult& r) { return !r.passed; }));
  return n;
}

namespace {

std::string join(const std::vector<std::string>& items, std::string_view separator) {
  std::string out;
  for (const std::string& item : items) {
    if (!out.empty()) out += separator;
    out += item;
  }
  return out;
}

}  // namespace

void Report::print(std::ostream& out) const {
  out << "plugin " << plugin << " " << version << " (" << file << ")\n"
      << "samples: " << sample_count << " partial plans from " << join(tasks, ", ") << "\n"
      << "flaw classes covered: "
      << (covered_classes.empty() ? "none" : join(covered_classes, ", ")) << "\n";
  if (!missing_classes.empty())
    out << "flaw classes not covered: " << join(missing_classes, ", ") << "\n";
  out << "detect budget: " << budget << "\n";
  for (const ComponentReport& component : components) {
    out << "\n" << component.kind << " '" << component.name << "'\n";
    for (const CheckResult& check : component.checks) {
      out << "  " << (check.passed ? "PASS" : "FAIL") << "  " << check.name;
      if (!check.detail.empty()) out << ": " << check.detail;
      out << "\n";
      for (const std::string& failure : check.failures) out << "        " << failure << "\n";
      if (check.failure_count > check.failures.size())
        out << "        ... and " << (check.failure_count - check.failures.size()) << " more\n";
    }
  }
  out << "\nresult: " << (passed() ? "PASS" : "FAIL") << ", " << check_count() << " checks, "
      << failed_count() << " failed\n";
}

void CheckBuilder::fail(std::string reason) {
  result_.passed = false;
  ++result_.failure_count;
  if (result_.failures.size() < keep_) result_.failures.push_back(std::move(reason));
}

}  // namespace ipem::conformance

#pragma once
// What a conformance run found: per component (knowledge source or
// strategy) of one plugin file, each standard check with its verdict and,
// when it failed, why. The command prints it; the GoogleTest adapter turns
// each check into a test; a plugin's own tests may read it directly.

#include <cstddef>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace ipem::conformance {

// One check of one component. A check that had nothing to look at (no
// flaw on any sample, say) passes and says so in `detail`.
struct CheckResult {
  std::string name;  // e.g. "detect-const"
  bool passed = true;
  std::string detail;                 // what was looked at, or what was skipped
  std::vector<std::string> failures;  // the first few reasons, each naming call, sample and flaw
  std::size_t failure_count = 0;      // all of them, kept or not
};

struct ComponentReport {
  std::string kind;  // "knowledge source" or "strategy"
  std::string name;
  std::vector<CheckResult> checks;

  bool passed() const;
  const CheckResult* find(std::string_view check) const;
};

struct Report {
  std::string file;  // the plugin file as given
  std::string plugin;
  std::string version;
  // Where the partial plans came from and which flaw classes they hold.
  std::vector<std::string> tasks;  // "blocks/sussman.pddl", ...
  std::size_t sample_count = 0;
  std::vector<std::string> covered_classes;  // "unsupported-precondition (12 plans)", ...
  std::vector<std::string> missing_classes;  // built-in classes no sample holds
  std::string budget;                        // the detect budget as stated to the user
  std::vector<ComponentReport> components;

  bool passed() const;
  const ComponentReport* find(std::string_view component) const;
  std::size_t check_count() const;
  std::size_t failed_count() const;
  // The report as `ipem conformance` prints it: one line per check, PASS or
  // FAIL, the reasons indented below a failure.
  void print(std::ostream& out) const;
};

// Collects the failures of one check, keeping the first `keep`.
class CheckBuilder {
 public:
  explicit CheckBuilder(std::string name, std::size_t keep = 5) : keep_(keep) {
    result_.name = std::move(name);
  }
  void fail(std::string reason);
  void set_detail(std::string detail) { result_.detail = std::move(detail); }
  bool failed() const { return !result_.passed; }
  CheckResult take() { return std::move(result_); }

 private:
  std::size_t keep_;
  CheckResult result_;
};

}  // namespace ipem::conformance

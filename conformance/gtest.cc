#include "conformance/gtest.h"

#include <gtest/gtest.h>

#include <cctype>
#include <memory>
#include <mutex>
#include <sstream>
#include <variant>
#include <vector>

#include "knowledge_sources/loader.h"
#include "knowledge_sources/registry.h"

namespace ipem::conformance {
namespace {

namespace ks = ipem::knowledge_sources;

// GoogleTest names: letters, digits and '_' only.
std::string identifier(const std::string& text) {
  std::string out;
  for (char c : text) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return out;
}

std::string failure_text(const CheckResult& check) {
  std::ostringstream out;
  out << check.name << " failed";
  for (const std::string& reason : check.failures) out << "\n  " << reason;
  if (check.failure_count > check.failures.size())
    out << "\n  ... and " << check.failure_count - check.failures.size() << " more";
  return out.str();
}

// The report of one plugin file, computed by the first test that asks.
struct LazyReport {
  std::filesystem::path file;
  Options options;
  std::once_flag once;
  Report report;
  const Report& get() {
    std::call_once(once, [&] { report = run_checks(file, options); });
    return report;
  }
};

class CheckTest : public ::testing::Test {
 public:
  CheckTest(std::shared_ptr<LazyReport> lazy, std::string component, std::string check)
      : lazy_(std::move(lazy)), component_(std::move(component)), check_(std::move(check)) {}
  void TestBody() override {
    const ComponentReport* component = lazy_->get().find(component_);
    ASSERT_NE(component, nullptr) << "no component '" << component_ << "' in the report";
    const CheckResult* check = component->find(check_);
    if (check == nullptr) GTEST_SKIP() << check_ << " did not run (see metadata)";
    EXPECT_TRUE(check->passed) << failure_text(*check);
  }

 private:
  std::shared_ptr<LazyReport> lazy_;
  std::string component_;
  std::string check_;
};

const std::vector<std::string> kSourceChecks = {
    "metadata",         "detect-const",           "detect-deterministic", "detect-threads",
    "flaws-have-fixes", "fixes-keep-well-formed", "fixes-remove-flaw",    "undo-restores-plan",
    "no-exceptions",    "detect-budget"};
const std::vector<std::string> kStrategyChecks = {"metadata", "prefer-strict-weak-order",
                                                  "deterministic", "unknown-flaw-classes",
                                                  "no-exceptions"};

}  // namespace

int register_tests(const std::filesystem::path& plugin_file, const Options& options) {
  ks::Registry registry;
  ks::PluginLoader loader(registry);
  const ks::LoadResult result = loader.load_file(plugin_file);
  if (const auto* failure = std::get_if<ks::LoadError>(&result))
    throw InputError(failure->message());
  auto lazy = std::make_shared<LazyReport>();
  lazy->file = plugin_file;
  lazy->options = options;
  const std::string suite = "Conformance_" + identifier(std::get<ks::LoadedPlugin>(result).name);
  int count = 0;
  const auto add = [&](const std::string& component, const std::vector<std::string>& checks) {
    for (const std::string& check : checks) {
      ::testing::RegisterTest(
          suite.c_str(), identifier(component + "_" + check).c_str(), nullptr, nullptr, __FILE__,
          __LINE__, [=]() -> ::testing::Test* { return new CheckTest(lazy, component, check); });
      ++count;
    }
  };
  for (const ks::KnowledgeSourceEntry& entry : registry.knowledge_sources())
    add(entry.info.name, kSourceChecks);
  for (const ks::StrategyEntry& entry : registry.strategies())
    add(entry.info.name, kStrategyChecks);
  return count;
}

void expect_conformant(const Report& report) {
  for (const ComponentReport& component : report.components)
    for (const CheckResult& check : component.checks)
      EXPECT_TRUE(check.passed) << component.kind << " '" << component.name
                                << "': " << failure_text(check);
}

}  // namespace ipem::conformance

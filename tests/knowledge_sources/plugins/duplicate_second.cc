// The other `ipem-test-duplicate` (see duplicate_first.cc). Its strategy
// prefers the newest flaw.

#include "knowledge_sources/plugin_api.h"

namespace {

namespace ks = ipem::knowledge_sources;

class NewestFirst final : public ks::Strategy {
 public:
  ks::SearchSettings search_settings() const override { return {}; }
  bool prefer(const ipem::blackboard::Plan& /*plan*/, const ks::AgendaEntry& a,
              const ks::AgendaEntry& b) const override {
    return b.flaw() < a.flaw();
  }
};

void register_second(ks::Registrar& registrar) {
  registrar.add_strategy(
      {"newest-first", "2.0", "Fixes flaws in the reverse order of their keys.", {}},
      [](const ks::OptionValues&) { return std::make_unique<NewestFirst>(); });
}

}  // namespace

IPEM_PLUGIN("ipem-test-duplicate", "2.0", &register_second)

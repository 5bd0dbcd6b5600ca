// One of two plugins that both call themselves `ipem-test-duplicate`; only
// the one found first may load. Its strategy prefers the oldest flaw.

#include "knowledge_sources/plugin_api.h"

namespace {

namespace ks = ipem::knowledge_sources;

class OldestFirst final : public ks::Strategy {
 public:
  ks::SearchSettings search_settings() const override { return {}; }
  bool prefer(const ipem::blackboard::Plan& /*plan*/, const ks::AgendaEntry& a,
              const ks::AgendaEntry& b) const override {
    return a.flaw() < b.flaw();
  }
};

void register_first(ks::Registrar& registrar) {
  registrar.add_strategy({"oldest-first", "1.0", "Fixes flaws in the order of their keys.", {}},
                         [](const ks::OptionValues&) { return std::make_unique<OldestFirst>(); });
}

}  // namespace

IPEM_PLUGIN("ipem-test-duplicate", "1.0", &register_first)

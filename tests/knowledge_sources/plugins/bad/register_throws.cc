// A plugin whose register callback registers a strategy and then throws:
// the host must refuse the plugin and keep nothing of it.

#include <stdexcept>

#include "knowledge_sources/plugin_api.h"

namespace {

namespace ks = ipem::knowledge_sources;

class KeyOrder final : public ks::Strategy {
 public:
  ks::SearchSettings search_settings() const override { return {}; }
  bool prefer(const ipem::blackboard::Plan& /*plan*/, const ks::AgendaEntry& a,
              const ks::AgendaEntry& b) const override {
    return a.flaw() < b.flaw();
  }
};

void register_then_throw(ks::Registrar& registrar) {
  registrar.add_strategy({"half-registered", "1.0", "Never kept: its plugin throws.", {}},
                         [](const ks::OptionValues&) { return std::make_unique<KeyOrder>(); });
  throw std::runtime_error("no configuration found");
}

}  // namespace

IPEM_PLUGIN("ipem-test-register-throws", "1.0", &register_then_throw)

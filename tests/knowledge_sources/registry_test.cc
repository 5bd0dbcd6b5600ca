#include "knowledge_sources/registry.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "tests/knowledge_sources/test_support.h"

namespace ipem::knowledge_sources {
namespace {

namespace bb = ipem::blackboard;
using testing::LampPlan;

std::string registration_error(Registry& registry, const PluginInfo& info) {
  try {
    registry.register_static(info);
  } catch (const RegistrationError& e) {
    return e.what();
  }
  return "(registered)";
}

// A minimal real knowledge source for hand-written PluginInfos: one flaw per
// live step, no fixes.
class LiveSteps final : public KnowledgeSource {
 public:
  explicit LiveSteps(KnowledgeSourceInfo info) : info_(std::move(info)) {}
  const KnowledgeSourceInfo& info() const override { return info_; }
  void detect(const bb::Plan& plan, StepRange steps, std::vector<Flaw>& out) const override {
    for (bb::StepId s = steps.first; s < steps.last; ++s)
      if (plan.alive(s)) out.push_back(Flaw{0, {s}});
  }
  std::vector<Fix> fixes(const bb::Plan&, const Flaw&) const override { return {}; }
  bool apply(bb::Plan&, const Flaw&, const Fix&) const override { return false; }
  std::string describe(const bb::Plan& plan, const Flaw& flaw) const override {
    return plan.step_name(flaw.key[0]);
  }

 private:
  KnowledgeSourceInfo info_;
};

KnowledgeSourceInfo live_steps_info(std::string name) {
  return {std::move(name),
          "1.0",
          "One flaw per live step.",
          "live-step",
          bb::event_mask(bb::EventKind::kStepAdded),
          {},
          {"none"}};
}

KnowledgeSourceFactory live_steps_factory(std::string name) {
  return [name](const OptionValues&) { return std::make_unique<LiveSteps>(live_steps_info(name)); };
}

void register_live_steps(Registrar& r) {
  r.add_knowledge_source(live_steps_info("live-steps"), live_steps_factory("live-steps"));
}
void register_count_unexecuted_clash(Registrar& r) {
  r.add_knowledge_source(live_steps_info("count-unexecuted"), live_steps_factory("x"));
}
void register_twice(Registrar& r) {
  r.add_knowledge_source(live_steps_info("twin"), live_steps_factory("twin"));
  r.add_knowledge_source(live_steps_info("twin"), live_steps_factory("twin"));
}
void register_then_throw(Registrar& r) {
  r.add_knowledge_source(live_steps_info("half"), live_steps_factory("half"));
  throw std::runtime_error("configuration missing");
}
void register_then_throw_int(Registrar&) { throw 7; }
void register_nothing(Registrar&) {}
void register_bad_name(Registrar& r) {
  r.add_knowledge_source(live_steps_info("has space"), live_steps_factory("has space"));
}
void register_no_factory(Registrar& r) {
  r.add_knowledge_source(live_steps_info("lonely"), nullptr);
}
void register_no_fix_kinds(Registrar& r) {
  KnowledgeSourceInfo info = live_steps_info("fixless");
  info.fix_kinds.clear();
  r.add_knowledge_source(info, live_steps_factory("fixless"));
}
void register_no_flaw_class(Registrar& r) {
  KnowledgeSourceInfo info = live_steps_info("classless");
  info.flaw_class.clear();
  r.add_knowledge_source(info, live_steps_factory("classless"));
}
void register_unknown_trigger(Registrar& r) {
  KnowledgeSourceInfo info = live_steps_info("eager");
  info.triggers = bb::kAllEvents + 1;
  r.add_knowledge_source(info, live_steps_factory("eager"));
}
void register_bad_option(Registrar& r) {
  KnowledgeSourceInfo info = live_steps_info("opinionated");
  info.options = {int_option("depth", 3, "help", 5, 10)};
  r.add_knowledge_source(info, live_steps_factory("opinionated"));
}
void register_option_twice(Registrar& r) {
  KnowledgeSourceInfo info = live_steps_info("repetitive");
  info.options = {bool_option("v", true, "help"), bool_option("v", false, "help")};
  r.add_knowledge_source(info, live_steps_factory("repetitive"));
}
void register_fewest_fixes_clash(Registrar& r) {
  r.add_strategy({"fewest-fixes", "9", "Clashes.", {}},
                 [](const OptionValues&) { return std::unique_ptr<Strategy>(); });
}
void register_throwing_factory(Registrar& r) {
  r.add_knowledge_source(live_steps_info("fragile"),
                         [](const OptionValues&) -> std::unique_ptr<KnowledgeSource> {
                           throw std::runtime_error("cannot start");
                         });
}
void register_null_factory(Registrar& r) {
  r.add_knowledge_source(live_steps_info("absent"),
                         [](const OptionValues&) { return std::unique_ptr<KnowledgeSource>(); });
}
void register_misnamed(Registrar& r) {
  r.add_knowledge_source(live_steps_info("called-this"), live_steps_factory("called-that"));
}

// Options that must take one value in a run (OptionSpec::agreement).
KnowledgeSourceInfo reading_info(std::string name, OptionSpec reading) {
  KnowledgeSourceInfo info = live_steps_info(name);
  info.options = {bool_option("verbose", false, "help"), std::move(reading)};
  return info;
}
OptionSpec reading_option(std::vector<std::string> choices) {
  return agreeing(enum_option("reading", std::move(choices), "strict", "help"), "how-to-read");
}
void register_two_readers(Registrar& r) {
  r.add_knowledge_source(reading_info("reader-a", reading_option({"strict", "loose"})),
                         live_steps_factory("reader-a"));
  r.add_knowledge_source(reading_info("reader-b", reading_option({"strict", "loose"})),
                         live_steps_factory("reader-b"));
}
void register_third_reader(Registrar& r) {
  KnowledgeSourceInfo info = live_steps_info("reader-c");
  info.options = {
      agreeing(enum_option("mode", {"strict", "loose"}, "loose", "help"), "how-to-read")};
  r.add_knowledge_source(info, live_steps_factory("reader-c"));
}
void register_disagreeing_choices(Registrar& r) {
  r.add_knowledge_source(reading_info("reader-x", reading_option({"strict", "lax"})),
                         live_steps_factory("reader-x"));
}
void register_disagreeing_type(Registrar& r) {
  KnowledgeSourceInfo info = live_steps_info("reader-y");
  info.options = {agreeing(bool_option("reading", true, "help"), "how-to-read")};
  r.add_knowledge_source(info, live_steps_factory("reader-y"));
}
void register_staged_disagreement(Registrar& r) {
  r.add_knowledge_source(reading_info("first", reading_option({"strict", "loose"})),
                         live_steps_factory("first"));
  r.add_knowledge_source(reading_info("second", reading_option({"strict"})),
                         live_steps_factory("second"));
}
void register_bad_agreement_name(Registrar& r) {
  KnowledgeSourceInfo info = live_steps_info("reader-z");
  info.options = {agreeing(bool_option("reading", true, "help"), "how to read")};
  r.add_knowledge_source(info, live_steps_factory("reader-z"));
}

PluginInfo plugin(const char* name, void (*callback)(Registrar&)) {
  return {kPluginApiVersion, name, "0.1", callback};
}

TEST(Registry, StaticPluginMetadata) {
  Registry registry;
  registry.register_static(IPEM_STATIC_PLUGIN_INFO(test_good)());
  ASSERT_EQ(registry.plugins().size(), 1u);
  EXPECT_EQ(registry.plugins()[0].name, "ipem-test-good");
  EXPECT_EQ(registry.plugins()[0].version, "1.2.0");
  EXPECT_EQ(registry.plugins()[0].origin, "static");
  EXPECT_EQ(registry.plugins()[0].library, nullptr);

  ASSERT_EQ(registry.knowledge_sources().size(), 1u);
  const KnowledgeSourceEntry& ks = registry.knowledge_sources()[0];
  EXPECT_EQ(ks.info.name, "count-unexecuted");
  EXPECT_EQ(ks.info.version, "1.0");
  EXPECT_EQ(ks.info.flaw_class, "unexecuted-step");
  EXPECT_EQ(bb::describe_event_mask(ks.info.triggers), "StepAdded,StepRemoved,StepStateChanged");
  EXPECT_EQ(ks.info.fix_kinds, (std::vector<std::string>{"execute", "time-out"}));
  ASSERT_EQ(ks.info.options.size(), 3u);
  EXPECT_EQ(ks.info.options[0].name, "cost");
  EXPECT_EQ(ks.info.options[0].type, OptionType::kDouble);
  EXPECT_EQ(ks.info.options[0].default_value, "1");
  EXPECT_EQ(ks.info.options[0].minimum, 0.0);
  EXPECT_EQ(ks.info.options[1].name, "offer-time-out");
  EXPECT_EQ(ks.info.options[2].name, "label");
  EXPECT_EQ(registry.describe(ks), "knowledge source 'count-unexecuted' (plugin 'ipem-test-good')");

  ASSERT_EQ(registry.strategies().size(), 1u);
  EXPECT_EQ(registry.strategies()[0].info.name, "fewest-fixes");
  EXPECT_EQ(registry.strategies()[0].info.options.size(), 1u);
  EXPECT_EQ(registry.find_knowledge_source("count-unexecuted"), 0u);
  EXPECT_EQ(registry.find_strategy("fewest-fixes"), 0u);
  EXPECT_EQ(registry.find_knowledge_source("fewest-fixes"), std::nullopt);
  EXPECT_EQ(registry.find_strategy("nope"), std::nullopt);
}

TEST(Registry, RefusesMalformedPluginInfo) {
  Registry registry;
  EXPECT_EQ(registration_error(registry, {kPluginApiVersion + 1, "x", "1", &register_live_steps}),
            "built for plugin API version " + std::to_string(kPluginApiVersion + 1) +
                ", but this ipem implements version " + std::to_string(kPluginApiVersion));
  EXPECT_EQ(registration_error(registry, {0, nullptr, nullptr, nullptr}),
            "built for plugin API version 0, but this ipem implements version " +
                std::to_string(kPluginApiVersion));
  EXPECT_EQ(registration_error(registry, plugin(nullptr, &register_live_steps)),
            "the plugin has no name (PluginInfo::name is null or empty)");
  EXPECT_EQ(registration_error(registry, plugin("", &register_live_steps)),
            "the plugin has no name (PluginInfo::name is null or empty)");
  EXPECT_EQ(registration_error(registry, {kPluginApiVersion, "x", nullptr, &register_live_steps}),
            "plugin 'x' has no version (PluginInfo::version is null)");
  EXPECT_EQ(registration_error(registry, plugin("x", nullptr)),
            "plugin 'x' has no register callback (PluginInfo::register_plugin is null)");
  EXPECT_EQ(registration_error(registry, plugin("x", &register_nothing)),
            "plugin 'x' registered no knowledge source and no strategy");
  EXPECT_TRUE(registry.plugins().empty());
}

TEST(Registry, RefusesDuplicateNames) {
  Registry registry;
  registry.register_static(IPEM_STATIC_PLUGIN_INFO(test_good)());
  EXPECT_EQ(registration_error(registry, IPEM_STATIC_PLUGIN_INFO(test_good)()),
            "plugin 'ipem-test-good' is already loaded from static");
  EXPECT_EQ(registration_error(registry, plugin("clash", &register_count_unexecuted_clash)),
            "knowledge source 'count-unexecuted' of plugin 'clash' (static) is already "
            "registered by plugin 'ipem-test-good' (static)");
  EXPECT_EQ(registration_error(registry, plugin("clash", &register_fewest_fixes_clash)),
            "strategy 'fewest-fixes' of plugin 'clash' (static) is already registered by plugin "
            "'ipem-test-good' (static)");
  EXPECT_EQ(registration_error(registry, plugin("twins", &register_twice)),
            "knowledge source 'twin' of plugin 'twins' (static) is registered twice");
  EXPECT_EQ(registry.plugins().size(), 1u);
  EXPECT_EQ(registry.knowledge_sources().size(), 1u);
  EXPECT_EQ(registry.strategies().size(), 1u);
}

TEST(Registry, RefusesMalformedComponents) {
  Registry registry;
  EXPECT_EQ(registration_error(registry, plugin("p", &register_bad_name)),
            "knowledge source name 'has space' must be non-empty letters, digits, '-', '_' and "
            "'.'");
  EXPECT_EQ(registration_error(registry, plugin("p", &register_no_factory)),
            "knowledge source 'lonely' has no factory");
  EXPECT_EQ(registration_error(registry, plugin("p", &register_no_fix_kinds)),
            "knowledge source 'fixless' declares no fix kinds");
  EXPECT_EQ(registration_error(registry, plugin("p", &register_no_flaw_class)),
            "knowledge source 'classless' has no flaw class");
  EXPECT_EQ(registration_error(registry, plugin("p", &register_unknown_trigger)),
            "knowledge source 'eager' has triggers outside the known event kinds");
  EXPECT_EQ(registration_error(registry, plugin("p", &register_bad_option)),
            "knowledge source 'opinionated': option 'depth': bad default: '3' is out of range: "
            "must be in [5, 10]");
  EXPECT_EQ(registration_error(registry, plugin("p", &register_option_twice)),
            "knowledge source 'repetitive': option 'v' is declared twice");
  EXPECT_TRUE(registry.plugins().empty());
}

// Options that agree are listed per agreement, across plugins, in
// registration order; options of other types or choices are refused.
TEST(Registry, ListsAgreeingOptionsAndRefusesOnesThatCannotAgree) {
  Registry registry;
  registry.register_static(plugin("readers", &register_two_readers));
  registry.register_static(plugin("more-readers", &register_third_reader));
  EXPECT_EQ(registry.agreements(), std::vector<std::string>{"how-to-read"});
  EXPECT_EQ(registry.agreeing_settings("how-to-read"),
            (std::vector<std::string>{"reader-a.reading", "reader-b.reading", "reader-c.mode"}));
  EXPECT_TRUE(registry.agreeing_settings("other").empty());
  EXPECT_TRUE(registry.agreeing_settings("").empty());

  EXPECT_EQ(registration_error(registry, plugin("p", &register_disagreeing_choices)),
            "knowledge source 'reader-x' of plugin 'p' (static): option 'reading' agrees on "
            "'how-to-read' with 'reader-a.reading', but its type or choices differ");
  EXPECT_EQ(registration_error(registry, plugin("p", &register_disagreeing_type)),
            "knowledge source 'reader-y' of plugin 'p' (static): option 'reading' agrees on "
            "'how-to-read' with 'reader-a.reading', but its type or choices differ");
  EXPECT_EQ(registration_error(registry, plugin("p", &register_bad_agreement_name)),
            "knowledge source 'reader-z': option 'reading': agreement 'how to read' must be "
            "letters, digits, '-' and '_'");
  EXPECT_EQ(registry.plugins().size(), 2u);

  Registry fresh;
  EXPECT_EQ(registration_error(fresh, plugin("p", &register_staged_disagreement)),
            "knowledge source 'second' of plugin 'p' (static): option 'reading' agrees on "
            "'how-to-read' with 'first.reading', but its type or choices differ");
  EXPECT_TRUE(fresh.plugins().empty());
}

TEST(Registry, ThrowingRegistrationKeepsNothing) {
  Registry registry;
  EXPECT_EQ(registration_error(registry, plugin("p", &register_then_throw)),
            "plugin 'p': register callback threw: configuration missing");
  EXPECT_EQ(registration_error(registry, plugin("p", &register_then_throw_int)),
            "plugin 'p': register callback threw an exception not derived from std::exception");
  EXPECT_TRUE(registry.plugins().empty());
  EXPECT_TRUE(registry.knowledge_sources().empty());
  // The name is still free.
  registry.register_static(plugin("p", &register_live_steps));
  EXPECT_EQ(registry.find_knowledge_source("live-steps"), 0u);
}

TEST(Registry, CreatesWithParsedOptions) {
  Registry registry;
  registry.register_static(IPEM_STATIC_PLUGIN_INFO(test_good)());
  LampPlan lamps;
  const Flaw flaw{0, {2, 0, 0, 0}};

  const auto plain = registry.create_knowledge_source(0);
  const std::vector<Fix> two = plain->fixes(lamps.plan(), flaw);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_DOUBLE_EQ(two[0].cost, 1.0);
  EXPECT_DOUBLE_EQ(two[1].cost, 2.0);

  const std::vector<std::string> settings{"cost=2.5", "offer-time-out=false"};
  const auto configured = registry.create_knowledge_source(0, settings);
  const std::vector<Fix> one = configured->fixes(lamps.plan(), flaw);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_DOUBLE_EQ(one[0].cost, 2.5);

  try {
    registry.create_knowledge_source(0, std::vector<std::string>{"cost=-1"});
    FAIL() << "no error";
  } catch (const OptionError& e) {
    EXPECT_STREQ(e.what(),
                 "knowledge source 'count-unexecuted' (plugin 'ipem-test-good'): option 'cost': "
                 "'-1' is out of range: must be >= 0");
  }
  try {
    registry.create_strategy(0, std::vector<std::string>{"order=random"});
    FAIL() << "no error";
  } catch (const OptionError& e) {
    EXPECT_STREQ(e.what(),
                 "strategy 'fewest-fixes' (plugin 'ipem-test-good'): option 'order': 'random' is "
                 "not one of: fewest, most");
  }
  EXPECT_THROW(registry.create_knowledge_source(1), std::out_of_range);
}

TEST(Registry, ReportsFailingFactories) {
  Registry registry;
  registry.register_static(plugin("fragile-plugin", &register_throwing_factory));
  registry.register_static(plugin("absent-plugin", &register_null_factory));
  registry.register_static(plugin("misnamed-plugin", &register_misnamed));
  auto message = [&](std::uint32_t index) -> std::string {
    try {
      registry.create_knowledge_source(index);
    } catch (const PluginCallError& e) {
      return e.what();
    }
    return "(created)";
  };
  EXPECT_EQ(message(0),
            "knowledge source 'fragile' (plugin 'fragile-plugin'): factory failed: cannot start");
  EXPECT_EQ(message(1),
            "knowledge source 'absent' (plugin 'absent-plugin'): factory returned no instance");
  EXPECT_EQ(message(2),
            "knowledge source 'called-this' (plugin 'misnamed-plugin'): factory made a knowledge "
            "source named 'called-that'");
}

}  // namespace
}  // namespace ipem::knowledge_sources

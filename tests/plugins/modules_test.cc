// The real knowledge-source plugin modules, loaded as the ipem command loads
// them.

#include <gtest/gtest.h>

#include <variant>

#include "knowledge_sources/loader.h"
#include "knowledge_sources/registry.h"
#include "tests/plugins/execution_test_support.h"

namespace ipem::plugins::testing {
namespace {

struct ModuleCase {
  const char* file;
  const char* plugin;
  ks::KnowledgeSourceInfo info;
};

TEST(PluginModules, LoadWithTheSameInfosAsTheStaticBuilds) {
  const std::vector<ModuleCase> cases = {
      {"reduce", "ipem-reduce", reduce::reduce_info()},
      {"linearize", "ipem-linearize", linearize::linearize_info()},
      {"expand", "ipem-expand", expand::expand_info()},
      {"excise_range", "ipem-excise-range", excise_range::excise_range_info()},
      {"execute", "ipem-execute", execute::execute_info()},
      {"excise_timed_out", "ipem-excise-timed-out", excise_timed_out::excise_timed_out_info()},
      {"extend_range", "ipem-extend-range", extend_range::extend_range_info()},
      {"excise_redundant", "ipem-excise-redundant", excise_redundant::excise_redundant_info()}};
  ks::Registry registry;
  ks::PluginLoader loader(registry);
  for (const ModuleCase& module : cases) {
    const std::filesystem::path file =
        ks::build_plugin_dir() / (std::string(module.file) + std::string(ks::plugin_suffix()));
    const ks::LoadResult result = loader.load_file(file);
    const auto* loaded = std::get_if<ks::LoadedPlugin>(&result);
    ASSERT_NE(loaded, nullptr) << std::get<ks::LoadError>(result).message();
    EXPECT_EQ(loaded->name, module.plugin);
    EXPECT_EQ(loaded->version, "1.0");
    const std::optional<std::uint32_t> index = registry.find_knowledge_source(module.info.name);
    ASSERT_TRUE(index) << module.info.name;
    EXPECT_EQ(registry.knowledge_sources()[*index].info, module.info);
    EXPECT_EQ(registry.plugin_of(registry.knowledge_sources()[*index]).name, module.plugin);
  }
  ASSERT_EQ(registry.knowledge_sources().size(), cases.size());

  // Instances from the modules find what the static builds find.
  const bb::PlanningTask task = read_example("blocks/domain.pddl", "blocks/sussman.pddl");
  bb::Plan plan(task);
  const bb::StepId mover = *plan.add_primitive_step(action(task, "move"));
  ASSERT_TRUE(plan.add_range(mover, 0, bb::kEndStep, 0));
  const std::vector<std::string> settings = {"prune-unreachable=false"};
  const auto reduce =
      registry.create_knowledge_source(*registry.find_knowledge_source("reduce"), settings);
  EXPECT_EQ(detect_all(*reduce, plan), detect_all(*make_reduce(), plan));
  const ks::Flaw clear_b = flaw(mover, 2);
  EXPECT_EQ(reduce->fixes(plan, clear_b), make_reduce()->fixes(plan, clear_b));
  ASSERT_TRUE(reduce->apply(plan, clear_b, reduce->fixes(plan, clear_b)[0]));
  EXPECT_FALSE(contains(detect_all(*reduce, plan), clear_b));
  const auto linearize =
      registry.create_knowledge_source(*registry.find_knowledge_source("linearize"));
  EXPECT_EQ(detect_all(*linearize, plan), detect_all(*make_linearize(), plan));
}

}  // namespace
}  // namespace ipem::plugins::testing

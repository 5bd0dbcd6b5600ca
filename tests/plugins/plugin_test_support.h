#pragma once
// What the plugin tests share: the project's example tasks, instances of the
// three knowledge sources, name lookups, and detection over all steps or
// split into blocks.

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "blackboard/method_preconditions.h"
#include "blackboard/plan.h"
#include "knowledge_sources/plugin_api.h"
#include "pddl/reader.h"
#include "plugins/expand/expand.h"
#include "plugins/linearize/linearize.h"
#include "plugins/reduce/reduce.h"

namespace ipem::plugins::testing {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;

inline std::filesystem::path example(const std::string& relative) {
  return std::filesystem::path(IPEM_SOURCE_DIR) / "examples" / "domains" / relative;
}

// Reads an example and prepares it as the planner does.
inline bb::PlanningTask read_example(const std::string& domain, const std::string& problem) {
  bb::PlanningTask task = pddl::read_files(example(domain), example(problem));
  blackboard::prepare_hierarchical_task(task);
  return task;
}

inline bb::PlanningTask read_text(std::string_view domain, std::string_view problem) {
  bb::PlanningTask task = pddl::read_strings(domain, problem);
  blackboard::prepare_hierarchical_task(task);
  return task;
}

inline std::unique_ptr<ks::KnowledgeSource> make_source(const ks::KnowledgeSourceInfo& info,
                                                        const ks::KnowledgeSourceFactory& factory,
                                                        const std::vector<std::string>& settings) {
  return factory(ks::OptionValues::parse(info.name, info.options, settings));
}
inline std::unique_ptr<ks::KnowledgeSource> make_reduce(
    const std::vector<std::string>& settings = {}) {
  return make_source(reduce::reduce_info(), reduce::reduce_factory(), settings);
}
inline std::unique_ptr<ks::KnowledgeSource> make_linearize(
    const std::vector<std::string>& settings = {}) {
  return make_source(linearize::linearize_info(), linearize::linearize_factory(), settings);
}
inline std::unique_ptr<ks::KnowledgeSource> make_expand() {
  return make_source(expand::expand_info(), expand::expand_factory(), {});
}

template <typename Table>
std::uint32_t find_named(const bb::Domain& domain, const Table& table, const std::string& name) {
  for (std::uint32_t i = 0; i < table.size(); ++i)
    if (domain.symbols.name(table[i].name) == name) return i;
  throw std::invalid_argument("no such name: " + name);
}
inline bb::ActionId action(const bb::PlanningTask& t, const std::string& name) {
  return find_named(t.domain, t.domain.actions, name);
}
inline bb::PredicateId predicate(const bb::PlanningTask& t, const std::string& name) {
  return find_named(t.domain, t.domain.predicates, name);
}
inline bb::ObjectId object(const bb::PlanningTask& t, const std::string& name) {
  return find_named(t.domain, t.problem.objects, name);
}
inline bb::MethodId method(const bb::PlanningTask& t, const std::string& name) {
  return find_named(t.domain, t.domain.methods, name);
}
inline bb::CompoundTaskId compound(const bb::PlanningTask& t, const std::string& name) {
  return find_named(t.domain, t.domain.tasks, name);
}
inline bb::CwdFactId fact(const bb::Plan& plan, const std::string& predicate_name,
                          const std::vector<std::string>& args) {
  bb::GroundAtom atom{predicate(plan.task(), predicate_name), {}};
  for (const std::string& arg : args) atom.args.push_back(object(plan.task(), arg));
  const std::optional<bb::CwdFactId> id = plan.find_cwd_fact(atom);
  if (!id) throw std::invalid_argument("not in the CWD: " + predicate_name);
  return *id;
}

inline std::vector<ks::Flaw> detect_all(const ks::KnowledgeSource& source, const bb::Plan& plan) {
  std::vector<ks::Flaw> flaws;
  source.detect(plan, {0, static_cast<bb::StepId>(plan.step_count())}, flaws);
  return flaws;
}

// Detection over blocks of `block` step ids, in order, past the last step.
inline std::vector<ks::Flaw> detect_split(const ks::KnowledgeSource& source, const bb::Plan& plan,
                                          bb::StepId block) {
  std::vector<ks::Flaw> flaws;
  for (bb::StepId first = 0; first < plan.step_count() + block; first += block)
    source.detect(plan, {first, first + block}, flaws);
  return flaws;
}

inline ks::Flaw flaw(std::uint32_t a, std::uint32_t b = 0, std::uint32_t c = 0) {
  return ks::Flaw{0, {a, b, c, 0}};
}

inline bool contains(const std::vector<ks::Flaw>& flaws, const ks::Flaw& wanted) {
  for (const ks::Flaw& f : flaws)
    if (f == wanted) return true;
  return false;
}

// The fixes as (kind, data...) for compact comparisons.
using FixSummary = std::vector<std::vector<std::uint32_t>>;
inline FixSummary summarize(const std::vector<ks::Fix>& fixes, std::size_t words = 2) {
  FixSummary out;
  for (const ks::Fix& fix : fixes) {
    std::vector<std::uint32_t> row{fix.kind};
    for (std::size_t i = 0; i < words; ++i) row.push_back(fix.data[i]);
    out.push_back(row);
  }
  return out;
}

}  // namespace ipem::plugins::testing

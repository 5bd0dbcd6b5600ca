#include "scheduler/agenda.h"

#include <stdexcept>
#include <string>

namespace ipem::scheduler {

using knowledge_sources::Fix;
using knowledge_sources::Flaw;
using knowledge_sources::GuardedKnowledgeSource;
using knowledge_sources::PluginFailure;

std::span<const Fix> AgendaTask::fixes() const {
  if (!built_) {
    built_ = true;
    knowledge_sources::FixesOutcome outcome = source_->fixes(agenda_->plan(), flaw_);
    fixes_ = std::move(outcome.fixes);
    failure_ = std::move(outcome.failure);
  }
  return fixes_;
}

Agenda::Agenda(const blackboard::Plan& plan, std::span<const Flaw> flaws,
               std::span<const GuardedKnowledgeSource* const> sources_by_index)
    : plan_(&plan) {
  tasks_.reserve(flaws.size());
  for (const Flaw& flaw : flaws) {
    if (flaw.source >= sources_by_index.size() || sources_by_index[flaw.source] == nullptr)
      throw std::logic_error("a flaw names knowledge source " + std::to_string(flaw.source) +
                             ", which the scheduler does not run");
    tasks_.emplace_back(*this, *sources_by_index[flaw.source], flaw);
  }
  entries_.reserve(tasks_.size());
  for (const AgendaTask& task : tasks_) entries_.push_back(&task);
}

std::vector<PluginFailure> Agenda::fix_failures() const {
  std::vector<PluginFailure> out;
  for (const AgendaTask& task : tasks_)
    if (task.failure()) out.push_back(*task.failure());
  return out;
}

}  // namespace ipem::scheduler

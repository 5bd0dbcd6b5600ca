#pragma once
// The agenda of paper section 3.4: the tasks (a flaw with its fixes) of the
// current partial plan. Built from one deterministic detection pass; each
// task's fixes are asked of its knowledge source only when a strategy or
// the control loop first needs them, and kept for the rest of the cycle.

#include <cstddef>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "blackboard/plan.h"
#include "knowledge_sources/guard.h"
#include "knowledge_sources/strategy.h"

namespace ipem::scheduler {

class Agenda;

// One task. Valid while its Agenda lives and the plan is unchanged.
class AgendaTask final : public knowledge_sources::AgendaEntry {
 public:
  AgendaTask(const Agenda& agenda, const knowledge_sources::GuardedKnowledgeSource& source,
             knowledge_sources::Flaw flaw)
      : agenda_(&agenda), source_(&source), flaw_(flaw) {}

  const knowledge_sources::Flaw& flaw() const override { return flaw_; }
  std::string_view flaw_class() const override { return source_->info().flaw_class; }
  // Builds the fixes on the first call; a knowledge source that fails gives
  // no fixes and its failure is kept (failure()).
  std::span<const knowledge_sources::Fix> fixes() const override;

  const knowledge_sources::GuardedKnowledgeSource& source() const { return *source_; }
  const std::optional<knowledge_sources::PluginFailure>& failure() const { return failure_; }

 private:
  const Agenda* agenda_;
  const knowledge_sources::GuardedKnowledgeSource* source_;
  knowledge_sources::Flaw flaw_;
  mutable bool built_ = false;
  mutable std::vector<knowledge_sources::Fix> fixes_;
  mutable std::optional<knowledge_sources::PluginFailure> failure_;
};

class Agenda {
 public:
  // `flaws` in detection order; `source_of(flaw.source)` is the guarded
  // source that found each. The plan must outlive the agenda unchanged.
  Agenda(const blackboard::Plan& plan, std::span<const knowledge_sources::Flaw> flaws,
         std::span<const knowledge_sources::GuardedKnowledgeSource* const> sources_by_index);
  Agenda(const Agenda&) = delete;
  Agenda& operator=(const Agenda&) = delete;

  const blackboard::Plan& plan() const { return *plan_; }
  std::size_t size() const { return tasks_.size(); }
  bool empty() const { return tasks_.empty(); }
  const AgendaTask& operator[](std::size_t i) const { return tasks_[i]; }
  // The tasks as the strategy interface takes them.
  std::span<const knowledge_sources::AgendaEntry* const> entries() const { return entries_; }

  // Failures of the fixes() calls made so far, in agenda order.
  std::vector<knowledge_sources::PluginFailure> fix_failures() const;

 private:
  const blackboard::Plan* plan_;
  std::vector<AgendaTask> tasks_;
  std::vector<const knowledge_sources::AgendaEntry*> entries_;
};

}  // namespace ipem::scheduler

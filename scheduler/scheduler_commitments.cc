// The scheduler's interface to an executive (scheduler/executive.h):
// stopping before commitments, committing them, rebasing the search on a
// plan the world changed, and the path of decisions to the current plan.

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "scheduler/scheduler.h"

namespace ipem::scheduler {

using knowledge_sources::Fix;
using knowledge_sources::SearchRegime;

bool Scheduler::pause_before(const AgendaTask& task, const std::vector<Fix>& fixes) {
  if (!options_.pause_at_commitments || fixes.empty() || fixes.front().backtrackable) return false;
  const std::uint32_t source = position_of(task);
  pending_ = PendingCommitment{source, task.flaw(), fixes.front(),
                               record_of(source, task.flaw(), fixes.front(),
                                         sources_[source].describe(*plan_, task.flaw()))};
  finish(RunStatus::kCommitment,
         "a commitment waits: " + pending_->record.flaw_class + " " + pending_->record.flaw);
  return true;
}

RunStatus Scheduler::commit() {
  if (!pending_) throw std::logic_error("Scheduler::commit without a pending commitment");
  const PendingCommitment pending = std::move(*pending_);
  pending_.reset();
  status_ = RunStatus::kRunning;
  const std::size_t before = plan_->mark();
  if (!apply(pending.source, pending.flaw, pending.fix)) {
    if (status_ == RunStatus::kStopped) return status_;
    return finish(RunStatus::kNoSolution,
                  "the commitment no longer applies: " + pending.record.flaw_class + " " +
                      pending.record.flaw);
  }
  report(pending.source, pending.flaw, pending.fix);
  if (settings_.regime == SearchRegime::kDepthFirst) {
    Decision decision{pending.source, pending.flaw, {pending.fix},      1, before, true,
                      plan_->mark(),  false,        pending.record.flaw};
    decisions_.push_back(std::move(decision));
  } else {
    const auto node = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back(Node{current_, nodes_[current_].depth + 1, pending.source, pending.flaw,
                          pending.fix, plan_->mark(), pending.record.flaw});
    current_ = root_ = node;
    open_ = {};
    open_.push(OpenEntry{0, node});
  }
  return status_;
}

void Scheduler::rebase(std::size_t changes_from) {
  pending_.reset();
  if (status_ != RunStatus::kStopped) status_ = RunStatus::kRunning;
  status_message_.clear();
  if (settings_.regime == SearchRegime::kDepthFirst) {
    decisions_.push_back(Decision{0, {}, {}, 0, changes_from, true, plan_->mark(), true, {}});
    return;
  }
  // The other open plans were made against the world before the change;
  // replaying their fixes on the changed plan would not rebuild them.
  nodes_.clear();
  nodes_.push_back(Node{kNoNode, 0, 0, {}, {}, plan_->mark(), {}});
  current_ = root_ = 0;
  open_ = {};
  open_.push(OpenEntry{0, 0});
}

std::vector<DecisionRecord> Scheduler::path() const {
  std::vector<DecisionRecord> out;
  if (settings_.regime == SearchRegime::kDepthFirst) {
    std::size_t first = decisions_.size();
    while (first > 0 && !decisions_[first - 1].committed) --first;
    for (std::size_t i = first; i < decisions_.size(); ++i) {
      const Decision& decision = decisions_[i];
      out.push_back(record_of(decision.source, decision.flaw, decision.fixes[decision.next - 1],
                              decision.description));
    }
    return out;
  }
  for (std::uint32_t node = current_; node != root_ && node != kNoNode; node = nodes_[node].parent)
    out.push_back(record_of(nodes_[node].source, nodes_[node].flaw, nodes_[node].fix,
                            nodes_[node].description));
  std::reverse(out.begin(), out.end());
  return out;
}

}  // namespace ipem::scheduler

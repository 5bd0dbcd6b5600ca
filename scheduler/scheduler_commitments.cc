// The scheduler's interface to an executive (scheduler/executive.h):
// stopping before commitments, committing them, rebasing the search on a
// plan the world changed, and the path of decisions to the current plan.

#include <algorithm>
#include <exception>
#include <stdexcept>
#include <string>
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
    open_at_root(node);
  }
  tell_new_root(knowledge_sources::RootChange::kCommitment);
  return status_;
}

void Scheduler::open_at_root(std::uint32_t node) {
  open_ = {};
  open_.push(OpenEntry{0, node, !settings_.deferred_evaluation});
}

void Scheduler::rebase(std::size_t changes_from) {
  last_rebase_kept_tree_ = false;
  if (status_ != RunStatus::kStopped && settings_.regime == SearchRegime::kBestFirst &&
      keep_tree_after(changes_from)) {
    last_rebase_kept_tree_ = true;
    tell_new_root(knowledge_sources::RootChange::kWorldChange);
    return;
  }
  pending_.reset();
  if (status_ != RunStatus::kStopped) status_ = RunStatus::kRunning;
  status_message_.clear();
  current_flaws_node_ = kNoNode;
  if (settings_.regime == SearchRegime::kDepthFirst) {
    decisions_.push_back(Decision{0, {}, {}, 0, changes_from, true, plan_->mark(), true, {}});
    tell_new_root(knowledge_sources::RootChange::kWorldChange);
    return;
  }
  // The other open plans were made against the world before the change;
  // replaying their fixes on the changed plan would not rebuild them.
  nodes_.clear();
  nodes_.push_back(Node{kNoNode, 0, 0, {}, {}, plan_->mark(), {}});
  current_ = root_ = 0;
  open_at_root(0);
  world_moved_under_tree_ = false;
  tell_new_root(knowledge_sources::RootChange::kWorldChange);
}

void Scheduler::remember_current_flaws(const Agenda& agenda) {
  current_flaws_.clear();
  for (std::size_t i = 0; i < agenda.size(); ++i) current_flaws_.push_back(agenda[i].flaw());
  current_flaws_node_ = current_;
}

bool Scheduler::keep_tree_after(std::size_t changes_from) {
  if (current_flaws_node_ != current_ || changes_from > plan_->mark()) return false;
  // World events only, and what they were, to post them again at the root.
  struct WorldChange {
    blackboard::EventKind kind;
    blackboard::GroundAtom atom;
    blackboard::StepId step = blackboard::kNoStep;
    blackboard::StepState state = blackboard::StepState::kUnexecuted;
    blackboard::VarId ivar = 0;
  };
  std::vector<WorldChange> changes;
  const std::vector<blackboard::Event>& events = plan_->events();
  for (std::size_t i = changes_from; i < events.size(); ++i) {
    const blackboard::Event& event = events[i];
    switch (event.kind) {
      case blackboard::EventKind::kCwdFactAdded:
      case blackboard::EventKind::kCwdFactRemoved:
        changes.push_back({event.kind, plan_->cwd_fact(event.fact)});
        break;
      case blackboard::EventKind::kStepStateChanged:
        changes.push_back({event.kind, {}, event.step, event.new_state});
        break;
      case blackboard::EventKind::kIvarSettled:
        changes.push_back({event.kind, {}, blackboard::kNoStep, {}, event.lhs});
        break;
      default:
        return false;
    }
  }
  // Breaks nothing: the current plan's flaws are what they were.
  DetectionResult detected = detector_.detect(*plan_, source_list_);
  if (!detected.failures.empty() || detected.flaws != current_flaws_) return false;

  // Move the change under the tree: undo it with the path from the root,
  // post it at the root, replay the path.
  std::vector<std::uint32_t> path;
  for (std::uint32_t node = current_; node != root_; node = nodes_[node].parent)
    path.push_back(node);
  const auto post = [&] {
    for (const WorldChange& change : changes) {
      bool done = false;
      switch (change.kind) {
        case blackboard::EventKind::kCwdFactAdded:
          done = plan_->add_cwd_fact(change.atom).has_value();
          break;
        case blackboard::EventKind::kCwdFactRemoved:
          done = plan_->remove_cwd_fact(change.atom);
          break;
        case blackboard::EventKind::kStepStateChanged:
          done = plan_->set_step_state(change.step, change.state);
          break;
        default:
          done = plan_->settle_ivar(change.ivar);
          break;
      }
      if (!done) return false;
    }
    return true;
  };
  const auto replay_path = [&] {
    for (auto it = path.rbegin(); it != path.rend(); ++it) {
      Node& node = nodes_[*it];
      if (sources_[node.source].apply(*plan_, node.flaw, node.fix).status !=
          knowledge_sources::ApplyStatus::kApplied)
        return false;
      node.mark = plan_->mark();
    }
    return true;
  };
  const std::size_t root_mark = nodes_[root_].mark;
  plan_->undo_to(root_mark);
  if (post()) {
    const std::size_t changed_root_mark = plan_->mark();
    if (replay_path()) {
      nodes_[root_].mark = changed_root_mark;
      world_moved_under_tree_ = true;
      return true;
    }
  }
  // It did not go through at the root: rebuild the plan as it was (undo
  // is exact and fixes replay deterministically), with the change on top,
  // and let rebase drop the tree.
  plan_->undo_to(root_mark);
  replay_path();
  post();
  return false;
}

void Scheduler::tell_new_root(knowledge_sources::RootChange change) {
  try {
    strategy_.strategy->new_root(*plan_, change);
  } catch (const std::exception& e) {
    strategy_failed("new_root", e.what());
  } catch (...) {
    strategy_failed("new_root", "an exception that is not a std::exception");
  }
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

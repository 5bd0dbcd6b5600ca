// The plan's event log: recording, exact undo and delivery to subscribers.
#include <stdexcept>

#include "blackboard/plan.h"

namespace ipem::blackboard {

Plan::UndoRecord Plan::begin_record() const {
  UndoRecord undo;
  undo.order_mark = order_.mark();
  undo.binding_mark = bindings_.mark();
  undo.constraint_count = constraints_.size();
  return undo;
}

void Plan::record(const Event& event, UndoRecord undo) {
  if (is_world_event(event)) ++world_epoch_;
  events_.push_back(event);
  undo_.push_back(std::move(undo));
  notify(event, false);
}

void Plan::undo_to(std::size_t mark) {
  if (mark > events_.size()) throw std::out_of_range("Plan::undo_to: mark is in the future");
  while (events_.size() > mark) {
    const Event event = events_.back();
    UndoRecord undo = std::move(undo_.back());
    events_.pop_back();
    undo_.pop_back();
    revert(event, undo);
    if (is_world_event(event)) --world_epoch_;
    notify(event, true);
  }
}

// Undo is LIFO, so whatever an event appended is at the back of its list
// again when the event is reverted.
void Plan::revert(const Event& event, UndoRecord& undo) {
  switch (event.kind) {
    case EventKind::kStepAdded:
      steps_.pop_back();
      break;
    case EventKind::kStepRemoved:
      steps_[event.step].alive = true;
      break;
    case EventKind::kOrderAdded:
    case EventKind::kOrderRemoved:
    case EventKind::kBindingAdded:
    case EventKind::kSeparationAdded:
    case EventKind::kVariableAdded:
    case EventKind::kIvarSettled:
      break;  // the marks below restore them
    case EventKind::kBindingsWithdrawn:
      for (std::uint32_t i : undo.withdrawn) constraints_[i].live = true;
      break;
    case EventKind::kRangeAdded: {
      const Range& range = ranges_.back().range;
      steps_[range.producer].produced.pop_back();
      steps_[range.consumer].consumed.pop_back();
      if (range.producer == kBeginStep && range.effect != kClosedWorldEffect)
        cwd_[range.effect].ranges.pop_back();
      ranges_.pop_back();
      break;
    }
    case EventKind::kRangeRemoved: {
      const Range& range = ranges_[event.range].range;
      auto restore = [&](std::vector<RangeId>& list, std::uint32_t position) {
        list.insert(list.begin() + position, event.range);
      };
      restore(steps_[range.producer].produced, undo.producer_position);
      restore(steps_[range.consumer].consumed, undo.consumer_position);
      if (range.producer == kBeginStep && range.effect != kClosedWorldEffect)
        restore(cwd_[range.effect].ranges, undo.fact_position);
      ranges_[event.range].alive = true;
      break;
    }
    case EventKind::kCwdFactAdded:
      cwd_index_.erase(cwd_.back().atom);
      begin_effects_.pop_back();
      cwd_.pop_back();
      break;
    case EventKind::kCwdFactRemoved:
      cwd_[event.fact].alive = true;
      cwd_index_.emplace(cwd_[event.fact].atom, event.fact);
      break;
    case EventKind::kStepStateChanged:
      steps_[event.step].state = event.old_state;
      if (event.new_state == StepState::kExecuting) steps_[event.step].started_at = 0;
      break;
    case EventKind::kRangeKept:
      ranges_[event.range].news_after = undo.news_after;
      break;
    case EventKind::kStepExpanded: {
      StepRecord& compound = steps_[event.step];
      for (StepId child : compound.children) steps_[child].parent = kNoStep;
      compound.children.clear();
      compound.method = 0;
      compound.expanded = false;
      compound.alive = true;
      break;
    }
  }
  rollback(undo);
}

void Plan::notify(const Event& event, bool undone) {
  // A listener may subscribe or unsubscribe while we iterate: the deque keeps
  // references stable, newcomers wait for the next event, and removals are
  // only flagged until the outermost dispatch ends.
  struct DepthGuard {
    Plan& plan;
    explicit DepthGuard(Plan& p) : plan(p) { ++plan.dispatch_depth_; }
    ~DepthGuard() {
      if (--plan.dispatch_depth_ == 0)
        std::erase_if(plan.subscriptions_, [](const Subscription& s) { return !s.active; });
    }
    DepthGuard(const DepthGuard&) = delete;
    DepthGuard& operator=(const DepthGuard&) = delete;
  };
  if (subscriptions_.empty()) return;
  const Event delivered = event;  // the log may change under a misbehaving listener
  DepthGuard guard(*this);
  const std::size_t count = subscriptions_.size();
  for (std::size_t i = 0; i < count; ++i) {
    Subscription& subscription = subscriptions_[i];
    if (subscription.active && mask_contains(subscription.kinds, delivered.kind))
      subscription.listener(delivered, undone);
  }
}

Plan::SubscriptionId Plan::subscribe(EventMask kinds, Listener listener) {
  const SubscriptionId id = next_subscription_++;
  subscriptions_.push_back({id, kinds, std::move(listener), true});
  return id;
}

bool Plan::unsubscribe(SubscriptionId id) {
  for (auto it = subscriptions_.begin(); it != subscriptions_.end(); ++it) {
    if (it->id != id || !it->active) continue;
    if (dispatch_depth_ > 0) {
      it->active = false;
    } else {
      subscriptions_.erase(it);
    }
    return true;
  }
  return false;
}

}  // namespace ipem::blackboard

// Plan::changes_since: the net changes of a stretch of the event log, read
// from the log itself, the order graph's word log and the codesignation
// classes as they are now (plan_changes.h).
#include <algorithm>
#include <stdexcept>
#include <utility>

#include "blackboard/plan.h"

namespace ipem::blackboard {

void IdSet::insert(std::uint32_t id) {
  if (id / 64 >= bits_.size()) bits_.resize(id / 64 + 1, 0);
  std::uint64_t& word = bits_[id / 64];
  const std::uint64_t bit = std::uint64_t{1} << (id % 64);
  if ((word & bit) != 0) return;
  word |= bit;
  ids_.push_back(id);
}

void IdSet::sort() { std::sort(ids_.begin(), ids_.end()); }

namespace {

bool word_before(const OrderGraph::WordDiff& diff, bool successors, StepId node,
                 std::uint32_t word) {
  if (diff.successors != successors) return diff.successors;  // successors first
  if (diff.node != node) return diff.node < node;
  return diff.word < word;
}

template <typename Id>
void sort_unique(std::vector<Id>& ids) {
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
}

}  // namespace

bool PlanChanges::order_changed(StepId a, StepId b) const {
  // a < b is bit b of a's successor row, b < a bit a of b's.
  for (const auto& [from, to] : {std::pair{a, b}, std::pair{b, a}}) {
    const auto word = static_cast<std::uint32_t>(to / 64);
    const auto it = std::lower_bound(
        order_words_.begin(), order_words_.end(), 0,
        [&](const OrderGraph::WordDiff& diff, int) { return word_before(diff, true, from, word); });
    if (it != order_words_.end() && it->successors && it->node == from && it->word == word &&
        (((it->before ^ it->now) >> (to % 64)) & 1) != 0)
      return true;
  }
  return false;
}

bool PlanChanges::predecessors_changed(StepId step) const {
  const auto it = std::lower_bound(
      order_words_.begin(), order_words_.end(), 0,
      [&](const OrderGraph::WordDiff& diff, int) { return word_before(diff, false, step, 0); });
  return it != order_words_.end() && !it->successors && it->node == step;
}

PlanChanges Plan::changes_since(std::size_t mark) const {
  if (mark > events_.size()) throw std::out_of_range("Plan::changes_since: mark is in the future");
  PlanChanges changes;
  changes.from_ = mark;
  changes.to_ = events_.size();
  changes.events_.assign(events_.begin() + static_cast<std::ptrdiff_t>(mark), events_.end());
  const std::size_t steps = steps_.size();
  const std::size_t nodes = bindings_.node_count();
  changes.changed_steps_ = IdSet(steps);
  changes.ordered_steps_ = IdSet(steps);
  changes.unordered_steps_ = IdSet(steps);
  changes.regrouped_nodes_ = IdSet(nodes);
  changes.regrouped_steps_ = IdSet(steps);
  changes.rebound_nodes_ = IdSet(nodes);
  changes.rebound_steps_ = IdSet(steps);
  changes.touched_steps_ = IdSet(steps);
  if (mark == events_.size()) return changes;

  // The nodes whose classes an event may have regrouped (whole classes, as
  // they are now, or single nodes: the side of a union that changed), and
  // those whose other answers (domains, separations, Ivars) it may have
  // changed.
  std::vector<VarId> regroup;
  std::vector<VarId> joined;
  std::vector<VarId> rebind;
  std::vector<ConstraintOwner> withdrawn;
  const auto trail_end = [&](std::size_t event) {
    return event + 1 < events_.size() ? undo_[event + 1].binding_mark : bindings_.mark();
  };
  // The trail tells the sides of each union apart unless a withdraw has
  // rebuilt the classes since the mark; then whole classes count.
  const bool sides_known = !bindings_.withdrawn_since(undo_[mark].binding_mark);
  for (std::size_t i = mark; i < events_.size(); ++i) {
    const Event& event = events_[i];
    changes.kinds_ |= event_mask(event.kind);
    switch (event.kind) {
      case EventKind::kStepAdded: {
        changes.changed_steps_.insert(event.step);
        // Its arguments are new nodes; the bindings it posted changed the
        // classes they joined as append_joined_members says.
        const std::vector<VarId>& args = steps_[event.step].args;
        if (sides_known) {
          bindings_.append_joined_members(undo_[i].binding_mark, trail_end(i), joined);
          joined.insert(joined.end(), args.begin(), args.end());
        } else {
          regroup.insert(regroup.end(), args.begin(), args.end());
        }
        break;
      }
      case EventKind::kStepRemoved:
      case EventKind::kStepStateChanged:
        changes.changed_steps_.insert(event.step);
        break;
      case EventKind::kStepExpanded:
        changes.changed_steps_.insert(event.step);
        for (StepId child : steps_[event.step].children) changes.changed_steps_.insert(child);
        break;
      case EventKind::kOrderAdded:
      case EventKind::kOrderRemoved:
        changes.touched_steps_.insert(event.step);
        changes.touched_steps_.insert(event.other_step);
        break;
      case EventKind::kBindingAdded: {
        // add_range posts its codesignations even between nodes that
        // already codesignate; those join nothing.
        const std::size_t end = trail_end(i);
        if (sides_known) {
          bindings_.append_joined_members(undo_[i].binding_mark, end, joined);
        } else if (bindings_.joined_classes(undo_[i].binding_mark, end)) {
          regroup.push_back(event.lhs);
          regroup.push_back(event.rhs);
        }
        break;
      }
      case EventKind::kSeparationAdded:
        rebind.push_back(event.lhs);
        rebind.push_back(event.rhs);
        break;
      case EventKind::kBindingsWithdrawn:
        withdrawn.push_back(event.owner);
        break;
      case EventKind::kRangeAdded:
        changes.added_ranges_.push_back(event.range);
        break;
      case EventKind::kRangeRemoved:
        changes.removed_ranges_.push_back(event.range);
        break;
      case EventKind::kRangeKept:
        // What is news to it changed as if it had been made again.
        changes.added_ranges_.push_back(event.range);
        break;
      case EventKind::kCwdFactAdded:
        changes.added_facts_.push_back(event.fact);
        break;
      case EventKind::kCwdFactRemoved:
        changes.removed_facts_.push_back(event.fact);
        break;
      case EventKind::kVariableAdded:
        break;  // a class of its own, which nothing refers to yet
      case EventKind::kIvarSettled:
        rebind.push_back(event.lhs);
        break;
    }
  }
  sort_unique(withdrawn);
  if (!withdrawn.empty())
    for (const Constraint& constraint : constraints_)
      if (!constraint.live &&
          std::binary_search(withdrawn.begin(), withdrawn.end(), constraint.owner)) {
        std::vector<VarId>& ends = constraint.equal ? regroup : rebind;
        ends.push_back(constraint.lhs);
        ends.push_back(constraint.rhs);
      }

  // Whole classes as they are now: a node that joined or left a class since
  // the mark is in the class of one of the nodes named (plan_changes.h).
  IdSet roots(nodes);
  std::vector<VarId> changed;  // every node counted so far, for its partners
  const auto add_class = [&](VarId node, IdSet* regrouped) {
    const VarId root = bindings_.find(node);
    if (roots.contains(root)) return;
    roots.insert(root);
    const std::size_t first = changed.size();
    bindings_.append_class_members(root, changed);
    for (std::size_t m = first; m < changed.size(); ++m) {
      changes.rebound_nodes_.insert(changed[m]);
      if (regrouped != nullptr) regrouped->insert(changed[m]);
    }
  };
  for (VarId node : regroup)
    if (node < nodes) add_class(node, &changes.regrouped_nodes_);
  for (VarId node : joined)
    if (node < nodes) {
      changes.rebound_nodes_.insert(node);
      changes.regrouped_nodes_.insert(node);
      changed.push_back(node);
    }
  for (VarId node : rebind)
    if (node < nodes) add_class(node, nullptr);
  // A class separated from a changed node may have lost an object of its
  // domain; and whether an unbound class may take a constant depends on
  // whether each class separated from it keeps another object, so the
  // unbound classes separated from those are reached too. A class bound to
  // a constant has that object alone, and its answers read its partners
  // only to see that they keep an object other than its constant, which a
  // partner always does: the reach stops there.
  std::vector<VarId> partners;
  std::size_t from = 0;
  for (int hop = 0; hop < 2; ++hop) {
    const std::size_t to = changed.size();
    partners.clear();
    for (std::size_t i = from; i < to; ++i)
      bindings_.append_own_separated_roots(changed[i], partners);
    for (VarId root : partners)
      if (!bindings_.value(root)) add_class(root, nullptr);
    from = to;
  }
  const auto steps_of = [&](const IdSet& of, IdSet& out) {
    for (VarId node : of.ids()) {
      if (node < bindings_.object_count()) continue;
      const StepId step = variables_[node - bindings_.object_count()].step;
      if (step != kNoStep) out.insert(step);
    }
  };
  steps_of(changes.regrouped_nodes_, changes.regrouped_steps_);
  steps_of(changes.rebound_nodes_, changes.rebound_steps_);

  // Both ends of a pair that changed have a word that changed: the first's
  // successor row, the second's predecessor row.
  changes.order_words_ = order_.changes_since(undo_[mark].order_mark);
  for (const OrderGraph::WordDiff& diff : changes.order_words_) {
    if (diff.node >= steps) continue;
    if ((diff.now & ~diff.before) != 0) changes.ordered_steps_.insert(diff.node);
    if ((diff.before & ~diff.now) != 0) changes.unordered_steps_.insert(diff.node);
  }

  sort_unique(changes.added_ranges_);
  sort_unique(changes.removed_ranges_);
  sort_unique(changes.added_facts_);
  sort_unique(changes.removed_facts_);

  IdSet& touched = changes.touched_steps_;
  for (const IdSet* set : {&changes.changed_steps_, &changes.ordered_steps_,
                           &changes.unordered_steps_, &changes.rebound_steps_})
    for (StepId step : set->ids()) touched.insert(step);
  for (const std::vector<RangeId>* list : {&changes.added_ranges_, &changes.removed_ranges_})
    for (RangeId r : *list) {
      touched.insert(ranges_[r].range.producer);
      touched.insert(ranges_[r].range.consumer);
    }
  if (!changes.added_facts_.empty() || !changes.removed_facts_.empty()) {
    touched.insert(kBeginStep);
    std::vector<PredicateId> added_predicates;
    for (CwdFactId fact : changes.added_facts_) {
      added_predicates.push_back(cwd_[fact].atom.predicate);
      for (RangeId r : cwd_[fact].ranges) touched.insert(ranges_[r].range.consumer);
    }
    for (CwdFactId fact : changes.removed_facts_)
      for (RangeId r : cwd_[fact].ranges) touched.insert(ranges_[r].range.consumer);
    sort_unique(added_predicates);
    // A fact added may be the atom a closed-world range relies on being
    // absent.
    for (RangeId r : steps_[kBeginStep].produced)
      if (closed_world(r) && std::binary_search(added_predicates.begin(), added_predicates.end(),
                                                consumed_literal(r).predicate))
        touched.insert(ranges_[r].range.consumer);
  }

  for (IdSet* set : {&changes.changed_steps_, &changes.ordered_steps_, &changes.unordered_steps_,
                     &changes.regrouped_nodes_, &changes.regrouped_steps_, &changes.rebound_nodes_,
                     &changes.rebound_steps_, &changes.touched_steps_})
    set->sort();
  return changes;
}

}  // namespace ipem::blackboard

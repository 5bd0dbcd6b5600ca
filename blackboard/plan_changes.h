#pragma once
// What a stretch of a plan's event log changed, in the terms a knowledge
// source needs to tell at which steps its flaws can have changed
// (KnowledgeSource::affected_anchors, docs/plugins.md): the steps, ranges
// and CWD facts the events name, the steps whose orders changed in the
// transitive closure (not only the two ends of an explicit edge), and the
// codesignation nodes whose answers may have changed, whole classes at a
// time. Plan::changes_since(mark) makes one.
//
// Everything is net over the stretch and read in the plan as it is at its
// end: a range added and removed again within it is in both lists, an order
// added and removed again changes nothing. Over-approximations are safe for
// the reader (it detects a few steps too many), never under-approximations.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "blackboard/codesignation.h"
#include "blackboard/events.h"
#include "blackboard/ordering.h"
#include "blackboard/plan_types.h"

namespace ipem::blackboard {

// A set of dense ids (steps or codesignation nodes): ascending, with O(1)
// membership.
class IdSet {
 public:
  IdSet() = default;
  explicit IdSet(std::size_t universe) : bits_((universe + 63) / 64, 0) {}

  bool contains(std::uint32_t id) const {
    return id / 64 < bits_.size() && ((bits_[id / 64] >> (id % 64)) & 1) != 0;
  }
  // Ascending.
  std::span<const std::uint32_t> ids() const { return ids_; }
  bool empty() const { return ids_.empty(); }
  std::size_t size() const { return ids_.size(); }

  // Builders (Plan::changes_since): insert, then sort once.
  void insert(std::uint32_t id);
  void sort();

 private:
  std::vector<std::uint32_t> ids_;
  std::vector<std::uint64_t> bits_;
};

class PlanChanges {
 public:
  PlanChanges() = default;

  // The stretch [from(), to()) of the plan's event log, oldest first.
  std::size_t from() const { return from_; }
  std::size_t to() const { return to_; }
  std::span<const Event> events() const { return events_; }
  EventMask kinds() const { return kinds_; }

  // The steps an event changed themselves: added, removed, state changed,
  // expanded (a compound, and its children, whose parent it became). Plan's
  // alive(), kind() and state() tell what they are now.
  const IdSet& changed_steps() const { return changed_steps_; }
  // Ranges added and removed, ascending; Plan::range_alive says which are
  // alive now, Plan::range works for both. A kept range (RangeKept: what is
  // news to it moved on, Plan::range_news_after) counts as added.
  std::span<const RangeId> added_ranges() const { return added_ranges_; }
  std::span<const RangeId> removed_ranges() const { return removed_ranges_; }
  // Steps necessarily before or after some step they were not ordered with
  // before the stretch (both ends of every pair that became ordered, through
  // the closure: an order P < C also orders P's predecessors with C's
  // successors), and steps that lost such an order (an edge removed, a step
  // in between excised or expanded).
  const IdSet& ordered_steps() const { return ordered_steps_; }
  const IdSet& unordered_steps() const { return unordered_steps_; }
  // Whether `a` and `b` are ordered (either way) now and were not before the
  // stretch, or were and are not; and whether the steps necessarily before
  // `step` are others than they were. O(log) in the words changed.
  bool order_changed(StepId a, StepId b) const;
  bool predecessors_changed(StepId step) const;
  // Codesignation nodes whose class may hold other nodes now
  // (necessarily_codesignate, value, find may answer otherwise): the members
  // of the classes, as they are now, that each codesignation joining two
  // classes changed (Codesignation::append_joined_members: both sides, or
  // only the unbound side of a union under a class already bound to a
  // constant), every member of the classes of each withdrawn constraint,
  // and each step added's arguments (with what their bindings joined). A
  // pair of nodes whose answer changed has at least one node here, so a
  // source asks about both sides of what it compares. And the steps with
  // such an argument (a step's literals are its arguments and the objects'
  // own nodes).
  const IdSet& regrouped_nodes() const { return regrouped_nodes_; }
  const IdSet& regrouped_steps() const { return regrouped_steps_; }
  // Nodes for which any codesignation answer may differ (possibly_codesignate,
  // domain, can_denote, is_ivar, separated), in the same sense: the
  // regrouped ones, the classes of separations posted or withdrawn and of
  // Ivars settled, and the classes not bound to a constant that are
  // separated from any of these, and from those in turn (a class that gains
  // a constant takes that object from the domains of the classes separated
  // from it, and whether a class may take a constant depends on whether
  // its partners keep another object; a bound class keeps its one object
  // and reads its partners only for that, so the reach stops there). And
  // their steps.
  const IdSet& rebound_nodes() const { return rebound_nodes_; }
  const IdSet& rebound_steps() const { return rebound_steps_; }
  // CWD slots added and removed, ascending.
  std::span<const CwdFactId> added_facts() const { return added_facts_; }
  std::span<const CwdFactId> removed_facts() const { return removed_facts_; }
  // Every step any of the above names: the changed, ordered, unordered and
  // rebound steps, both ends of every added or removed range and explicit
  // order, BEGIN and the consumers of the ranges from changed CWD facts
  // (closed-world ranges whose predicate a fact added has, too). A source
  // whose flaw at a step depends only on that step's own record, ranges,
  // orders and bindings may take these as its anchors.
  const IdSet& touched_steps() const { return touched_steps_; }

 private:
  friend class Plan;

  std::size_t from_ = 0;
  std::size_t to_ = 0;
  std::vector<Event> events_;
  EventMask kinds_ = kNoEvents;
  IdSet changed_steps_;
  std::vector<RangeId> added_ranges_;
  std::vector<RangeId> removed_ranges_;
  IdSet ordered_steps_;
  IdSet unordered_steps_;
  std::vector<OrderGraph::WordDiff> order_words_;  // as OrderGraph::changes_since orders them
  IdSet regrouped_nodes_;
  IdSet regrouped_steps_;
  IdSet rebound_nodes_;
  IdSet rebound_steps_;
  std::vector<CwdFactId> added_facts_;
  std::vector<CwdFactId> removed_facts_;
  IdSet touched_steps_;
};

}  // namespace ipem::blackboard

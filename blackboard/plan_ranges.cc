// Protection ranges and the CWD that BEGIN's ranges protect.
#include <algorithm>

#include "blackboard/plan.h"

namespace ipem::blackboard {
namespace {

std::uint32_t erase_at(std::vector<RangeId>& list, RangeId range) {
  const auto it = std::find(list.begin(), list.end(), range);
  const auto position = static_cast<std::uint32_t>(it - list.begin());
  list.erase(it);
  return position;
}

}  // namespace

bool Plan::range_literals_match(StepId producer, std::uint32_t effect, StepId consumer,
                                std::uint32_t precondition) const {
  if (producer == kBeginStep ? !cwd_fact_alive(effect) : effect >= effects(producer).size())
    return false;
  if (precondition >= preconditions(consumer).size()) return false;
  const PlanLiteral& supplied = effects(producer)[effect];
  const PlanLiteral& needed = preconditions(consumer)[precondition];
  return supplied.predicate == needed.predicate && supplied.positive == needed.positive &&
         supplied.args.size() == needed.args.size();
}

std::optional<RangeId> Plan::add_range(StepId producer, std::uint32_t effect, StepId consumer,
                                       std::uint32_t precondition) {
  if (!alive(producer) || !alive(consumer) || producer == consumer || producer == kEndStep ||
      consumer == kBeginStep)
    return std::nullopt;
  if (!range_literals_match(producer, effect, consumer, precondition)) return std::nullopt;
  const auto id = static_cast<RangeId>(ranges_.size());
  const PlanLiteral supplied = effects(producer)[effect];
  const PlanLiteral needed = preconditions(consumer)[precondition];
  // An explicit edge even when the order is implied: the range must keep it
  // when an intermediate step is excised (remove_order refuses to take it).
  const bool needs_order = !order_.has_edge(producer, consumer);

  // Try everything first so that a failure records no event at all; the
  // replay below then cannot fail.
  {
    const UndoRecord probe = begin_record();
    bool consistent = !needs_order || order_.add_edge(producer, consumer);
    for (std::size_t i = 0; consistent && i < supplied.args.size(); ++i)
      consistent = supplied.args[i] == needed.args[i] ||
                   post_binding(true, supplied.args[i], needed.args[i], range_owner(id));
    rollback(probe);
    if (!consistent) return std::nullopt;
  }
  if (needs_order) add_order(producer, consumer);
  // Posted even when the nodes already codesignate: the range must keep
  // them together if whoever joined them withdraws.
  for (std::size_t i = 0; i < supplied.args.size(); ++i)
    if (supplied.args[i] != needed.args[i])
      codesignate(supplied.args[i], needed.args[i], range_owner(id));

  UndoRecord undo = begin_record();
  // Positions are those right after the event, set before it is recorded so
  // that listeners see the plan whole.
  const std::size_t made_at = events_.size() + 1;
  ranges_.push_back({{id, producer, effect, consumer, precondition},
                     true,
                     static_cast<CwdFactId>(cwd_.size()),
                     world_epoch_,
                     made_at,
                     made_at});
  steps_[producer].produced.push_back(id);
  steps_[consumer].consumed.push_back(id);
  if (producer == kBeginStep) cwd_[effect].ranges.push_back(id);
  Event event;
  event.kind = EventKind::kRangeAdded;
  event.range = id;
  record(event, std::move(undo));
  return id;
}

bool Plan::keep_range(RangeId range) {
  if (!range_alive(range)) return false;
  UndoRecord undo = begin_record();
  undo.news_after = ranges_[range].news_after;
  ranges_[range].news_after = events_.size() + 1;
  Event event;
  event.kind = EventKind::kRangeKept;
  event.range = range;
  record(event, std::move(undo));
  return true;
}

bool Plan::remove_range(RangeId range) {
  if (!range_alive(range)) return false;
  const Range& removed = ranges_[range].range;
  UndoRecord undo = begin_record();
  undo.producer_position = erase_at(steps_[removed.producer].produced, range);
  undo.consumer_position = erase_at(steps_[removed.consumer].consumed, range);
  if (removed.producer == kBeginStep && removed.effect != kClosedWorldEffect)
    undo.fact_position = erase_at(cwd_[removed.effect].ranges, range);
  ranges_[range].alive = false;
  Event event;
  event.kind = EventKind::kRangeRemoved;
  event.range = range;
  record(event, std::move(undo));
  withdraw(range_owner(range));
  return true;
}

PlanLiteral Plan::produced_literal(RangeId range) const {
  if (closed_world(range)) return consumed_literal(range);
  const Range& r = ranges_[range].range;
  return effects(r.producer)[r.effect];
}

bool Plan::range_unsupported(RangeId range) const {
  if (!range_alive(range)) return false;
  const Range& r = ranges_[range].range;
  if (r.producer != kBeginStep) return false;
  if (r.effect != kClosedWorldEffect) return !cwd_fact_alive(r.effect);
  // Only a ground atom necessarily codesignates with a fact, so one lookup
  // of the atom as the bindings ground it answers for the whole CWD.
  const PlanLiteral needed = consumed_literal(range);
  GroundAtom atom{needed.predicate, {}};
  for (VarId arg : needed.args) {
    const std::optional<ObjectId> value = bindings_.value(arg);
    if (!value) return false;
    atom.args.push_back(*value);
  }
  return in_cwd(atom);
}

// ---- closed-world ranges ----

std::optional<std::vector<std::uint32_t>> Plan::open_positions(std::span<const VarId> args,
                                                               CwdFactId fact) const {
  const GroundAtom& atom = cwd_[fact].atom;
  std::vector<std::uint32_t> open;
  for (std::uint32_t i = 0; i < args.size() && i < atom.args.size(); ++i) {
    if (bindings_.necessarily_codesignate(args[i], atom.args[i])) continue;
    // can_denote rather than possibly_codesignate: an Ivar may still be
    // sensed to be the fact's object although planning may not bind it.
    if (!bindings_.can_denote(args[i], atom.args[i])) return std::nullopt;
    open.push_back(i);
  }
  return open;
}

std::optional<RangeId> Plan::add_closed_world_range(StepId consumer, std::uint32_t precondition) {
  if (!alive(consumer) || consumer == kBeginStep || precondition >= preconditions(consumer).size())
    return std::nullopt;
  const PlanLiteral needed = preconditions(consumer)[precondition];
  if (needed.positive) return std::nullopt;
  std::vector<std::pair<VarId, ObjectId>> separations;
  for (CwdFactId f = 0; f < cwd_.size(); ++f) {
    const GroundAtom& atom = cwd_[f].atom;
    if (!cwd_[f].alive || atom.predicate != needed.predicate ||
        atom.args.size() != needed.args.size())
      continue;
    const std::optional<std::vector<std::uint32_t>> open = open_positions(needed.args, f);
    if (!open) continue;                         // necessarily different already
    if (open->size() != 1) return std::nullopt;  // the same atom, or a choice to make
    separations.emplace_back(needed.args[open->front()], atom.args[open->front()]);
  }
  const auto id = static_cast<RangeId>(ranges_.size());
  const bool needs_order = !order_.has_edge(kBeginStep, consumer);
  {
    const UndoRecord probe = begin_record();
    bool consistent = !needs_order || order_.add_edge(kBeginStep, consumer);
    for (std::size_t i = 0; consistent && i < separations.size(); ++i)
      consistent =
          post_binding(false, separations[i].first, separations[i].second, range_owner(id));
    rollback(probe);
    if (!consistent) return std::nullopt;
  }
  if (needs_order) add_order(kBeginStep, consumer);
  for (const auto& [variable, object] : separations) separate(variable, object, range_owner(id));

  UndoRecord undo = begin_record();
  const std::size_t made_at = events_.size() + 1;
  ranges_.push_back({{id, kBeginStep, kClosedWorldEffect, consumer, precondition},
                     true,
                     static_cast<CwdFactId>(cwd_.size()),
                     world_epoch_,
                     made_at,
                     made_at});
  steps_[kBeginStep].produced.push_back(id);
  steps_[consumer].consumed.push_back(id);
  Event event;
  event.kind = EventKind::kRangeAdded;
  event.range = id;
  record(event, std::move(undo));
  return id;
}

std::vector<RangeId> Plan::unsupported_ranges() const {
  std::vector<RangeId> unsupported;
  for (RangeId r : steps_[kBeginStep].produced)
    if (range_unsupported(r)) unsupported.push_back(r);
  std::sort(unsupported.begin(), unsupported.end());
  return unsupported;
}

// ---- current world description ----

std::optional<CwdFactId> Plan::add_cwd_fact(const GroundAtom& atom) {
  if (atom.predicate >= domain().predicates.size() ||
      atom.args.size() != domain().predicates[atom.predicate].parameters.size())
    return std::nullopt;
  for (ObjectId object : atom.args)
    if (object >= problem().objects.size()) return std::nullopt;
  if (in_cwd(atom)) return std::nullopt;
  UndoRecord undo = begin_record();
  const auto id = static_cast<CwdFactId>(cwd_.size());
  cwd_.push_back({atom, true, {}, events_.size() + 1});
  // ObjectIds are the objects' own codesignation nodes, so the atom's
  // arguments serve as the literal's nodes directly.
  begin_effects_.push_back({atom.predicate, true, std::span<const VarId>(cwd_.back().atom.args)});
  cwd_index_.emplace(atom, id);
  Event event;
  event.kind = EventKind::kCwdFactAdded;
  event.fact = id;
  record(event, std::move(undo));
  return id;
}

bool Plan::remove_cwd_fact(const GroundAtom& atom) {
  const auto it = cwd_index_.find(atom);
  if (it == cwd_index_.end()) return false;
  const CwdFactId id = it->second;
  UndoRecord undo = begin_record();
  cwd_index_.erase(it);
  cwd_[id].alive = false;
  Event event;
  event.kind = EventKind::kCwdFactRemoved;
  event.fact = id;
  record(event, std::move(undo));
  return true;
}

std::optional<CwdFactId> Plan::find_cwd_fact(const GroundAtom& atom) const {
  const auto it = cwd_index_.find(atom);
  if (it == cwd_index_.end()) return std::nullopt;
  return it->second;
}

}  // namespace ipem::blackboard

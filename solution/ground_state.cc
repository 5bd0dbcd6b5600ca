#include "solution/ground_state.h"

#include <algorithm>

namespace ipem::solution {

namespace bb = ipem::blackboard;

std::size_t GroundAtomKeyHash::operator()(const bb::GroundAtom& atom) const noexcept {
  std::uint64_t hash = 0x9E3779B97F4A7C15ull ^ atom.predicate;
  for (bb::ObjectId arg : atom.args) {
    hash ^= arg + 0x9E3779B97F4A7C15ull + (hash << 6) + (hash >> 2);
  }
  return static_cast<std::size_t>(hash);
}

AtomTable::AtomId AtomTable::intern(const bb::GroundAtom& atom) {
  const auto [it, fresh] = ids_.emplace(atom, static_cast<AtomId>(atoms_.size()));
  if (fresh) atoms_.push_back(atom);
  return it->second;
}

std::optional<AtomTable::AtomId> AtomTable::find(const bb::GroundAtom& atom) const {
  const auto it = ids_.find(atom);
  if (it == ids_.end()) return std::nullopt;
  return it->second;
}

StateTimeline::StateTimeline(const std::vector<bb::GroundAtom>& init) {
  for (const bb::GroundAtom& atom : init) {
    const AtomTable::AtomId id = atoms_.intern(atom);
    if (id >= initial_.size()) initial_.resize(id + 1, false);
    initial_[id] = true;
  }
  current_ = initial_;
  changes_.resize(initial_.size());
}

bool StateTimeline::holds(const bb::GroundAtom& atom) const {
  const std::optional<AtomTable::AtomId> id = atoms_.find(atom);
  return id && current_[*id];
}

bool StateTimeline::holds_at(const bb::GroundAtom& atom, std::size_t state) const {
  const std::optional<AtomTable::AtomId> id = atoms_.find(atom);
  if (!id) return false;  // never in a state: not in init, never added
  const std::vector<std::uint32_t>& changes = changes_[*id];
  const auto flips = std::upper_bound(changes.begin(), changes.end(), state) - changes.begin();
  return initial_[*id] != (flips % 2 == 1);
}

StateChange StateTimeline::apply(const std::vector<bb::GroundAtom>& deletes,
                                 const std::vector<bb::GroundAtom>& adds) {
  ++latest_;
  std::vector<std::pair<AtomTable::AtomId, bool>> next;  // last write wins
  for (const bb::GroundAtom& atom : deletes)
    if (const auto id = atoms_.find(atom)) next.emplace_back(*id, false);
  for (const bb::GroundAtom& atom : adds) next.emplace_back(atoms_.intern(atom), true);
  if (atoms_.size() > current_.size()) {
    initial_.resize(atoms_.size(), false);
    current_.resize(atoms_.size(), false);
    changes_.resize(atoms_.size());
  }
  // Decide every atom's new value before touching the state, so a delete
  // and an add of the same atom resolve to the add whatever their order.
  std::vector<std::pair<AtomTable::AtomId, bool>> final_values;
  for (auto it = next.rbegin(); it != next.rend(); ++it)
    if (std::none_of(final_values.begin(), final_values.end(),
                     [&](const auto& seen) { return seen.first == it->first; }))
      final_values.push_back(*it);
  StateChange change;
  for (auto it = final_values.rbegin(); it != final_values.rend(); ++it) {
    const auto [id, value] = *it;
    if (current_[id] == value) continue;
    current_[id] = value;
    changes_[id].push_back(static_cast<std::uint32_t>(latest_));
    const bb::PredicateId predicate = atoms_.atom(id).predicate;
    if (predicate >= predicate_changes_.size()) predicate_changes_.resize(predicate + 1);
    std::vector<std::uint32_t>& by_predicate = predicate_changes_[predicate];
    if (by_predicate.empty() || by_predicate.back() != latest_)
      by_predicate.push_back(static_cast<std::uint32_t>(latest_));
    (value ? change.added : change.removed).push_back(atoms_.atom(id));
  }
  return change;
}

namespace {

std::size_t next_in(const std::vector<std::uint32_t>& states, std::size_t state) {
  const auto it = std::upper_bound(states.begin(), states.end(), state);
  return it == states.end() ? StateTimeline::kNever : *it;
}

}  // namespace

std::size_t StateTimeline::next_change(const bb::GroundAtom& atom, std::size_t state) const {
  const std::optional<AtomTable::AtomId> id = atoms_.find(atom);
  return id ? next_in(changes_[*id], state) : kNever;
}

std::size_t StateTimeline::next_change(bb::PredicateId predicate, std::size_t state) const {
  return predicate < predicate_changes_.size() ? next_in(predicate_changes_[predicate], state)
                                               : kNever;
}

std::vector<bb::GroundAtom> StateTimeline::true_atoms() const {
  std::vector<bb::GroundAtom> atoms;
  for (AtomTable::AtomId id = 0; id < current_.size(); ++id)
    if (current_[id]) atoms.push_back(atoms_.atom(id));
  return atoms;
}

}  // namespace ipem::solution

#include "blackboard/codesignation.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <utility>

namespace ipem::blackboard {

namespace {

std::uint64_t hash_words(std::span<const std::uint64_t> words) {
  std::uint64_t hash = 0x9e3779b97f4a7c15ULL;
  for (std::uint64_t w : words) {
    hash ^= w + 0x9e3779b97f4a7c15ULL + (hash << 6) + (hash >> 2);
    hash *= 0xff51afd7ed558ccdULL;
  }
  return hash;
}

}  // namespace

// ---------------------------------------------------------------------------
// ObjectSetTable

ObjectSetTable::ObjectSetTable(std::size_t object_count)
    : object_count_(object_count), words_per_set_((object_count + 63) / 64) {
  std::vector<std::uint64_t> all(words_per_set_, ~std::uint64_t{0});
  if (object_count % 64 != 0) all.back() = (std::uint64_t{1} << (object_count % 64)) - 1;
  universe_ = intern(std::move(all));
}

ObjectSetTable::SetId ObjectSetTable::intern(std::vector<std::uint64_t> words) {
  assert(words.size() == words_per_set_);
  const std::uint64_t hash = hash_words(words);
  for (auto [it, end] = by_hash_.equal_range(hash); it != end; ++it) {
    const auto existing = this->words(it->second);
    if (std::equal(existing.begin(), existing.end(), words.begin())) return it->second;
  }
  const auto id = static_cast<SetId>(sizes_.size());
  std::uint32_t count = 0;
  for (std::uint64_t w : words) count += static_cast<std::uint32_t>(std::popcount(w));
  bits_.insert(bits_.end(), words.begin(), words.end());
  sizes_.push_back(count);
  by_hash_.emplace(hash, id);
  return id;
}

ObjectSetTable::SetId ObjectSetTable::intersect(SetId a, SetId b) {
  if (a == b) return a;
  const std::uint64_t key = (std::uint64_t{std::min(a, b)} << 32) | std::max(a, b);
  if (auto found = intersections_.find(key); found != intersections_.end()) return found->second;
  std::vector<std::uint64_t> both(words_per_set_);
  const auto wa = words(a);
  const auto wb = words(b);
  for (std::size_t i = 0; i < words_per_set_; ++i) both[i] = wa[i] & wb[i];
  const SetId id = intern(std::move(both));
  intersections_.emplace(key, id);
  return id;
}

bool ObjectSetTable::intersects(SetId a, SetId b) const {
  if (a == b) return sizes_[a] != 0;
  const auto wa = words(a);
  const auto wb = words(b);
  for (std::size_t i = 0; i < words_per_set_; ++i)
    if ((wa[i] & wb[i]) != 0) return true;
  return false;
}

// ---------------------------------------------------------------------------
// Codesignation: construction and queries

Codesignation::Codesignation(const Domain& domain, const Problem& problem)
    : object_count_(problem.objects.size()), sets_(problem.objects.size()) {
  const std::size_t words = sets_.words_per_set();
  type_sets_.reserve(domain.types.size());
  for (TypeId t = 0; t < domain.types.size(); ++t) {
    std::vector<std::uint64_t> fitting(words, 0);
    const TypeSpec spec{{t}};
    for (ObjectId o = 0; o < object_count_; ++o)
      if (t == 0 || domain.fits(problem.objects[o].types, spec))
        fitting[o >> 6] |= std::uint64_t{1} << (o & 63);
    type_sets_.push_back(sets_.intern(std::move(fitting)));
  }
  nodes_.reserve(object_count_);
  for (ObjectId o = 0; o < object_count_; ++o) {
    own_sets_.push_back(sets_.universe());  // the constant itself says which object
    own_ivar_.push_back(false);
    separated_.emplace_back();
    nodes_.push_back(initial_node(o));
  }
}

Codesignation::Node Codesignation::initial_node(VarId v) const {
  ClassData data{own_sets_[v], v < object_count_ ? v : kNoConstant, own_ivar_[v], 1};
  return Node{v, v, data};
}

bool Codesignation::necessarily_codesignate(VarId a, VarId b) const {
  return valid(a) && valid(b) && find(a) == find(b);
}

bool Codesignation::classes_separated(VarId root_a, VarId root_b) const {
  if (nodes_[root_a].data.size > nodes_[root_b].data.size) std::swap(root_a, root_b);
  VarId member = root_a;
  do {
    for (VarId partner : separated_[member])
      if (find(partner) == root_b) return true;
    member = nodes_[member].next_member;
  } while (member != root_a);
  return false;
}

bool Codesignation::can_merge(VarId root_a, VarId root_b) const {
  const ClassData& a = nodes_[root_a].data;
  const ClassData& b = nodes_[root_b].data;
  if (a.constant != kNoConstant && b.constant != kNoConstant) return false;
  const ObjectId constant = a.constant != kNoConstant ? a.constant : b.constant;
  if (constant != kNoConstant) {
    if (a.has_ivar || b.has_ivar) return false;
    if (!sets_.contains(a.objects, constant) || !sets_.contains(b.objects, constant)) return false;
  } else if (!sets_.intersects(a.objects, b.objects)) {
    return false;
  }
  if (classes_separated(root_a, root_b)) return false;

  // Separations from constants take objects out of a class's domain, so the
  // merged class must still denote something once both sides' exclusions
  // apply; and when the merge binds a class to a constant, that constant
  // leaves the domain of every class separated from it. Most classes have no
  // separation at all, which keeps this off the common path.
  if (!has_separations(root_a) && !has_separations(root_b)) return true;
  if (constant == kNoConstant) {
    // Each separated class takes one object at most out of the merged
    // domain, so a domain larger than the separations keeps one.
    const auto wa = sets_.words(a.objects);
    const auto wb = sets_.words(b.objects);
    std::size_t common = 0;
    for (std::size_t w = 0; w < wa.size(); ++w) common += std::popcount(wa[w] & wb[w]);
    if (common > separation_count(root_a) + separation_count(root_b)) return true;
    std::vector<VarId> excluded = separated_roots(root_a);
    const std::vector<VarId> more = separated_roots(root_b);
    excluded.insert(excluded.end(), more.begin(), more.end());
    std::sort(excluded.begin(), excluded.end());
    excluded.erase(std::unique(excluded.begin(), excluded.end()), excluded.end());
    return has_object_outside(a.objects, b.objects, excluded, kNoConstant);
  }
  // The constant leaves the domain of every class separated from the
  // unbound side (a class met twice is checked twice, with the same
  // answer). A class separated from the bound side could not take the
  // constant before and still denotes something (every separation and merge
  // that reached it checked so), so it needs no look: planning binds many
  // variables to the same few objects, whose classes gather many partners.
  const VarId open = a.constant == kNoConstant ? root_a : root_b;
  VarId member = open;
  do {
    for (VarId partner : separated_[member])
      if (!keeps_an_object_without(find(partner), constant)) return false;
    member = nodes_[member].next_member;
  } while (member != open);
  return true;
}

bool Codesignation::keeps_an_object_without(VarId other, ObjectId constant) const {
  const ClassData& data = nodes_[other].data;
  if (data.constant != kNoConstant) return true;  // a different constant: fine
  const std::size_t left =
      sets_.size(data.objects) - (sets_.contains(data.objects, constant) ? 1 : 0);
  if (left > separation_count(other)) return true;
  return has_object_outside(data.objects, data.objects, separated_roots(other), constant);
}

std::size_t Codesignation::separation_count(VarId root) const {
  std::size_t count = 0;
  VarId member = root;
  do {
    count += separated_[member].size();
    member = nodes_[member].next_member;
  } while (member != root);
  return count;
}

bool Codesignation::has_separations(VarId root) const {
  VarId member = root;
  do {
    if (!separated_[member].empty()) return true;
    member = nodes_[member].next_member;
  } while (member != root);
  return false;
}

bool Codesignation::has_object_outside(SetId set_a, SetId set_b,
                                       const std::vector<VarId>& excluded_roots,
                                       ObjectId also_excluded) const {
  const auto wa = sets_.words(set_a);
  const auto wb = sets_.words(set_b);
  for (std::size_t w = 0; w < wa.size(); ++w)
    for (std::uint64_t bits = wa[w] & wb[w]; bits != 0; bits &= bits - 1) {
      const auto object = static_cast<ObjectId>(w * 64 + std::countr_zero(bits));
      if (object == also_excluded) continue;
      if (!std::binary_search(excluded_roots.begin(), excluded_roots.end(), find(object)))
        return true;
    }
  return false;
}

bool Codesignation::possibly_codesignate(VarId a, VarId b) const {
  if (!valid(a) || !valid(b)) return false;
  const VarId root_a = find(a);
  const VarId root_b = find(b);
  return root_a == root_b || can_merge(root_a, root_b);
}

bool Codesignation::separated(VarId a, VarId b) const {
  if (!valid(a) || !valid(b)) return false;
  const VarId root_a = find(a);
  const VarId root_b = find(b);
  return root_a != root_b && classes_separated(root_a, root_b);
}

bool Codesignation::is_ivar(VarId v) const { return valid(v) && nodes_[find(v)].data.has_ivar; }

std::vector<VarId> Codesignation::separated_roots(VarId root) const {
  std::vector<VarId> roots;
  VarId member = root;
  do {
    for (VarId partner : separated_[member]) roots.push_back(find(partner));
    member = nodes_[member].next_member;
  } while (member != root);
  std::sort(roots.begin(), roots.end());
  roots.erase(std::unique(roots.begin(), roots.end()), roots.end());
  return roots;
}

void Codesignation::append_class_members(VarId v, std::vector<VarId>& out) const {
  if (!valid(v)) return;
  VarId member = v;
  do {
    out.push_back(member);
    member = nodes_[member].next_member;
  } while (member != v);
}

std::vector<VarId> Codesignation::separated_classes(VarId v) const {
  if (!valid(v)) return {};
  return separated_roots(find(v));
}

bool Codesignation::joined_classes(std::size_t from, std::size_t to) const {
  to = std::min(to, trail_.size());
  for (std::size_t i = from; i < to; ++i)
    if (trail_[i].change == Change::kUnion) return true;
  return false;
}

bool Codesignation::withdrawn_since(std::size_t from) const {
  for (std::size_t i = from; i < trail_.size(); ++i)
    if (trail_[i].change == Change::kWithdraw) return true;
  return false;
}

void Codesignation::append_joined_members(std::size_t from, std::size_t to,
                                          std::vector<VarId>& out) const {
  to = std::min(to, trail_.size());
  std::vector<VarId> members;
  for (std::size_t i = from; i < to; ++i) {
    const TrailRecord& record = trail_[i];
    if (record.change != Change::kUnion) continue;
    members.clear();
    append_class_members(find(record.child), members);
    // A root put under another is never a root again without an undo, so
    // its data is still what it was just before this union, and the nodes
    // below it are exactly its class then.
    const bool bound_side_stays = record.parent_data.constant != kNoConstant &&
                                  nodes_[record.child].data.constant == kNoConstant;
    if (!bound_side_stays) {
      out.insert(out.end(), members.begin(), members.end());
      continue;
    }
    for (VarId member : members) {
      VarId up = member;
      while (up != record.child && nodes_[up].parent != up) up = nodes_[up].parent;
      if (up == record.child) out.push_back(member);
    }
  }
}

void Codesignation::append_own_separated_roots(VarId v, std::vector<VarId>& out) const {
  if (!valid(v)) return;
  for (VarId partner : separated_[v]) out.push_back(find(partner));
}

std::vector<ObjectId> Codesignation::domain(VarId v) const {
  if (!valid(v)) return {};
  const VarId root = find(v);
  const ClassData& data = nodes_[root].data;
  if (data.constant != kNoConstant) return {data.constant};
  const std::vector<VarId> excluded = separated_roots(root);
  std::vector<ObjectId> objects;
  const auto words = sets_.words(data.objects);
  for (std::size_t w = 0; w < words.size(); ++w)
    for (std::uint64_t bits = words[w]; bits != 0; bits &= bits - 1) {
      const auto object = static_cast<ObjectId>(w * 64 + std::countr_zero(bits));
      if (!std::binary_search(excluded.begin(), excluded.end(), find(object)))
        objects.push_back(object);
    }
  return objects;
}

bool Codesignation::can_denote(VarId v, ObjectId object) const {
  if (!valid(v) || object >= object_count_) return false;
  const VarId root = find(v);
  const ClassData& data = nodes_[root].data;
  if (data.constant != kNoConstant) return data.constant == object;
  return sets_.contains(data.objects, object) && !classes_separated(root, find(object));
}

std::size_t Codesignation::domain_size(VarId v) const {
  if (!valid(v)) return 0;
  const VarId root = find(v);
  const ClassData& data = nodes_[root].data;
  if (data.constant != kNoConstant) return 1;
  const std::vector<VarId> excluded = separated_roots(root);
  if (excluded.empty()) return sets_.size(data.objects);
  std::size_t count = 0;
  const auto words = sets_.words(data.objects);
  for (std::size_t w = 0; w < words.size(); ++w)
    for (std::uint64_t bits = words[w]; bits != 0; bits &= bits - 1) {
      const auto object = static_cast<ObjectId>(w * 64 + std::countr_zero(bits));
      if (!std::binary_search(excluded.begin(), excluded.end(), find(object))) ++count;
    }
  return count;
}

// ---------------------------------------------------------------------------
// Codesignation: mutations and undo

VarId Codesignation::add_variable(const TypeSpec& type, bool is_ivar) {
  std::vector<std::uint64_t> allowed(sets_.words_per_set(), 0);
  for (TypeId t : type.alternatives) {
    // `object` admits everything even in a hand-built domain without types.
    const SetId fitting = t < type_sets_.size() ? type_sets_[t]
                          : t == 0              ? sets_.universe()
                                                : kNoSet;
    if (fitting == kNoSet) continue;
    const auto words = sets_.words(fitting);
    for (std::size_t w = 0; w < allowed.size(); ++w) allowed[w] |= words[w];
  }
  const auto v = static_cast<VarId>(nodes_.size());
  own_sets_.push_back(sets_.intern(std::move(allowed)));
  own_ivar_.push_back(is_ivar);
  separated_.emplace_back();
  nodes_.push_back(initial_node(v));
  trail_.push_back({Change::kAddVariable, v, v, {}, 0});
  return v;
}

Codesignation::TrailRecord Codesignation::unite(VarId root_a, VarId root_b) {
  // Union by size keeps every find path O(log n) without compression; on a
  // tie the first argument's root stays the root, so a replay is identical.
  if (nodes_[root_b].data.size > nodes_[root_a].data.size) std::swap(root_a, root_b);
  ClassData& parent = nodes_[root_a].data;
  const ClassData& child = nodes_[root_b].data;
  TrailRecord record{Change::kUnion, root_b, root_a, parent, 0};
  parent.objects = sets_.intersect(parent.objects, child.objects);
  if (parent.constant == kNoConstant) parent.constant = child.constant;
  parent.has_ivar = parent.has_ivar || child.has_ivar;
  parent.size += child.size;
  nodes_[root_b].parent = root_a;
  // Swapping the successors of one node from each cycle joins the two
  // cycles; swapping them again splits them, which is the undo.
  std::swap(nodes_[root_a].next_member, nodes_[root_b].next_member);
  return record;
}

void Codesignation::link_separated(VarId a, VarId b) {
  separated_[a].push_back(b);
  separated_[b].push_back(a);
}

bool Codesignation::codesignate(VarId a, VarId b, ConstraintOwner owner) {
  if (!valid(a) || !valid(b)) return false;
  const VarId root_a = find(a);
  const VarId root_b = find(b);
  if (root_a == root_b) {
    trail_.push_back({Change::kNoMerge, a, b, {}, 0});
  } else {
    if (!can_merge(root_a, root_b)) return false;
    trail_.push_back(unite(root_a, root_b));
  }
  constraints_.push_back({a, b, owner, true});
  return true;
}

bool Codesignation::separate(VarId a, VarId b, ConstraintOwner owner) {
  if (!valid(a) || !valid(b)) return false;
  const VarId root_a = find(a);
  const VarId root_b = find(b);
  if (root_a == root_b) return false;
  // Separating a class from a bound one takes that constant out of its
  // domain; refuse when nothing would be left.
  const ObjectId constant_a = nodes_[root_a].data.constant;
  const ObjectId constant_b = nodes_[root_b].data.constant;
  if ((constant_a == kNoConstant) != (constant_b == kNoConstant)) {
    const VarId open = constant_a == kNoConstant ? root_a : root_b;
    const ObjectId constant = constant_a == kNoConstant ? constant_b : constant_a;
    const SetId objects = nodes_[open].data.objects;
    if (!has_object_outside(objects, objects, separated_roots(open), constant)) return false;
  }
  link_separated(a, b);
  trail_.push_back({Change::kSeparate, a, b, {}, 0});
  constraints_.push_back({a, b, owner, false});
  return true;
}

std::vector<Codesignation::PostedConstraint> Codesignation::posted_by(ConstraintOwner owner) const {
  std::vector<PostedConstraint> out;
  if (owner == kNoOwner) return out;
  for (const Constraint& constraint : constraints_)
    if (constraint.owner == owner) out.push_back({constraint.a, constraint.b, constraint.equal});
  return out;
}

bool Codesignation::held_at(VarId v, ObjectId object, ConstraintOwner except) const {
  if (!valid(v) || object >= object_count_) return false;
  if (v == object) return true;
  // v's class without `except`'s constraints: what the others' equalities
  // reach from v, a pass over them per step of the way (classes are
  // shallow: a step's argument, a range's other end, an object).
  std::vector<bool> reached(nodes_.size(), false);
  reached[v] = true;
  for (bool grew = true; grew;) {
    grew = false;
    for (const Constraint& constraint : constraints_) {
      if (!constraint.equal || constraint.owner == except ||
          reached[constraint.a] == reached[constraint.b])
        continue;
      reached[constraint.a] = reached[constraint.b] = true;
      if (reached[object]) return true;
      grew = true;
    }
  }
  return false;
}

void Codesignation::withdraw(ConstraintOwner owner) {
  if (owner == kNoOwner) return;
  const std::size_t begin = withdrawn_.size();
  std::size_t kept = 0;
  for (std::size_t i = 0; i < constraints_.size(); ++i) {
    if (constraints_[i].owner == owner)
      withdrawn_.push_back({i, constraints_[i]});
    else
      constraints_[kept++] = constraints_[i];
  }
  if (withdrawn_.size() == begin) return;
  constraints_.resize(kept);
  trail_.push_back({Change::kWithdraw, 0, 0, {}, begin});
  rebuild();
}

void Codesignation::rebuild() {
  for (VarId v = 0; v < nodes_.size(); ++v) {
    nodes_[v] = initial_node(v);
    separated_[v].clear();
  }
  // Every remaining constraint was consistent with a superset of them, so
  // none can fail now; replaying them in order with the same tie-breaking
  // gives the same classes the incremental posts gave.
  for (const Constraint& constraint : constraints_) {
    if (constraint.equal) {
      const VarId root_a = find(constraint.a);
      const VarId root_b = find(constraint.b);
      assert(root_a == root_b || can_merge(root_a, root_b));
      if (root_a != root_b) unite(root_a, root_b);
    } else {
      assert(find(constraint.a) != find(constraint.b));
      link_separated(constraint.a, constraint.b);
    }
  }
}

bool Codesignation::settle_ivar(VarId v) {
  if (!valid(v) || !own_ivar_[v]) return false;
  const VarId root = find(v);
  trail_.push_back(TrailRecord{Change::kSettleIvar, v, root, nodes_[root].data, 0});
  own_ivar_[v] = false;
  bool any = false;
  VarId member = root;
  do {
    any = any || own_ivar_[member];
    member = nodes_[member].next_member;
  } while (member != root);
  nodes_[root].data.has_ivar = any;
  return true;
}

void Codesignation::undo_to(std::size_t mark) {
  while (trail_.size() > mark) {
    const TrailRecord record = trail_.back();
    trail_.pop_back();
    switch (record.change) {
      case Change::kAddVariable:
        nodes_.pop_back();
        own_sets_.pop_back();
        own_ivar_.pop_back();
        separated_.pop_back();
        break;
      case Change::kNoMerge:
        constraints_.pop_back();
        break;
      case Change::kUnion:
        nodes_[record.child].parent = record.child;
        nodes_[record.parent].data = record.parent_data;
        std::swap(nodes_[record.parent].next_member, nodes_[record.child].next_member);
        constraints_.pop_back();
        break;
      case Change::kSeparate:
        separated_[record.child].pop_back();
        separated_[record.parent].pop_back();
        constraints_.pop_back();
        break;
      case Change::kSettleIvar:
        own_ivar_[record.child] = true;
        nodes_[record.parent].data = record.parent_data;
        break;
      case Change::kWithdraw:
        // Ascending former positions, so each insert lands where it was.
        for (std::size_t i = record.withdrawn_begin; i < withdrawn_.size(); ++i)
          constraints_.insert(
              constraints_.begin() + static_cast<std::ptrdiff_t>(withdrawn_[i].position),
              withdrawn_[i].constraint);
        withdrawn_.resize(record.withdrawn_begin);
        rebuild();
        break;
    }
  }
}

}  // namespace ipem::blackboard

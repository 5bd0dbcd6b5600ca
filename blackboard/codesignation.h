#pragma once
// Codesignation constraints on plan variables (TWEAK's binding constraints):
// a union-find with undo over variable and constant nodes, with types,
// non-codesignation and the paper's Ivars.

#include <cassert>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

#include "blackboard/schema.h"

namespace ipem::blackboard {

// A node of the codesignation graph. Nodes [0, object count) are the
// problem's objects (so the node of object o is o); variables come after.
using VarId = std::uint32_t;

// Who posted a constraint, so that it can be withdrawn later (excising a
// range withdraws the bindings it made, as the paper says in 3.3.1).
using ConstraintOwner = std::uint32_t;
inline constexpr ConstraintOwner kNoOwner = 0;

// Sets of objects as bitsets over a problem's objects, interned so that a
// class stores one small id and variables of the same type share one set.
// Intersections are memoized: the same few type combinations meet again and
// again while planning. Ids are never released (the table only grows, by at
// most one set per distinct intersection), so an id stays valid across undo.
class ObjectSetTable {
 public:
  using SetId = std::uint32_t;

  explicit ObjectSetTable(std::size_t object_count = 0);

  // The id of the set with these words ((object_count + 63) / 64 of them).
  SetId intern(std::vector<std::uint64_t> words);
  SetId intersect(SetId a, SetId b);
  // Whether a and b share an object; reads only, no memo.
  bool intersects(SetId a, SetId b) const;
  bool contains(SetId set, ObjectId object) const {
    return object < object_count_ && (words(set)[object >> 6] >> (object & 63) & 1) != 0;
  }
  std::span<const std::uint64_t> words(SetId set) const {
    return {bits_.data() + std::size_t{set} * words_per_set_, words_per_set_};
  }
  std::size_t size(SetId set) const { return sizes_[set]; }
  SetId universe() const { return universe_; }
  std::size_t words_per_set() const { return words_per_set_; }
  std::size_t set_count() const { return sizes_.size(); }

 private:
  std::size_t object_count_ = 0;
  std::size_t words_per_set_ = 0;
  std::vector<std::uint64_t> bits_;  // set s is words [s * words_per_set_, +words_per_set_)
  std::vector<std::uint32_t> sizes_;
  std::unordered_multimap<std::uint64_t, SetId> by_hash_;
  std::unordered_map<std::uint64_t, SetId> intersections_;  // key: (min id, max id)
  SetId universe_ = 0;
};

// Equivalence classes of nodes that necessarily codesignate. Each class
// carries the objects its members may still denote (the intersection of their
// types), the constant it is bound to if any, and whether it holds an Ivar.
// Invariants: a class holds at most one constant; a class with an Ivar holds
// no constant; no two classes linked by a non-codesignation are merged; every
// class can still denote at least one object (a variable whose type no object
// fits starts empty and can then codesignate with nothing but itself).
//
// Consistency is checked per class and per explicit non-codesignation, not as
// a full constraint satisfaction problem: x != y with both limited to the same
// single object is not detected here.
//
// find() is union by size without path compression (so undo is exact), i.e.
// O(log n) worst case and near O(1) in practice. Every mutation is on an
// internal trail: mark() / undo_to(mark) restore the exact state (LIFO).
//
// Every successful codesignate / separate is recorded with its owner, even
// when it was already implied, so that withdrawing another owner's copy keeps
// it. The state is always the replay of the recorded constraints in order,
// which is how withdraw() rebuilds and how undoing a withdraw restores the
// exact earlier classes. Constraints with kNoOwner are permanent: withdraw
// ignores kNoOwner.
//
// Const members only read (no caches), so concurrent readers are safe.
class Codesignation {
 public:
  // Creates one constant node per object of `problem` (types from there).
  Codesignation(const Domain& domain, const Problem& problem);

  // `type` may list TypeIds of `domain`; TypeId 0 (`object`) admits every
  // object, other unknown ids admit none.
  VarId add_variable(const TypeSpec& type, bool is_ivar = false);

  // Posts a == b. Returns false, changing nothing, when it is inconsistent:
  // two different constants, an Ivar class meeting a constant, a
  // non-codesignation between the classes, or no object left for both types.
  bool codesignate(VarId a, VarId b, ConstraintOwner owner = kNoOwner);
  // Posts a != b. Returns false, changing nothing, when a and b already
  // necessarily codesignate. Separating two different constants is trivially
  // true and recorded like any other constraint.
  bool separate(VarId a, VarId b, ConstraintOwner owner = kNoOwner);
  // Withdraws every constraint posted by `owner` and rebuilds the classes
  // from those that remain. Undoable like any other mutation; records
  // nothing when `owner` posted nothing (or is kNoOwner).
  void withdraw(ConstraintOwner owner);

  // What `owner` has posted (codesignations and separations), in posting
  // order; and whether `v` would still be bound to `object` if `except`'s
  // constraints were withdrawn: the other owners' codesignations join v
  // with the object's own node. Together they let a caller see that a
  // withdrawal would change nothing, without making it (a withdrawal
  // rebuilds every class).
  struct PostedConstraint {
    VarId a;
    VarId b;
    bool equal;
  };
  std::vector<PostedConstraint> posted_by(ConstraintOwner owner) const;
  bool held_at(VarId v, ObjectId object, ConstraintOwner except) const;

  bool necessarily_codesignate(VarId a, VarId b) const;
  // True when codesignate(a, b) would succeed now.
  bool possibly_codesignate(VarId a, VarId b) const;
  // True when the classes of a and b are linked by an explicit
  // non-codesignation (different constants alone do not count).
  bool separated(VarId a, VarId b) const;
  // The constant a node is bound to, if any.
  std::optional<ObjectId> value(VarId v) const;
  // Whether v's class holds an Ivar (v itself or a variable codesignating
  // with it): such a class must not be bound to a constant by planning.
  bool is_ivar(VarId v) const;
  // Whether v itself was added as an Ivar.
  bool declared_ivar(VarId v) const { return v < own_ivar_.size() && own_ivar_[v]; }
  bool is_constant(VarId v) const { return v < object_count_; }
  // The world answered the declared Ivar v: it is an ordinary variable
  // from now on (its class may be bound to a constant). Undoable. False
  // when v is not a declared Ivar still unsettled.
  bool settle_ivar(VarId v);
  VarId find(VarId v) const;
  // The objects v may still denote, ascending: its constant if bound, else
  // the objects of its class's types whose own class is not separated from
  // v's. For a non-Ivar class these are exactly the objects o for which
  // codesignate(v, o) would succeed; for an Ivar class, what sensing may
  // still return.
  std::vector<ObjectId> domain(VarId v) const;
  // Whether `object` is in domain(v), without building it.
  bool can_denote(VarId v, ObjectId object) const;
  std::size_t domain_size(VarId v) const;
  std::size_t node_count() const { return nodes_.size(); }
  std::size_t object_count() const { return object_count_; }
  // Number of recorded constraints (codesignations and separations).
  std::size_t constraint_count() const { return constraints_.size(); }

  std::size_t mark() const { return trail_.size(); }
  void undo_to(std::size_t mark);

  // What a change reaches, for incremental flaw detection
  // (blackboard/plan_changes.h). Appends the members of v's class, v among
  // them, in no particular order.
  void append_class_members(VarId v, std::vector<VarId>& out) const;
  // The roots of the classes linked to v's by an explicit non-codesignation,
  // ascending.
  std::vector<VarId> separated_classes(VarId v) const;
  // Whether the mutations in trail positions [from, to) joined two classes
  // (a codesignation of nodes that already codesignated joins nothing).
  bool joined_classes(std::size_t from, std::size_t to) const;
  // The nodes whose answers the unions in trail positions [from, to) may
  // have changed, as the classes are now, appended to `out` (repeats
  // possible). A union that puts an unbound class under a class already
  // bound to a constant changes only the unbound side: the bound side keeps
  // its root, its constant and its objects, and against any node outside
  // the unbound side it answers as before (a class separated from it
  // already could not take its constant), so only the unbound side's
  // members are appended; any other union appends the whole class. Planning
  // binds many variables to the same few objects, so this keeps a binding
  // from reaching every step that names that object. Only while no
  // withdraw since `from` has rebuilt the classes (withdrawn_since): the
  // trail no longer tells the sides apart after one.
  void append_joined_members(std::size_t from, std::size_t to, std::vector<VarId>& out) const;
  // Whether a withdraw in trail positions [from, now) rebuilt the classes.
  bool withdrawn_since(std::size_t from) const;
  // The roots of the classes linked by a non-codesignation to v itself (not
  // to the other members of its class), appended to `out`.
  void append_own_separated_roots(VarId v, std::vector<VarId>& out) const;

 private:
  using SetId = ObjectSetTable::SetId;
  static constexpr ObjectId kNoConstant = std::numeric_limits<ObjectId>::max();
  static constexpr SetId kNoSet = std::numeric_limits<SetId>::max();

  // What a root says about its class.
  struct ClassData {
    SetId objects = 0;  // intersection of the members' types
    ObjectId constant = kNoConstant;
    bool has_ivar = false;
    std::uint32_t size = 1;
  };
  struct Node {
    VarId parent;
    VarId next_member;  // circular list of the class, spliced on union
    ClassData data;     // meaningful at the root only
  };
  struct Constraint {
    VarId a;
    VarId b;
    ConstraintOwner owner;
    bool equal;
  };
  struct PositionedConstraint {
    std::size_t position;
    Constraint constraint;
  };
  enum class Change : std::uint8_t {
    kAddVariable,
    kNoMerge,
    kUnion,
    kSeparate,
    kWithdraw,
    kSettleIvar,  // child: the Ivar; parent: its root; parent_data: before
  };
  struct TrailRecord {
    Change change;
    VarId child = 0;        // kUnion: the root put under `parent`; kSeparate: a
    VarId parent = 0;       // kSeparate: b
    ClassData parent_data;  // kUnion: the parent root's data before
    std::size_t withdrawn_begin = 0;
  };

  bool valid(VarId v) const { return v < nodes_.size(); }
  Node initial_node(VarId v) const;
  bool can_merge(VarId root_a, VarId root_b) const;
  bool classes_separated(VarId root_a, VarId root_b) const;
  bool has_separations(VarId root) const;
  // True when set_a ∩ set_b holds an object other than `also_excluded` whose
  // class is not one of `excluded_roots` (sorted).
  bool has_object_outside(SetId set_a, SetId set_b, const std::vector<VarId>& excluded_roots,
                          ObjectId also_excluded) const;
  // Sorted roots of the classes separated from the class rooted at `root`.
  std::vector<VarId> separated_roots(VarId root) const;
  // The separations of the members of the class rooted at `root`, counted
  // with repeats: at least the number of separated classes, so at least the
  // number of objects they can take out of the class's domain (a class
  // holds one constant at most). A cheap bound that settles most checks
  // before separated_roots is built.
  std::size_t separation_count(VarId root) const;
  // Whether the class rooted at `other`, separated from a class about to
  // take `constant`, still denotes an object once `constant` leaves it.
  bool keeps_an_object_without(VarId other, ObjectId constant) const;
  // Links the two roots; returns the record that undoes it.
  TrailRecord unite(VarId root_a, VarId root_b);
  void link_separated(VarId a, VarId b);
  void rebuild();

  std::size_t object_count_ = 0;
  ObjectSetTable sets_;
  std::vector<SetId> type_sets_;  // per TypeId: the objects that fit it
  std::vector<Node> nodes_;
  std::vector<SetId> own_sets_;  // per node, what its own type allows
  std::vector<bool> own_ivar_;
  std::vector<std::vector<VarId>> separated_;  // per node, explicit partners
  std::vector<Constraint> constraints_;        // in posting order
  std::vector<TrailRecord> trail_;
  std::vector<PositionedConstraint> withdrawn_;
};

// find and value are on every threat check's path: inline.
inline VarId Codesignation::find(VarId v) const {
  assert(valid(v));
  while (nodes_[v].parent != v) v = nodes_[v].parent;
  return v;
}

inline std::optional<ObjectId> Codesignation::value(VarId v) const {
  if (!valid(v)) return std::nullopt;
  const ObjectId constant = nodes_[find(v)].data.constant;
  if (constant == kNoConstant) return std::nullopt;
  return constant;
}

}  // namespace ipem::blackboard

#include "plugins/guides/invariants.h"

#include <algorithm>
#include <deque>
#include <numeric>
#include <optional>
#include <set>
#include <span>
#include <utility>

#include "blackboard/method_preconditions.h"

namespace ipem::plugins::guides {

namespace bb = ipem::blackboard;

namespace {

// Candidates checked at most, in all.
constexpr std::size_t kCandidateLimit = 2000;

using Terms = std::vector<bb::Term>;

// Which terms of one action are the same object, under the equalities of
// its precondition and those a question adds: union-find over the
// parameters and the constants the action names.
class Unifier {
 public:
  explicit Unifier(const bb::ActionSchema& action) : parameters_(action.parameters.size()) {
    parent_.resize(parameters_);
    std::iota(parent_.begin(), parent_.end(), 0U);
    constant_.assign(parameters_, kNone);
    for (const bb::Equality& e : action.precondition.equalities)
      if (e.equal) unify(e.lhs, e.rhs);
  }

  // False when the two terms cannot be the same object.
  bool unify(const bb::Term& a, const bb::Term& b) {
    std::uint32_t x = find(node(a)), y = find(node(b));
    if (x == y) return true;
    if (constant_[x] != kNone && constant_[y] != kNone && constant_[x] != constant_[y]) {
      consistent_ = false;
      return false;
    }
    if (constant_[x] == kNone) std::swap(x, y);
    parent_[y] = x;
    return true;
  }
  bool unify(const Terms& a, const Terms& b) {
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!unify(a[i], b[i])) return false;
    return true;
  }
  bool consistent() const { return consistent_; }
  bool same(const bb::Term& a, const bb::Term& b) { return find(node(a)) == find(node(b)); }
  // Whether the two may not be the same object: distinct constants, or an
  // inequality of the precondition between their classes.
  bool apart(const bb::ActionSchema& action, const bb::Term& a, const bb::Term& b) {
    const std::uint32_t x = find(node(a)), y = find(node(b));
    if (x == y) return false;
    if (constant_[x] != kNone && constant_[y] != kNone) return true;
    for (const bb::Equality& e : action.precondition.equalities) {
      if (e.equal) continue;
      const std::uint32_t l = find(node(e.lhs)), r = find(node(e.rhs));
      if ((l == x && r == y) || (l == y && r == x)) return true;
    }
    return false;
  }

 private:
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

  std::uint32_t node(const bb::Term& t) {
    if (t.is_parameter()) return t.index;
    for (std::size_t i = parameters_; i < parent_.size(); ++i)
      if (constant_[i] == t.index) return static_cast<std::uint32_t>(i);
    parent_.push_back(static_cast<std::uint32_t>(parent_.size()));
    constant_.push_back(t.index);
    return parent_.back();
  }
  std::uint32_t find(std::uint32_t x) {
    while (parent_[x] != x) x = parent_[x];
    return x;
  }

  std::size_t parameters_;
  std::vector<std::uint32_t> parent_;
  std::vector<std::uint32_t> constant_;  // per node: the constant it is (roots: of the class)
  bool consistent_ = true;
};

class Synthesis {
 public:
  explicit Synthesis(const bb::Domain& domain) : domain_(domain) {
    for (bb::ActionId a = 0; a < domain.actions.size(); ++a)
      if (!is_synthetic_action(domain, a)) actions_.push_back(&domain.actions[a]);
    fluent_.assign(domain.predicates.size(), 0);
    for (const bb::ActionSchema* action : actions_)
      for (const bb::Literal& effect : action->effects) fluent_[effect.atom.predicate] = 1;
  }

  std::vector<Invariant> run() {
    for (bb::PredicateId p = 0; p < domain_.predicates.size(); ++p) {
      if (fluent_[p] == 0) continue;
      const auto arity = static_cast<std::uint32_t>(domain_.predicates[p].parameters.size());
      for (std::uint32_t counted = 0; counted <= arity; ++counted) {
        InvariantPart part{p, {}, counted == arity ? kNoPosition : counted};
        for (std::uint32_t i = 0; i < arity; ++i)
          if (i != counted) part.order.push_back(i);
        push(Invariant{{part}});
      }
    }
    std::vector<Invariant> found;
    for (std::size_t checked = 0; !open_.empty() && checked < kCandidateLimit; ++checked) {
      const Invariant candidate = std::move(open_.front());
      open_.pop_front();
      check(candidate, found);
    }
    return found;
  }

 private:
  // Parameters permuted so that the first part's positions ascend, for a
  // canonical form.
  static Invariant normalized(Invariant invariant) {
    std::sort(invariant.parts.begin(), invariant.parts.end());
    const std::vector<std::uint32_t>& first = invariant.parts.front().order;
    std::vector<std::uint32_t> permutation(first.size());
    std::iota(permutation.begin(), permutation.end(), 0U);
    std::sort(permutation.begin(), permutation.end(),
              [&](std::uint32_t a, std::uint32_t b) { return first[a] < first[b]; });
    for (InvariantPart& part : invariant.parts) {
      std::vector<std::uint32_t> order(part.order.size());
      for (std::size_t i = 0; i < order.size(); ++i) order[i] = part.order[permutation[i]];
      part.order = std::move(order);
    }
    return invariant;
  }

  void push(Invariant candidate) {
    candidate = normalized(std::move(candidate));
    if (seen_.insert(candidate.parts).second) open_.push_back(std::move(candidate));
  }

  static const InvariantPart* part_of(const Invariant& invariant, bb::PredicateId predicate) {
    for (const InvariantPart& part : invariant.parts)
      if (part.predicate == predicate) return &part;
    return nullptr;
  }
  static Terms key(const InvariantPart& part, const bb::Atom& atom) {
    Terms terms;
    for (const std::uint32_t position : part.order) terms.push_back(atom.args[position]);
    return terms;
  }

  // Whether some instance of `action` applies in a state of `invariant`,
  // with the unifications `unify` made, the atoms `added` false before, and
  // `distinct` (when not null) two different atoms.
  bool possible(const Invariant& invariant, const bb::ActionSchema& action,
                std::span<const std::pair<Terms, Terms>> unify,
                std::span<const bb::Atom* const> added,
                const std::pair<const bb::Atom*, const bb::Atom*>* distinct) const {
    Unifier u(action);
    for (const auto& [a, b] : unify)
      if (!u.unify(a, b)) return false;
    if (!u.consistent()) return false;
    auto same_atom = [&](const bb::Atom& a, const bb::Atom& b) {
      if (a.predicate != b.predicate) return false;
      for (std::size_t i = 0; i < a.args.size(); ++i)
        if (!u.same(a.args[i], b.args[i])) return false;
      return true;
    };
    auto apart_atoms = [&](const bb::Atom& a, const bb::Atom& b) {
      if (a.predicate != b.predicate) return true;
      for (std::size_t i = 0; i < a.args.size(); ++i)
        if (u.apart(action, a.args[i], b.args[i])) return true;
      return false;
    };
    const std::vector<bb::Equality>& equalities = action.precondition.equalities;
    for (const bb::Equality& e : equalities)
      if (!e.equal && u.same(e.lhs, e.rhs)) return false;
    if (distinct != nullptr && same_atom(*distinct->first, *distinct->second)) return false;
    const std::vector<bb::Literal>& pre = action.precondition.literals;
    for (const bb::Literal& p : pre) {
      if (!p.positive) continue;
      for (const bb::Atom* a : added)
        if (same_atom(*a, p.atom)) return false;
      for (const bb::Literal& n : pre)
        if (!n.positive && same_atom(p.atom, n.atom)) return false;
      // Two atoms of one group cannot both hold.
      const InvariantPart* part = part_of(invariant, p.atom.predicate);
      if (part == nullptr) continue;
      for (const bb::Literal& q : pre) {
        if (!q.positive || &q == &p) continue;
        const InvariantPart* other = part_of(invariant, q.atom.predicate);
        if (other == nullptr) continue;
        const Terms kp = key(*part, p.atom), kq = key(*other, q.atom);
        bool same_group = true;
        for (std::size_t i = 0; i < kp.size() && same_group; ++i) same_group = u.same(kp[i], kq[i]);
        if (same_group && apart_atoms(p.atom, q.atom)) return false;
      }
    }
    return true;
  }

  static bool needs(const bb::ActionSchema& action, const bb::Atom& atom) {
    return std::any_of(action.precondition.literals.begin(), action.precondition.literals.end(),
                       [&](const bb::Literal& l) { return l.positive && l.atom == atom; });
  }

  // Balanced: found. Unbalanced: refined candidates queued. Too heavy: dropped.
  void check(const Invariant& invariant, std::vector<Invariant>& found) {
    for (const bb::ActionSchema* action : actions_) {
      std::vector<const bb::Atom*> adds;
      for (const bb::Literal& e : action->effects)
        if (e.positive && part_of(invariant, e.atom.predicate) != nullptr) adds.push_back(&e.atom);
      for (std::size_t i = 0; i < adds.size(); ++i)
        for (std::size_t j = i + 1; j < adds.size(); ++j) {
          const std::pair<Terms, Terms> same_group{
              key(*part_of(invariant, adds[i]->predicate), *adds[i]),
              key(*part_of(invariant, adds[j]->predicate), *adds[j])};
          const std::pair<const bb::Atom*, const bb::Atom*> distinct{adds[i], adds[j]};
          const bb::Atom* both[] = {adds[i], adds[j]};
          if (possible(invariant, *action, {&same_group, 1}, both, &distinct)) return;  // too heavy
        }
      for (const bb::Atom* e : adds) {
        if (needs(*action, *e) || balanced(invariant, *action, *e, adds)) continue;
        if (!possible(invariant, *action, {}, {&e, 1}, nullptr)) continue;
        refine(invariant, *action, *e);
        return;
      }
    }
    bool counts = false;
    for (const InvariantPart& part : invariant.parts)
      counts = counts || part.counted != kNoPosition;
    if (counts || invariant.parts.size() > 1) found.push_back(invariant);
  }

  // Whether the action, when it makes `e` true, deletes an atom of e's
  // group that its precondition needs, and does not add that atom back.
  bool balanced(const Invariant& invariant, const bb::ActionSchema& action, const bb::Atom& e,
                std::span<const bb::Atom* const> adds) const {
    const Terms ke = key(*part_of(invariant, e.predicate), e);
    for (const bb::Literal& d : action.effects) {
      if (d.positive || !needs(action, d.atom)) continue;
      const InvariantPart* part = part_of(invariant, d.atom.predicate);
      if (part == nullptr || key(*part, d.atom) != ke) continue;
      bool kept_deleted = true;
      for (const bb::Atom* other : adds) {
        if (other == &e || other->predicate != d.atom.predicate) continue;
        const std::pair<Terms, Terms> same{d.atom.args, other->args};
        const bb::Atom* added = &e;
        if (possible(invariant, action, {&same, 1}, {&added, 1}, nullptr)) kept_deleted = false;
      }
      if (kept_deleted) return true;
    }
    return false;
  }

  // Candidates with one more part: an atom the action needs and deletes,
  // holding e's parameters.
  void refine(const Invariant& invariant, const bb::ActionSchema& action, const bb::Atom& e) {
    const Terms ke = key(*part_of(invariant, e.predicate), e);
    const std::size_t k = ke.size();
    for (const bb::Literal& d : action.effects) {
      if (d.positive || !needs(action, d.atom) || part_of(invariant, d.atom.predicate) != nullptr)
        continue;
      const std::size_t arity = d.atom.args.size();
      if (arity != k && arity != k + 1) continue;
      std::vector<std::uint32_t> order(k);
      std::vector<std::uint8_t> used(arity, 0);
      // Every injective placement of the parameters on equal terms.
      auto place = [&](auto& self, std::size_t i) -> void {
        if (i == k) {
          InvariantPart part{d.atom.predicate, order, kNoPosition};
          for (std::uint32_t p = 0; p < arity; ++p)
            if (used[p] == 0) part.counted = p;
          Invariant refined = invariant;
          refined.parts.push_back(std::move(part));
          push(std::move(refined));
          return;
        }
        for (std::uint32_t p = 0; p < arity; ++p) {
          if (used[p] != 0 || !(d.atom.args[p] == ke[i])) continue;
          used[p] = 1;
          order[i] = p;
          self(self, i + 1);
          used[p] = 0;
        }
      };
      place(place, 0);
    }
  }

  const bb::Domain& domain_;
  std::vector<const bb::ActionSchema*> actions_;
  std::vector<std::uint8_t> fluent_;
  std::deque<Invariant> open_;
  std::set<std::vector<InvariantPart>> seen_;
};

}  // namespace

std::vector<Invariant> find_invariants(const bb::Domain& domain) { return Synthesis(domain).run(); }

}  // namespace ipem::plugins::guides

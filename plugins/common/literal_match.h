#pragma once
// Cheap, conservative tests of whether two literals could be made to match,
// shared by the knowledge sources that look for producers (reduce) and
// clobberers (linearize). "Possibly" here errs towards yes: a candidate it
// lets through may still fail when the plan posts the bindings (the fix is
// then not applicable), but one it rejects could never be posted.

#include <array>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "blackboard/codesignation.h"
#include "blackboard/plan.h"
#include "blackboard/schema.h"

namespace ipem::plugins::common {

// A step whose effects may still support a precondition: a live primitive
// step that has not timed out (a timed-out step is about to be excised, and
// its ranges with it). The same steps can clobber (threats.h).
// Inline: every threat scan asks it of each step it passes.
inline bool can_produce(const blackboard::Plan& plan, blackboard::StepId step) {
  return plan.alive(step) && plan.kind(step) == blackboard::StepKind::kPrimitive &&
         plan.state(step) != blackboard::StepState::kTimedOut;
}

// Same predicate, sign and arity: what a producer's effect and the
// precondition it may support share before their arguments are compared.
inline bool same_kind(const blackboard::PlanLiteral& a, const blackboard::PlanLiteral& b) {
  return a.predicate == b.predicate && a.positive == b.positive && a.args.size() == b.args.size();
}

// Every pair a[i], b[i] necessarily codesignates. Sizes must agree.
bool necessarily_codesignate_all(const blackboard::Codesignation& bindings,
                                 std::span<const blackboard::VarId> a,
                                 std::span<const blackboard::VarId> b);

// Every pair a[i], b[i] possibly codesignates, and no two positions
// contradict each other: where a[i] and a[j] necessarily codesignate, b[i]
// and b[j] must possibly codesignate, and the other way round.
bool possibly_codesignate_all(const blackboard::Codesignation& bindings,
                              std::span<const blackboard::VarId> a,
                              std::span<const blackboard::VarId> b);

// The constants a literal's leading arguments are bound to, read once, so
// that a search over many candidate literals rules most out by comparing
// integers before it asks the codesignation: two different constants never
// codesignate, under either reading. Planning binds most arguments early,
// which makes this the test that settles most candidates in a long plan.
class BoundArguments {
 public:
  static constexpr std::size_t kCompared = 3;
  static constexpr blackboard::ObjectId kUnbound = std::numeric_limits<blackboard::ObjectId>::max();

  BoundArguments() { values_.fill(kUnbound); }
  BoundArguments(const blackboard::Codesignation& bindings,
                 std::span<const blackboard::VarId> args);
  // A ground atom's objects (the node of object o is o).
  static BoundArguments of_objects(std::span<const blackboard::ObjectId> objects);

  // Some position is bound to one constant here and another there.
  bool apart_from(const BoundArguments& other) const {
    for (std::size_t i = 0; i < kCompared; ++i)
      if (values_[i] != other.values_[i] && values_[i] != kUnbound && other.values_[i] != kUnbound)
        return true;
    return false;
  }

 private:
  std::array<blackboard::ObjectId, kCompared> values_;
};

// Whether a fresh instance of a schema literal's arguments (`terms` over
// `parameters`: a constant, or a parameter of its declared type) could
// codesignate position by position with `nodes`: a constant must possibly
// codesignate with its node, a parameter's type must fit an object the node
// may still denote, and a parameter used twice needs nodes that possibly
// codesignate.
bool fresh_terms_could_match(const blackboard::Plan& plan,
                             const std::vector<blackboard::Parameter>& parameters,
                             const std::vector<blackboard::Term>& terms,
                             std::span<const blackboard::VarId> nodes);

}  // namespace ipem::plugins::common

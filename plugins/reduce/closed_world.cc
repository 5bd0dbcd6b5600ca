#include "plugins/reduce/closed_world.h"

#include <algorithm>
#include <optional>

namespace ipem::plugins::reduce {
namespace {

namespace bb = ipem::blackboard;
using knowledge_sources::Fix;

// How the CWD stands against the precondition's atom.
struct CwdScan {
  bool blocked = false;                  // some live fact necessarily matches
  std::optional<bb::CwdFactId> choice;   // first fact leaving 2+ positions open
  std::vector<std::uint32_t> positions;  // its open positions
};

CwdScan scan_cwd(const bb::Plan& plan, const bb::PlanLiteral& needed) {
  CwdScan scan;
  for (bb::CwdFactId f = 0; f < plan.cwd_slot_count(); ++f) {
    const bb::GroundAtom& fact = plan.cwd_fact(f);
    if (!plan.cwd_fact_alive(f) || fact.predicate != needed.predicate ||
        fact.args.size() != needed.args.size())
      continue;
    std::optional<std::vector<std::uint32_t>> open = plan.open_positions(needed.args, f);
    if (!open) continue;
    if (open->empty()) {
      scan.blocked = true;
      return scan;
    }
    if (open->size() >= 2 && !scan.choice) {
      scan.choice = f;
      scan.positions = std::move(*open);
    }
  }
  return scan;
}

std::optional<bb::PlanLiteral> negative_precondition(const bb::Plan& plan, bb::StepId consumer,
                                                     std::uint32_t precondition) {
  if (!plan.alive(consumer) || consumer == bb::kBeginStep ||
      precondition >= plan.preconditions(consumer).size())
    return std::nullopt;
  const bb::PlanLiteral needed = plan.preconditions(consumer)[precondition];
  if (needed.positive) return std::nullopt;
  return needed;
}

// Hands the separations chosen so far over to the range about to be made.
bool adopt_pending_choices(bb::Plan& plan, bb::ConstraintOwner pending) {
  if (pending == bb::kNoOwner) return true;
  std::vector<std::pair<bb::VarId, bb::VarId>> chosen;
  for (const bb::Plan::Constraint& c : plan.constraints())
    if (c.live && c.owner == pending) chosen.emplace_back(c.lhs, c.rhs);
  if (chosen.empty()) return true;
  plan.withdraw(pending);
  const bb::ConstraintOwner range = bb::range_owner(static_cast<bb::RangeId>(plan.range_count()));
  for (const auto& [lhs, rhs] : chosen)
    if (!plan.separate(lhs, rhs, range)) return false;
  return true;
}

}  // namespace

bb::ConstraintOwner pending_choice_owner(bb::StepId consumer, std::uint32_t precondition) {
  if (consumer >= (bb::StepId{1} << 21) || precondition >= 256) return bb::kNoOwner;
  return kFirstPendingOwner + (consumer << 8 | precondition);
}

void closed_world_fixes(const bb::Plan& plan, bb::StepId consumer, std::uint32_t precondition,
                        std::uint32_t prior_kind, std::vector<Fix>& out) {
  const std::optional<bb::PlanLiteral> needed = negative_precondition(plan, consumer, precondition);
  if (!needed) return;
  const CwdScan scan = scan_cwd(plan, *needed);
  if (scan.blocked) return;
  if (!scan.choice) {
    out.push_back(Fix{prior_kind, {bb::kBeginStep, bb::kClosedWorldEffect, kNoChoice, 0}, true, 0});
    return;
  }
  if (pending_choice_owner(consumer, precondition) == bb::kNoOwner) return;
  for (std::uint32_t position : scan.positions) {
    // A separation that would leave the argument no object cannot be posted.
    if (plan.bindings().domain_size(needed->args[position]) < 2) continue;
    out.push_back(
        Fix{prior_kind, {bb::kBeginStep, bb::kClosedWorldEffect, *scan.choice, position}, true, 0});
  }
}

bool apply_closed_world(bb::Plan& plan, bb::StepId consumer, std::uint32_t precondition,
                        std::uint32_t fact, std::uint32_t position) {
  const std::optional<bb::PlanLiteral> needed = negative_precondition(plan, consumer, precondition);
  if (!needed) return false;
  const bb::ConstraintOwner pending = pending_choice_owner(consumer, precondition);
  CwdScan scan = scan_cwd(plan, *needed);
  if (scan.blocked) return false;
  if (fact == kNoChoice) {
    if (scan.choice) return false;  // the bindings have changed: a choice is due
  } else {
    if (scan.choice != fact || pending == bb::kNoOwner ||
        std::find(scan.positions.begin(), scan.positions.end(), position) == scan.positions.end())
      return false;
    if (!plan.separate(needed->args[position], plan.cwd_fact(fact).args[position], pending))
      return false;
    scan = scan_cwd(plan, *needed);
    if (scan.blocked) return false;
    if (scan.choice) return true;  // narrowed; the next fact's choice is the next fix
  }
  return adopt_pending_choices(plan, pending) &&
         plan.add_closed_world_range(consumer, precondition).has_value();
}

}  // namespace ipem::plugins::reduce

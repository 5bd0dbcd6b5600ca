#include "conformance/changes.h"

#include <algorithm>
#include <optional>

#include "blackboard/ground_literal.h"

namespace ipem::conformance {
namespace {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;

using Changes = std::vector<PlanChange>;

std::string step_text(bb::StepId step) { return "s" + std::to_string(step); }

// Live steps other than BEGIN and END.
std::vector<bb::StepId> inner_steps(const bb::Plan& plan) {
  std::vector<bb::StepId> steps;
  for (bb::StepId step : plan.live_steps())
    if (step != bb::kBeginStep && step != bb::kEndStep) steps.push_back(step);
  return steps;
}

// The variable arguments of live steps, END's included.
std::vector<bb::VarId> variables(const bb::Plan& plan) {
  std::vector<bb::VarId> out;
  for (bb::StepId step : plan.live_steps())
    for (bb::VarId node : plan.args(step))
      if (!plan.bindings().is_constant(node) && !plan.bindings().value(node)) out.push_back(node);
  return out;
}

void orders(const bb::Plan& plan, Changes& out) {
  const std::vector<bb::StepId> steps = inner_steps(plan);
  std::size_t added = 0;
  for (bb::StepId a : steps) {
    for (bb::StepId b : steps)
      if (plan.possibly_before(a, b) && !plan.necessarily_before(a, b)) {
        out.push_back({"add the order " + step_text(a) + " < " + step_text(b),
                       [a, b](bb::Plan& p) { return p.add_order(a, b); }});
        ++added;
        break;
      }
    if (added == 3) break;
  }
  std::size_t removed = 0;
  for (const auto& [before, after] : plan.orders().edges()) {
    if (before == bb::kBeginStep || after == bb::kEndStep || removed == 2) continue;
    out.push_back({"remove the order " + step_text(before) + " < " + step_text(after),
                   [before, after](bb::Plan& p) { return p.remove_order(before, after); }});
    ++removed;
  }
}

void bindings(const bb::Plan& plan, Changes& out) {
  const bb::Codesignation& store = plan.bindings();
  const std::vector<bb::VarId> vars = variables(plan);
  std::size_t to_object = 0, apart = 0;
  for (bb::VarId v : vars) {
    if (store.domain_size(v) < 2) continue;
    const bb::VarId object = store.domain(v).front();
    if (to_object < 3) {
      out.push_back({"bind ?" + std::to_string(v) + " to object " + std::to_string(object),
                     [v, object](bb::Plan& p) { return p.codesignate(v, object); }});
      ++to_object;
    }
    if (apart < 2) {
      out.push_back({"separate ?" + std::to_string(v) + " from object " + std::to_string(object),
                     [v, object](bb::Plan& p) { return p.separate(v, object); }});
      ++apart;
    }
  }
  // Two variables of different steps.
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < vars.size() && pairs < 3; ++i)
    for (std::size_t j = i + 1; j < vars.size() && pairs < 3; ++j) {
      const bb::VarId a = vars[i], b = vars[j];
      const auto origin_a = plan.variable_origin(a), origin_b = plan.variable_origin(b);
      if (!origin_a || !origin_b || origin_a->first == origin_b->first ||
          store.necessarily_codesignate(a, b) || !store.possibly_codesignate(a, b))
        continue;
      const bool equal = pairs++ % 2 == 0;
      out.push_back(
          {std::string(equal ? "codesignate" : "separate") + " ?" + std::to_string(a) + " and ?" +
               std::to_string(b),
           [a, b, equal](bb::Plan& p) { return equal ? p.codesignate(a, b) : p.separate(a, b); }});
    }
  std::vector<bb::ConstraintOwner> owners;
  for (const bb::Plan::Constraint& c : plan.constraints())
    if (c.live && c.owner != bb::kNoOwner &&
        std::find(owners.begin(), owners.end(), c.owner) == owners.end())
      owners.push_back(c.owner);
  for (std::size_t i = 0; i < owners.size() && i < 3; ++i) {
    const bb::ConstraintOwner owner =
        owners[i * owners.size() / std::min<std::size_t>(3, owners.size())];
    out.push_back({"withdraw the bindings of owner " + std::to_string(owner),
                   [owner](bb::Plan& p) { return p.withdraw(owner); }});
  }
  for (bb::VarId node = 0, settled = 0; node < store.node_count() && settled < 2; ++node)
    if (store.declared_ivar(node) && store.is_ivar(node)) {
      out.push_back({"settle the Ivar ?" + std::to_string(node),
                     [node](bb::Plan& p) { return p.settle_ivar(node); }});
      ++settled;
    }
  for (bb::VarId v : vars)
    if (const bb::TypeSpec* type = plan.variable_type(v)) {
      out.push_back({"add a variable", [type](bb::Plan& p) {
                       p.add_variable(*type);
                       return true;
                     }});
      break;
    }
}

bool supported(const bb::Plan& plan, bb::StepId consumer, std::uint32_t precondition) {
  for (bb::RangeId r : plan.ranges_consumed_by(consumer))
    if (plan.range_alive(r) && plan.range(r).precondition == precondition) return true;
  return false;
}

void ranges(const bb::Plan& plan, Changes& out) {
  std::size_t added = 0;
  for (bb::StepId consumer : plan.live_steps()) {
    if (consumer == bb::kBeginStep || plan.kind(consumer) == bb::StepKind::kCompound) continue;
    const std::span<const bb::PlanLiteral> needed = plan.preconditions(consumer);
    for (std::uint32_t i = 0; i < needed.size() && added < 3; ++i) {
      if (supported(plan, consumer, i)) continue;
      for (bb::StepId producer : plan.live_steps()) {
        if (producer == consumer || producer == bb::kEndStep ||
            (producer != bb::kBeginStep && !plan.possibly_before(producer, consumer)))
          continue;
        const std::span<const bb::PlanLiteral> effects = plan.effects(producer);
        std::optional<std::uint32_t> match;
        for (std::uint32_t e = 0; e < effects.size() && !match; ++e)
          if (effects[e].predicate == needed[i].predicate &&
              effects[e].positive == needed[i].positive &&
              effects[e].args.size() == needed[i].args.size() &&
              (producer != bb::kBeginStep || plan.cwd_fact_alive(e)))
            match = e;
        if (!match) continue;
        const std::uint32_t effect = *match;
        out.push_back({"add a range from " + step_text(producer) + " to " + step_text(consumer),
                       [producer, effect, consumer, i](bb::Plan& p) {
                         return p.add_range(producer, effect, consumer, i).has_value();
                       }});
        ++added;
        break;
      }
    }
    if (added == 3) break;
  }
  std::vector<bb::RangeId> live;
  for (bb::RangeId r = 0; r < plan.range_count(); ++r)
    if (plan.range_alive(r)) live.push_back(r);
  for (std::size_t k = 0; k < live.size() && k < 3; ++k) {
    const bb::RangeId r = live[k * live.size() / std::min<std::size_t>(3, live.size())];
    out.push_back(
        {"remove the range r" + std::to_string(r), [r](bb::Plan& p) { return p.remove_range(r); }});
  }
}

void world(const bb::Plan& plan, Changes& out) {
  std::vector<bb::GroundAtom> facts;
  // The atom a closed-world range relies on being absent, an effect some
  // step predicts, and a fact of the CWD with its first object changed.
  for (bb::RangeId r : plan.ranges_produced_by(bb::kBeginStep))
    if (plan.closed_world(r))
      if (auto atom = bb::ground_literal(plan, plan.consumed_literal(r));
          atom && !plan.in_cwd(*atom)) {
        facts.push_back(*atom);
        break;
      }
  for (bb::StepId step : inner_steps(plan)) {
    for (const bb::PlanLiteral& effect : plan.effects(step))
      if (auto atom = bb::ground_literal(plan, effect);
          effect.positive && atom && !plan.in_cwd(*atom)) {
        facts.push_back(*atom);
        break;
      }
    if (facts.size() >= 2) break;
  }
  const std::size_t objects = plan.problem().objects.size();
  for (bb::CwdFactId f = 0; f < plan.cwd_slot_count() && objects > 1; ++f) {
    if (!plan.cwd_fact_alive(f) || plan.cwd_fact(f).args.empty()) continue;
    bb::GroundAtom atom = plan.cwd_fact(f);
    atom.args[0] = static_cast<bb::ObjectId>((atom.args[0] + 1) % objects);
    if (plan.in_cwd(atom)) continue;
    facts.push_back(atom);
    break;
  }
  for (const bb::GroundAtom& atom : facts)
    out.push_back({"the world adds a fact of predicate " + std::to_string(atom.predicate),
                   [atom](bb::Plan& p) { return p.add_cwd_fact(atom).has_value(); }});
  // Two facts some range relies on, one that none does.
  std::size_t with_ranges = 0, without = 0;
  for (bb::CwdFactId f = 0; f < plan.cwd_slot_count(); ++f) {
    if (!plan.cwd_fact_alive(f)) continue;
    const bool relied_on = !plan.ranges_from_cwd_fact(f).empty();
    if (relied_on ? with_ranges++ >= 2 : without++ >= 1) continue;
    const bb::GroundAtom atom = plan.cwd_fact(f);
    out.push_back({"the world removes the fact in slot " + std::to_string(f),
                   [atom](bb::Plan& p) { return p.remove_cwd_fact(atom); }});
  }
}

void steps(const bb::Plan& plan, Changes& out) {
  const bb::Domain& domain = plan.domain();
  std::size_t states = 0;
  for (bb::StepId step : inner_steps(plan)) {
    if (plan.kind(step) != bb::StepKind::kPrimitive || states >= 3) continue;
    const bb::StepState now = plan.state(step);
    if (now == bb::StepState::kTimedOut) continue;
    for (bb::StepState next : {bb::StepState::kExecuting, bb::StepState::kTimedOut}) {
      if (next <= now) continue;
      out.push_back({"set " + step_text(step) + " " + std::string(bb::to_string(next)),
                     [step, next](bb::Plan& p) { return p.set_step_state(step, next); }});
      ++states;
    }
  }
  std::size_t fresh = 0;
  for (bb::ActionId a = 0; a < domain.actions.size() && fresh < 2; ++a) {
    if (domain.symbols.name(domain.actions[a].name).starts_with("__")) continue;
    out.push_back({"add a step of action " + std::to_string(a),
                   [a](bb::Plan& p) { return p.add_primitive_step(a).has_value(); }});
    ++fresh;
  }
  // Steps bound as they come: to an existing step's arguments, and to the
  // first object each of them may denote.
  for (bb::StepId step : inner_steps(plan)) {
    if (plan.kind(step) != bb::StepKind::kPrimitive || plan.args(step).empty()) continue;
    const bb::ActionId action = plan.schema(step);
    const std::vector<bb::VarId> args(plan.args(step).begin(), plan.args(step).end());
    out.push_back(
        {"add a step bound to " + step_text(step) + "'s arguments",
         [action, args](bb::Plan& p) { return p.add_primitive_step(action, args).has_value(); }});
    std::vector<bb::VarId> objects;
    for (bb::VarId node : args) {
      const std::vector<bb::ObjectId> can = plan.bindings().domain(node);
      objects.push_back(can.empty() ? bb::kFreshVariable : can.front());
    }
    out.push_back({"add a step bound to objects", [action, objects](bb::Plan& p) {
                     return p.add_primitive_step(action, objects).has_value();
                   }});
    break;
  }
  const std::vector<bb::StepId> inner = inner_steps(plan);
  for (std::size_t k = 0; k < inner.size() && k < 2; ++k) {
    const bb::StepId step = inner[k * inner.size() / std::min<std::size_t>(2, inner.size())];
    out.push_back(
        {"remove " + step_text(step), [step](bb::Plan& p) { return p.remove_step(step); }});
  }
}

void fixes(const bb::Plan& plan, const SampleSet& samples, Changes& out) {
  for (const ks::GuardedKnowledgeSource& source : samples.builtin_sources()) {
    std::vector<ks::Flaw> flaws;
    if (source.detect(plan, {0, static_cast<bb::StepId>(plan.step_count())}, flaws)) continue;
    for (std::size_t k = 0; k < flaws.size() && k < 2; ++k) {
      const ks::Flaw flaw = flaws[k * flaws.size() / std::min<std::size_t>(2, flaws.size())];
      const ks::FixesOutcome outcome = source.fixes(plan, flaw);
      for (std::size_t f = 0; f < outcome.fixes.size() && f < 2; ++f) {
        const ks::Fix fix = outcome.fixes[f];
        const ks::GuardedKnowledgeSource* ks = &source;
        out.push_back({"the " + source.info().name + " fix " + std::to_string(f) + " of '" +
                           source.describe(plan, flaw) + "'",
                       [ks, flaw, fix](bb::Plan& p) {
                         return ks->apply(p, flaw, fix).status == ks::ApplyStatus::kApplied;
                       }});
      }
    }
  }
}

}  // namespace

std::vector<PlanChange> sample_changes(const bb::Plan& plan, const SampleSet& samples,
                                       std::size_t limit) {
  std::vector<Changes> kinds(6);
  orders(plan, kinds[0]);
  bindings(plan, kinds[1]);
  ranges(plan, kinds[2]);
  world(plan, kinds[3]);
  steps(plan, kinds[4]);
  fixes(plan, samples, kinds[5]);
  // Round robin over the kinds, so that a small limit still covers each.
  std::vector<PlanChange> out;
  for (std::size_t round = 0; out.size() < limit; ++round) {
    bool any = false;
    for (Changes& kind : kinds)
      if (round < kind.size() && out.size() < limit) {
        out.push_back(std::move(kind[round]));
        any = true;
      }
    if (!any) break;
  }
  return out;
}

}  // namespace ipem::conformance

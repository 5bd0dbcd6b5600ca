// The paper's two examples, run by the executive with each shipped strategy,
// checked as the paper tells them: every plan of Figure 1 (i-iv: its
// steps, orders and ranges, at the moments the paper draws them) and the
// decisions between them (section 4), and Figure 2's dinner (section 5):
// ASK executed and ordered before GET, the flaws held until the answer is
// sensed, and their return once it is.

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "blackboard/plan_names.h"
#include "knowledge_sources/flaw_classes.h"
#include "knowledge_sources/guard.h"
#include "scheduler/executive.h"
#include "scheduler/executive_test_support.h"  // tests/scheduler

namespace ipem::scheduler {
namespace {

namespace bb = ipem::blackboard;
namespace ks = ipem::knowledge_sources;
using testing::ExecutiveRun;
using testing::Expected;
using testing::find_event;
using testing::scenario_path;
using Kind = TraceEvent::Kind;
using Lines = std::set<std::string>;

// A plan as the paper draws it: its live primitive steps, the orders
// between them, and its ranges, one line each.
Lines drawing(const bb::Plan& plan) {
  const bb::PlanNamer names(plan);
  Lines out;
  std::vector<bb::StepId> steps;
  for (bb::StepId s : plan.live_steps())
    if (plan.kind(s) == bb::StepKind::kPrimitive) steps.push_back(s);
  for (bb::StepId s : steps) out.insert("step " + names.step(s));
  for (bb::StepId a : steps)
    for (bb::StepId b : steps)
      if (plan.necessarily_before(a, b))
        out.insert("order " + names.step(a) + " < " + names.step(b));
  for (bb::RangeId r = 0; r < plan.range_count(); ++r)
    if (plan.range_alive(r))
      out.insert("range " + names.step(plan.range(r).producer) + " -" +
                 names.literal(plan.consumed_literal(r)) + "-> " +
                 names.step(plan.range(r).consumer));
  return out;
}

std::string show(const Lines& lines) {
  std::string out;
  for (const std::string& line : lines) out += "\n    " + line;
  return out;
}

// The executive's run of a scenario with the plan drawn at every event.
struct DrawnRun {
  explicit DrawnRun(const std::string& scenario, const std::string& strategy)
      : run(sim::read_scenario(scenario_path(scenario)), strategy) {}

  ExecutiveRun run;
  std::vector<Lines> drawn;  // drawn[i]: the plan when trace[i] happened

  const ExecutionResult& go() {
    run.watch = [this](const TraceEvent&, const bb::Plan& plan) { drawn.push_back(drawing(plan)); };
    return run.run();
  }
};

// The index of the first event at or after `from` that matches; the
// trace's size when none does.
std::size_t index_of(const std::vector<TraceEvent>& trace, std::size_t from,
                     const Expected& expected) {
  return find_event(trace, from, expected) - 1;
}

std::string strategy_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = info.param;
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

// ---- Figure 1 (section 4) ----

// Paper section 4, in the order the paper tells it.
const std::vector<Expected> kFigureOneStory = {
    // The baby moves d onto r1 before execution starts: the range that
    // relied on (clear r1) is excised, then (clear r2) supports the move.
    {Kind::kObserved, {"+(on d r1)", "exogenous"}},
    {Kind::kCommitment, {"unsupported-range", "clear(r1)", "-> excise"}},
    {Kind::kDecision, {"unsupported-precondition", "clear(", "-> prior"}},
    // The baby moves a onto u2: two unsupported ranges, both excised.
    {Kind::kObserved, {"+(on a u2)", "exogenous"}},
    {Kind::kCommitment, {"unsupported-range", "-> excise"}},
    {Kind::kCommitment, {"unsupported-range", "-> excise"}},
    // (clear u2) by reduction parallel on the move of a, (a on u2) by prior.
    {Kind::kDecision, {"clear(u2)", "-> parallel"}},
    {Kind::kStarted, {"(move a u2 c)"}},
    // Picking a up clears u2: the range is extended to BEGIN.
    {Kind::kObserved, {"+(clear u2)", "by (move a u2 c)"}},
    {Kind::kDecision, {"unextended-range", "clear(u2)", "-> extend"}},
    // The manipulator bumps into d and r1; the move times out, is excised,
    // and new reductions repair the plan.
    {Kind::kObserved, {"+(on d c)", "by (move a u2 c)"}},
    {Kind::kTimedOut, {"(move a u2 c)"}},
    {Kind::kCommitment, {"timed-out-action", "move(a, u2, c)", "-> excise"}},
    {Kind::kDecision, {"unsupported-precondition", "-> new"}},
    {Kind::kDone, {"goals achieved"}},
};

class FigureOne : public ::testing::TestWithParam<std::string> {};

TEST_P(FigureOne, TheFourPlansAndTheDecisionsBetweenThemAreThePapers) {
  DrawnRun drawn("figure1.scenario", GetParam());
  const ExecutionResult& result = drawn.go();
  const ExecutiveRun& run = drawn.run;
  ASSERT_EQ(result.outcome, ExecutionOutcome::kGoalsAchieved) << result.message << "\n"
                                                              << run.dump();
  testing::expect_in_order(run, kFigureOneStory);
  if (::testing::Test::HasFatalFailure()) return;
  const std::vector<TraceEvent>& trace = run.trace;
  const std::size_t n = trace.size();

  // i: the first plan, (move a b c) in parallel with (move u2 t5 r1), every
  // precondition resting on the world; the baby's first change comes now.
  const std::size_t baby = index_of(trace, 0, {Kind::kObserved, {"exogenous"}});
  ASSERT_LT(baby, n);
  EXPECT_EQ(
      drawn.drawn[baby],
      (Lines{"step move(a, b, c)", "step move(u2, t5, r1)", "range BEGIN -on(a, b)-> move(a, b, c)",
             "range BEGIN -clear(a)-> move(a, b, c)", "range BEGIN -clear(c)-> move(a, b, c)",
             "range BEGIN -on(u2, t5)-> move(u2, t5, r1)",
             "range BEGIN -clear(u2)-> move(u2, t5, r1)",
             "range BEGIN -clear(r1)-> move(u2, t5, r1)",
             "range move(a, b, c) -on(a, c)-> END(u2, r1)",
             "range move(u2, t5, r1) -on(u2, r1)-> END(u2, r1)"}))
      << "plan i:" << show(drawn.drawn[baby]);

  // ii: d on r1, the range on (clear r1) excised and (clear r2) taken by
  // reduction prior; the baby's second change comes now.
  const std::size_t excised = index_of(trace, baby, {Kind::kCommitment, {"clear(r1)", "excise"}});
  const std::size_t prior_r2 =
      index_of(trace, excised, {Kind::kDecision, {"unsupported-precondition", "clear(", "prior"}});
  const std::size_t baby_again = index_of(trace, excised, {Kind::kObserved, {"exogenous"}});
  ASSERT_LT(baby_again, n);
  EXPECT_LT(prior_r2, baby_again);
  EXPECT_EQ(
      drawn.drawn[baby_again],
      (Lines{"step move(a, b, c)", "step move(u2, t5, r2)", "range BEGIN -on(a, b)-> move(a, b, c)",
             "range BEGIN -clear(a)-> move(a, b, c)", "range BEGIN -clear(c)-> move(a, b, c)",
             "range BEGIN -on(u2, t5)-> move(u2, t5, r2)",
             "range BEGIN -clear(u2)-> move(u2, t5, r2)",
             "range BEGIN -clear(r2)-> move(u2, t5, r2)",
             "range move(a, b, c) -on(a, c)-> END(u2, r2)",
             "range move(u2, t5, r2) -on(u2, r2)-> END(u2, r2)"}))
      << "plan ii:" << show(drawn.drawn[baby_again]);

  // iii: a on u2 breaks both moves; (a on b) and (clear u2) are excised,
  // (a on u2) is a reduction prior at BEGIN, (clear u2) a reduction
  // parallel on the move of a, now necessarily before the other move.
  const std::size_t on_a_b =
      index_of(trace, baby_again, {Kind::kCommitment, {"on(a, b)", "excise"}});
  const std::size_t clear_u2 =
      index_of(trace, baby_again, {Kind::kCommitment, {"clear(u2)", "excise"}});
  const std::size_t execute_a =
      index_of(trace, baby_again, {Kind::kCommitment, {"unexecuted-action", "move(a, u2, c)"}});
  ASSERT_LT(execute_a, n);
  EXPECT_LT(std::max(on_a_b, clear_u2), execute_a);
  const std::size_t prior_on_a_u2 =
      index_of(trace, std::max(on_a_b, clear_u2), {Kind::kDecision, {"on(a, ?", "-> prior"}});
  const std::size_t parallel_u2 =
      index_of(trace, std::max(on_a_b, clear_u2), {Kind::kDecision, {"clear(u2)", "-> parallel"}});
  EXPECT_LT(prior_on_a_u2, execute_a);
  EXPECT_LT(parallel_u2, execute_a);
  EXPECT_EQ(
      drawn.drawn[execute_a - 1],
      (Lines{"step move(a, u2, c)", "step move(u2, t5, r2)",
             "order move(a, u2, c) < move(u2, t5, r2)", "range BEGIN -on(a, u2)-> move(a, u2, c)",
             "range BEGIN -clear(a)-> move(a, u2, c)", "range BEGIN -clear(c)-> move(a, u2, c)",
             "range move(a, u2, c) -clear(u2)-> move(u2, t5, r2)",
             "range BEGIN -on(u2, t5)-> move(u2, t5, r2)",
             "range BEGIN -clear(r2)-> move(u2, t5, r2)",
             "range move(a, u2, c) -on(a, c)-> END(u2, r2)",
             "range move(u2, t5, r2) -on(u2, r2)-> END(u2, r2)"}))
      << "plan iii:" << show(drawn.drawn[execute_a - 1]);

  // iv: the move picks a up ((clear u2) extended to BEGIN), bumps into d
  // and r1 and times out; once excised, (a on c) of END is fixed with two
  // reductions new (a from where it fell, d off c) and reductions prior.
  const std::size_t failed_excised =
      index_of(trace, execute_a, {Kind::kCommitment, {"timed-out-action", "move(a, u2, c)"}});
  const std::size_t next_execution =
      index_of(trace, failed_excised, {Kind::kCommitment, {"unexecuted-action"}});
  ASSERT_LT(next_execution, n);
  std::vector<std::string> reductions_new;
  std::size_t reductions_prior = 0;
  for (std::size_t i = failed_excised; i < next_execution; ++i) {
    if (trace[i].kind != Kind::kDecision) continue;
    if (trace[i].text.ends_with("-> new")) reductions_new.push_back(trace[i].text);
    if (trace[i].text.ends_with("-> prior")) ++reductions_prior;
  }
  ASSERT_EQ(reductions_new.size(), 2u) << run.dump();
  EXPECT_NE(reductions_new[0].find("on(a, c) of s1 END"), std::string::npos) << reductions_new[0];
  EXPECT_NE(reductions_new[1].find("clear(c) of"), std::string::npos) << reductions_new[1];
  EXPECT_GE(reductions_prior, 3u);
  // Where d goes is the search's choice among the free places of r.
  const Lines& iv = drawn.drawn[next_execution - 1];
  std::string d_to;
  for (const std::string& line : iv)
    if (line.starts_with("step move(d, c, ")) d_to = line.substr(16, line.size() - 17);
  EXPECT_TRUE(d_to == "r1" || d_to == "r3") << "plan iv:" << show(iv);
  const std::string move_d = "move(d, c, " + d_to + ")";
  EXPECT_EQ(
      iv,
      (Lines{"step move(a, t3, c)", "step " + move_d, "step move(u2, t5, r2)",
             "order " + move_d + " < move(a, t3, c)", "range BEGIN -on(a, t3)-> move(a, t3, c)",
             "range BEGIN -clear(a)-> move(a, t3, c)",
             "range " + move_d + " -clear(c)-> move(a, t3, c)", "range BEGIN -on(d, c)-> " + move_d,
             "range BEGIN -clear(d)-> " + move_d, "range BEGIN -clear(" + d_to + ")-> " + move_d,
             "range BEGIN -on(u2, t5)-> move(u2, t5, r2)",
             "range BEGIN -clear(u2)-> move(u2, t5, r2)",
             "range BEGIN -clear(r2)-> move(u2, t5, r2)",
             "range move(a, t3, c) -on(a, c)-> END(u2, r2)",
             "range move(u2, t5, r2) -on(u2, r2)-> END(u2, r2)"}))
      << "plan iv:" << show(iv);

  // The world agrees: a on c, u2 on r2; and the plan was repaired, never
  // made again.
  const sim::World& world = run.simulator->world();
  const auto atom = [&](std::string_view predicate, std::vector<std::string_view> args) {
    const bb::Domain& domain = run.scenario.task->domain;
    bb::GroundAtom out{0, {}};
    for (bb::PredicateId p = 0; p < domain.predicates.size(); ++p)
      if (domain.symbols.name(domain.predicates[p].name) == predicate) out.predicate = p;
    for (std::string_view name : args)
      for (bb::ObjectId o = 0; o < run.scenario.task->problem.objects.size(); ++o)
        if (domain.symbols.name(run.scenario.task->problem.objects[o].name) == name)
          out.args.push_back(o);
    return out;
  };
  EXPECT_TRUE(world.holds(atom("on", {"a", "c"})));
  EXPECT_TRUE(world.holds(atom("on", {"u2", "r2"})));
  EXPECT_EQ(result.restarts, 0u) << "the plan is repaired, never made again";
}

INSTANTIATE_TEST_SUITE_P(BothStrategies, FigureOne, ::testing::Values("best-first", "ipem"),
                         strategy_name);

// ---- Figure 2 (section 5) ----

// Every flaw of a plan, as the executive's knowledge sources find it and
// the strategy rates it: held (Strategy::ready says no) or not.
struct Rated {
  std::string flaw_class;
  ks::Flaw flaw;
  std::string text;
  bool held = false;
};

class FigureTwo : public ::testing::TestWithParam<std::string> {};

TEST_P(FigureTwo, AskRunsBeforeGetWhoseHeldFlawsReturnOnceTheAnswerIsSensed) {
  // The sources and strategy the run uses, to rate the plan after every cycle.
  ks::Registry registry;
  plugins::register_builtin_plugins(registry);
  const std::shared_ptr<ks::Strategy> strategy =
      registry.create_strategy(*registry.find_strategy(GetParam()), {});
  const std::vector<ks::GuardedKnowledgeSource> sources = ks::make_guarded_knowledge_sources(
      registry, strategy->search_settings().knowledge_source_settings);
  std::map<std::uint64_t, std::vector<Rated>> rated;  // by cycle
  ExecutiveOptions options;
  options.after_cycle = [&](const bb::Plan& plan, std::uint64_t cycle, sim::Time) {
    std::vector<Rated>& out = rated[cycle];
    for (const ks::GuardedKnowledgeSource& source : sources) {
      std::vector<ks::Flaw> flaws;
      EXPECT_FALSE(source.detect(plan, {0, static_cast<bb::StepId>(plan.step_count())}, flaws));
      for (const ks::Flaw& flaw : flaws) {
        const ks::FixedAgendaEntry task(flaw, source.info().flaw_class,
                                        source.fixes(plan, flaw).fixes);
        out.push_back({source.info().flaw_class, flaw, source.describe(plan, flaw),
                       !strategy->ready(plan, task)});
      }
    }
  };
  ExecutiveRun run(sim::read_scenario(scenario_path("dinner.scenario")), GetParam(), {},
                   std::move(options));
  // The paper's plan when ASK is executed: ASK, GET ?meal, DINE; and after.
  bb::StepId ask = bb::kNoStep, get = bb::kNoStep;
  bool ask_before_get = false;
  bool meal_is_thing = false;
  run.watch = [&](const TraceEvent& event, const bb::Plan& plan) {
    if (event.kind != Kind::kCommitment || event.text.find("ask(sandy") == std::string::npos ||
        event.text.find("unexecuted-action") == std::string::npos)
      return;
    for (bb::StepId s : plan.live_steps()) {
      const std::string name = plan.step_name(s);
      if (name.starts_with("ask(")) ask = s;
      if (name.starts_with("get(")) get = s;
    }
    if (ask == bb::kNoStep || get == bb::kNoStep) return;
    ask_before_get = plan.necessarily_before(ask, get);
    // GET's meal codesignates with ASK's Ivar: it cannot be expanded yet.
    meal_is_thing = plan.bindings().necessarily_codesignate(plan.args(get)[0], plan.args(ask)[1]) &&
                    plan.bindings().is_ivar(plan.args(get)[0]);
  };
  const ExecutionResult& result = run.run();
  ASSERT_EQ(result.outcome, ExecutionOutcome::kGoalsAchieved) << result.message << "\n"
                                                              << run.dump();
  testing::expect_in_order(run,
                           {
                               {Kind::kCommitment, {"unexecuted-action", "ask(sandy"}},
                               {Kind::kStarted, {"(ask sandy ?)"}},
                               {Kind::kWaiting, {}},
                               {Kind::kSensed, {"fondue"}},
                               {Kind::kObserved, {"+(likes sandy fondue)"}},
                               {Kind::kDecision, {"unextended-range", "likes(sandy", "-> extend"}},
                               {Kind::kDecision, {"unexpanded-action", "get(", "-> method"}},
                               {Kind::kStarted, {"(order-formal chalet fondue)"}},
                               {Kind::kStarted, {"(dine sandy fondue)"}},
                               {Kind::kDone, {"goals achieved"}},
                           });
  ASSERT_NE(get, bb::kNoStep) << run.dump();
  EXPECT_TRUE(ask_before_get) << "ASK is executed and made necessarily before GET meal";
  EXPECT_TRUE(meal_is_thing) << "GET's meal is ASK's thing, an Ivar, until the answer";

  // While ASK runs, every flaw left is held, GET's expansion among them.
  const std::vector<TraceEvent>& trace = run.trace;
  const std::size_t waiting = index_of(trace, 0, {Kind::kWaiting, {}});
  const std::size_t sensed = index_of(trace, 0, {Kind::kSensed, {}});
  ASSERT_LT(sensed, trace.size());
  const std::vector<Rated>& held = rated[trace[waiting].cycle];
  ASSERT_FALSE(held.empty());
  bool get_held = false;
  for (const Rated& r : held) {
    EXPECT_TRUE(r.held) << r.text << " is not held while ASK runs";
    get_held =
        get_held || (r.flaw_class == knowledge_sources::kUnexpandedAction && r.flaw.key[0] == get);
  }
  EXPECT_TRUE(get_held) << "GET's expansion is held until the answer";
  // No expansion of GET before the answer.
  EXPECT_LT(sensed, index_of(trace, 0, {Kind::kDecision, {"get("}}));
  // Once the answer is sensed (and the range extended to it), each held
  // flaw returns: a later cycle rates it ready, before it is fixed.
  for (const Rated& was : held) {
    bool returned = false;
    for (const auto& [cycle, flaws] : rated) {
      if (cycle <= trace[sensed].cycle) continue;
      for (const Rated& now : flaws) returned = returned || (now.flaw == was.flaw && !now.held);
    }
    EXPECT_TRUE(returned) << was.text << " never returned after the answer";
  }
}

INSTANTIATE_TEST_SUITE_P(BothStrategies, FigureTwo, ::testing::Values("best-first", "ipem"),
                         strategy_name);

}  // namespace
}  // namespace ipem::scheduler

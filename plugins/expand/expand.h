#pragma once
// `expand` (paper 3.2.3): the unexpanded-action flaw, a compound step,
// fixed by replacing it with an instance of one of its task's methods.
//
// Flaw: a live compound step (a live one is never expanded: expansion takes
// it out of the active plan).
//   Flaw::key = {step, 0, 0, 0}, anchored at the step.
//
// Fixes (Fix::kind 0, "method"): one per method of the step's compound task
// whose :task arguments possibly codesignate with the step's arguments (a
// constant must possibly codesignate with the argument, a parameter's type
// must fit an object the argument may denote; an unsensed Ivar codesignates
// with no constant, so a method that would bind it waits until the answer
// is known). Data {method}; cost = the number of subtasks.
//
// A step no method fits has no fix: a dead end on purpose
// (KnowledgeSourceInfo::may_report_dead_ends).
//
// apply, all through Plan's mutators:
//   1. one fresh variable per method parameter (Plan::add_variable), shared
//      by everything below;
//   2. the method's :task arguments codesignated with the step's arguments,
//      and the network's :constraints (= / !=), owned by the compound step
//      (which never dies, so they last as long as the expansion);
//   3. one step per subtask, primitive or compound, its arguments bound to
//      the subtask's terms, and the network's orderings among them;
//   4. for a method with a precondition, one step of its synthetic action
//      `__method_precondition_<method>` over the method's variables
//      (blackboard/method_preconditions.h), ordered before every child
//      and after every explicit predecessor of the compound (and before its
//      explicit successors when there are no children), so the
//      precondition is protected right before the first subtask;
//   5. Plan::expand(step, method, children), which hands the compound's
//      orders on to the children and takes it out of the active plan.
// The paper moves "the ranges attached to it" to the right steps of the
// expansion; compound steps here have no preconditions and no effects, so
// no range can attach to one (asserted). apply throws std::logic_error for
// a method with a precondition when prepare_hierarchical_task was not run
// on the task: that is a bug of the host, not a fix that does not apply.
//
// Detection is anchored at the steps changed themselves.

#include "knowledge_sources/plugin_api.h"

namespace ipem::plugins::expand {

inline constexpr std::uint32_t kMethod = 0;  // the one Fix::kind

knowledge_sources::KnowledgeSourceInfo expand_info();
knowledge_sources::KnowledgeSourceFactory expand_factory();

}  // namespace ipem::plugins::expand

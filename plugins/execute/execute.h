#pragma once
// `execute` (paper 3.3.2): the unexecuted-action flaw, a step ready to be
// started in the world, fixed by committing the plan to executing it.
//
// Flaw: a step A is ready when all the paper's conditions hold:
//   (a) A is live, primitive (so not BEGIN/END) and unexecuted;
//   (b) every precondition of A has a live range consumed by A, every such
//       range is produced by BEGIN (a CWD fact or the closed world) and none
//       is unsupported (Plan::range_unsupported): A relies on the world as
//       it is, not on predicted effects;
//   (c) A comes immediately after executed steps: every live step necessarily
//       before A is BEGIN or has started (executing or timed out). An
//       unexpanded compound step before A blocks it;
//   (d) A is involved in no unresolved conflict (common/threats.h, as
//       linearize defines it; option `codesignation` chooses the reading and
//       must be linearize's option of that name, or a step could start
//       inside a conflict linearize has yet to resolve: the shipped
//       strategies set both, and `ipem` sets one from the other,
//       common::kConflictReadingAgreement): A clobbers no range, and no step
//       threatens a range A produces or consumes;
//   (e) no live executing step B possibly before A (in practice all of them:
//       execution ordered every parallel step after B) expects an effect that
//       can clobber one of A's effects: same predicate, opposite sign, atoms
//       that possibly codesignate. Their outcomes would race in the world;
// and every argument of A that is not an Ivar (ActionSchema::ivars)
// necessarily denotes one object (ground_arguments): the effector needs a
// ground action, and only an Ivar is left for the world to fill in.
//   Flaw::key = {A, 0, 0, 0}, anchored at A.
//
// Fix (Fix::kind indexes {"execute"}, cost 0):
//   execute  data {A}. Fix::backtrackable = false: the world cannot be
//            undone. apply, only if A is still ready:
//            1. add_order(A, B) for every live step B other than BEGIN, END
//               and A that is neither necessarily before nor necessarily
//               after A ("all parallel actions are made necessarily after
//               A": execution starts one step at a time);
//            2. codesignates each non-Ivar argument with its object, owned
//               by step_owner(A): the bindings came from A's ranges, which
//               go next, and must stay while A is in the plan;
//            3. removes the ranges A consumes: its preconditions were checked
//               as it started, and A's own deletions would otherwise make
//               them unsupported ranges;
//            4. set_step_state(A, kExecuting).
//            Calling the effector is not this knowledge source's job: the
//            executive does it when it commits the fix, with the ground
//            action built from ground_arguments.
//
// Detection is anchored at the candidates, the unexecuted steps whose every
// precondition a range from BEGIN supports (and the kept flaws), that the
// changes reach: their own record, orders, arguments or ranges, a touched
// step that could clobber one of their ranges, a range changed that one of
// their effects could clobber, an executing step touched (a ready step
// loses its readiness only to a threat that came, which, read possibly,
// comes only through an argument rebound and open now, as linearize reads
// it). An execution or an excision detects over the whole plan. Triggers: every kind but
// VariableAdded (a settled Ivar may make an argument ground).

#include <optional>
#include <vector>

#include "knowledge_sources/plugin_api.h"

namespace ipem::plugins::execute {

inline constexpr std::uint32_t kExecute = 0;  // Fix::kind, as in the info

knowledge_sources::KnowledgeSourceInfo execute_info();
knowledge_sources::KnowledgeSourceFactory execute_factory();

// The object each argument of `step` denotes, for the ground action the
// executive hands to its effector: the constant its class is bound to, or the
// one object the class may still denote. Nullopt for an Ivar parameter (the
// world fills it in), for an argument in an Ivar's class and for one that may
// still denote several objects. All nullopt for a step that is not primitive.
std::vector<std::optional<blackboard::ObjectId>> ground_arguments(const blackboard::Plan& plan,
                                                                  blackboard::StepId step);

}  // namespace ipem::plugins::execute

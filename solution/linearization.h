#pragma once
// The execution order of a finished plan's primitive steps. Without
// synthetic steps (synthetic_actions.h) it is blackboard::topological_order:
// among the steps whose predecessors are placed, the smallest id first.
//
// A method-precondition step is the planner's stand-in for the IPC 2020 rule
// that a method's precondition holds in the state right before the first
// step below it; the planner only knows that it holds at the stand-in. So
// that the two agree, the order defers a stand-in until no ordinary step is
// ready, and once one is placed it takes next, where it can, a step below
// the task whose method it checks (stand-ins have no effects, so the state
// at the stand-in is then the state before that step). Ready steps outside
// the method are placed in between only when nothing below it can come
// next; validate() then has the last word.

#include <vector>

#include "blackboard/plan.h"

namespace ipem::solution {

// The live primitive steps other than synthetic ones, in execution order.
// Throws std::logic_error if the orders are cyclic (an ill-formed plan).
std::vector<blackboard::StepId> execution_order(const blackboard::Plan& plan);

}  // namespace ipem::solution

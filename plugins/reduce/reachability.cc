#include "plugins/reduce/reachability.h"

namespace ipem::plugins::reduce {

RelaxedReachability::RelaxedReachability(const blackboard::PlanningTask& task)
    : exploration_(common::explore_relaxed(task)) {}

}  // namespace ipem::plugins::reduce

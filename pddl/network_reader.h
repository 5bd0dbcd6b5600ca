#pragma once
// Reads an HDDL task network (a method's, or the problem's :htn block):
// subtasks with their ids, ordering constraints and variable constraints.
// Refuses duplicate and unknown task ids and cyclic orderings, naming the
// cycle. Internal to pddl.

#include "blackboard/schema.h"
#include "pddl/body_reader.h"
#include "pddl/syntax.h"

namespace ipem::pddl {

// The network's parts as found by read_keywords; absent parts are null.
struct NetworkSyntax {
  KeywordValue subtasks;
  bool ordered = false;  // given as :ordered-subtasks / :ordered-tasks
  KeywordValue ordering;
  KeywordValue constraints;
};

// `reader` resolves terms in the network's scope; task ids (given and
// generated) are interned in `symbols`. The result's `parameters` is left
// empty for the caller to fill.
blackboard::TaskNetwork read_network(const BodyReader& reader, blackboard::SymbolTable& symbols,
                                     const NetworkSyntax& syntax);

}  // namespace ipem::pddl

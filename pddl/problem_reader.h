#pragma once
// Reads a parsed `(define (problem ...) ...)` form for a domain that was
// read before: objects, initial state, goal and the HDDL :htn block, each
// checked against the domain. Internal to pddl; the public entry
// is reader.h.

#include "blackboard/schema.h"
#include "pddl/reader.h"
#include "pddl/syntax.h"

namespace ipem::pddl {

// Names are interned in `domain.symbols`; nothing else of the domain changes.
blackboard::Problem read_problem_form(const Source& source, blackboard::Domain& domain,
                                      const Node& root, const ReadOptions& options);

}  // namespace ipem::pddl

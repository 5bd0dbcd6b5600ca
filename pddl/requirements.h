#pragma once
// The `:requirements` list: the supported flags are recorded, every other
// requirement is refused at its position. Internal to pddl.

#include "blackboard/schema.h"
#include "pddl/syntax.h"

namespace ipem::pddl {

// Reads `(:requirements :a :b ...)` (an empty list is fine) into `out`,
// appending to `out.declared` and setting the flags. `:hierarchy` and
// `:method-preconditions` imply nothing else; `:strips` is only recorded.
void read_requirements(const Source& source, const Node& section, blackboard::Requirements& out);

}  // namespace ipem::pddl

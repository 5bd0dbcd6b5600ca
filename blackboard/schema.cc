#include "blackboard/schema.h"

namespace ipem::blackboard {

void Domain::compute_subtype_closure() {
  const std::size_t n = types.size();
  subtype_closure.assign(n, std::vector<bool>(n, false));
  // Depth-first from each type up through its parents; the reader has already
  // refused cycles, but the visited row guards against them anyway.
  for (TypeId t = 0; t < n; ++t) {
    std::vector<TypeId> stack{t};
    while (!stack.empty()) {
      TypeId u = stack.back();
      stack.pop_back();
      if (subtype_closure[t][u]) continue;
      subtype_closure[t][u] = true;
      for (TypeId p : types[u].parents) stack.push_back(p);
    }
    if (n > 0) subtype_closure[t][0] = true;  // everything is an object
  }
}

bool Domain::is_subtype(TypeId sub, TypeId super) const {
  if (super == 0) return true;
  if (sub < subtype_closure.size()) return subtype_closure[sub][super];
  return sub == super;
}

bool Domain::fits(const std::vector<TypeId>& object_types, const TypeSpec& spec) const {
  for (TypeId have : object_types)
    for (TypeId want : spec.alternatives)
      if (is_subtype(have, want)) return true;
  return false;
}

}  // namespace ipem::blackboard

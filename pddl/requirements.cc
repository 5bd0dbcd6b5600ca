#include "pddl/requirements.h"

#include <algorithm>

#include "blackboard/symbols.h"

namespace ipem::pddl {

void read_requirements(const Source& source, const Node& section, blackboard::Requirements& out) {
  for (std::size_t i = 1; i < section.children.size(); ++i) {
    const Node& item = section.children[i];
    if (!is_keyword(item))
      source.fail(item, "expected a requirement such as ':strips', found " + describe(item));
    const std::string name = blackboard::SymbolTable::fold(item.text);
    if (name == ":strips") {
      out.strips = true;
    } else if (name == ":typing") {
      out.typing = true;
    } else if (name == ":negative-preconditions") {
      out.negative_preconditions = true;
    } else if (name == ":equality") {
      out.equality = true;
    } else if (name == ":hierarchy") {
      out.hierarchy = true;
    } else if (name == ":method-preconditions") {
      out.method_preconditions = true;
    } else if (name == ":existential-preconditions" || name == ":quantified-preconditions") {
      out.existential_preconditions = true;
    } else {
      source.fail(item, "unsupported requirement " + item.text);
    }
    if (std::find(out.declared.begin(), out.declared.end(), name) == out.declared.end())
      out.declared.push_back(name);
  }
}

}  // namespace ipem::pddl
